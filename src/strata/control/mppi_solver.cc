#include "strata/control/mppi_solver.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "strata/core/rng.h"

namespace strata {
namespace {

using Batch = Eigen::ArrayXXd;  // rows = samples, columns = time

class MppiWorkspace final : public MpcWorkspace {
 public:
  MppiWorkspace(const MpcDims& d, int samples, std::uint64_t seed)
      : MpcWorkspace(d),
        k(samples),
        h(d.horizon),
        v(samples, d.horizon),
        w(samples, d.horizon),
        px(samples, d.horizon + 1),
        py(samples, d.horizon + 1),
        phi(samples, d.horizon + 1),
        factor(samples),
        cost(samples),
        violation(samples),
        weight(samples),
        tmp(samples),
        tmp2(samples),
        mean(static_cast<std::size_t>(d.horizon)),
        candidate(static_cast<std::size_t>(d.horizon)),
        brake(static_cast<std::size_t>(d.horizon)),
        rng(seed) {}

  int k, h;
  Batch v, w, px, py, phi;
  Eigen::ArrayXd factor, cost, violation, weight, tmp, tmp2;
  std::vector<RobotInput> mean, candidate, brake;
  Rng rng;
};

class MppiSolver final : public MpcSolver {
 public:
  explicit MppiSolver(const ControlConfig& c) : MpcSolver("mppi"), cfg_(c.mppi) {}

 private:
  std::unique_ptr<MpcWorkspace> do_make_workspace(const MpcDims& dims) const override {
    return std::make_unique<MppiWorkspace>(dims, std::max(cfg_.samples, 2),
                                           static_cast<std::uint64_t>(cfg_.seed));
  }

  void rollout(const MpcProblem& p, MppiWorkspace& ws) const {
    const int h = ws.h;
    const double dt = p.config.dt_s, wh = p.config.heading_weight;
    const double rho = p.config.input_rate_weight;
    const double slow2 = p.robot.slow_radius_m * p.robot.slow_radius_m;
    ws.px.col(0) = p.x0[0];
    ws.py.col(0) = p.x0[1];
    ws.phi.col(0) = p.x0[2];
    ws.factor = location_speed_factor(p.z0);
    ws.cost = 0.0;
    ws.violation = 0.0;
    for (int j = 0; j < h; ++j) {
      ws.tmp = ws.factor * dt * ws.v.col(j);
      ws.px.col(j + 1) = ws.px.col(j) + ws.tmp * ws.phi.col(j).sin();
      ws.py.col(j + 1) = ws.py.col(j) + ws.tmp * ws.phi.col(j).cos();
      ws.phi.col(j + 1) = ws.phi.col(j) + ws.factor * dt * ws.w.col(j);
      const RobotState& y = p.reference[static_cast<std::size_t>(j)];
      ws.tmp = ws.phi.col(j + 1) - y[2];
      ws.tmp -=
          2.0 * std::numbers::pi * ((ws.tmp + std::numbers::pi) / (2.0 * std::numbers::pi)).floor();
      ws.cost += (ws.px.col(j + 1) - y[0]).square() + (ws.py.col(j + 1) - y[1]).square() +
                 wh * ws.tmp.square();
      if (rho > 0.0) {
        if (j == 0) {
          ws.cost += rho * ((ws.v.col(0) - p.previous_input[0]).square() +
                            (ws.w.col(0) - p.previous_input[1]).square());
        } else {
          ws.cost += rho * ((ws.v.col(j) - ws.v.col(j - 1)).square() +
                            (ws.w.col(j) - ws.w.col(j - 1)).square());
        }
      }
      ws.factor = 1.0;
      for (const PredictedDisc& f : p.persons) {
        const Vec2& q = f.positions[static_cast<std::size_t>(j + 1)];
        ws.tmp = (ws.px.col(j + 1) - q[0]).square() + (ws.py.col(j + 1) - q[1]).square();
        ws.factor = (ws.tmp < slow2).select(0.5, ws.factor);
        const double dmin = p.robot.radius_m + f.radius_m + p.config.person_margin_m;
        ws.tmp2 = (dmin - ws.tmp.sqrt()).max(0.0);
        ws.violation += ws.tmp2;
      }
      if (p.map) {
        const double need = p.robot.radius_m + p.config.static_margin_m;
        for (int i = 0; i < ws.k; ++i) {
          const double d = p.map->distance(Vec2(ws.px(i, j + 1), ws.py(i, j + 1)));
          if (d < need) ws.violation[i] += need - d;
        }
      }
    }
    if (p.has_goal) {
      ws.tmp =
          ((ws.px.col(h) - p.goal.center[0]).square() + (ws.py.col(h) - p.goal.center[1]).square())
              .sqrt();
      ws.violation += (ws.tmp - p.goal.radius_m).max(0.0);
    }
    ws.cost += cfg_.constraint_penalty * ws.violation;
  }

  MpcHookResult do_solve(const MpcProblem& p, MpcWorkspace& base,
                         std::span<RobotInput> inputs) const override {
    auto& ws = static_cast<MppiWorkspace&>(base);
    const int h = ws.h, k = ws.k;
    const RobotInput lo = p.robot.input_min(), hi = p.robot.input_max();
    std::copy(inputs.begin(), inputs.end(), ws.mean.begin());
    // Input-rate bounds: each sample is limited step by step from the applied
    // input (a no-op without acceleration limits, so the draws stay the same).
    const RobotInput step = p.robot.input_step_limit(p.config.dt_s);
    const bool rate_v = std::isfinite(step[0]), rate_w = std::isfinite(step[1]);
    braking_fallback(p, ws.brake);
    MpcHookResult out;
    double best_cost = std::numeric_limits<double>::infinity();
    bool have_best = false;
    for (int it = 0; it < cfg_.iterations; ++it) {
      out.iterations = it + 1;
      for (int j = 0; j < h; ++j) {
        const RobotInput& m = ws.mean[static_cast<std::size_t>(j)];
        // Sample 0 is the mean itself, sample 1 brakes: both always in the batch.
        ws.v(0, j) = m[0];
        ws.w(0, j) = m[1];
        ws.v(1, j) = ws.brake[static_cast<std::size_t>(j)][0];
        ws.w(1, j) = ws.brake[static_cast<std::size_t>(j)][1];
        for (int i = 2; i < k; ++i) {
          ws.v(i, j) = std::clamp(m[0] + cfg_.noise_speed_m_s * ws.rng.normal(), lo[0], hi[0]);
          ws.w(i, j) =
              std::clamp(m[1] + cfg_.noise_turn_rate_rad_s * ws.rng.normal(), lo[1], hi[1]);
        }
        if (rate_v || rate_w) {
          for (int i = 2; i < k; ++i) {
            const double pv = j > 0 ? ws.v(i, j - 1) : p.previous_input[0];
            const double pw = j > 0 ? ws.w(i, j - 1) : p.previous_input[1];
            if (rate_v) {
              ws.v(i, j) =
                  std::clamp(std::clamp(ws.v(i, j), pv - step[0], pv + step[0]), lo[0], hi[0]);
            }
            if (rate_w) {
              ws.w(i, j) =
                  std::clamp(std::clamp(ws.w(i, j), pw - step[1], pw + step[1]), lo[1], hi[1]);
            }
          }
        }
      }
      rollout(p, ws);
      int arg_best = 0;
      const double c_min = ws.cost.minCoeff(&arg_best);
      // Track the best sample with no violation over all iterations.
      for (int i = 0; i < k; ++i) {
        if (ws.violation[i] <= 0.0 && ws.cost[i] < best_cost) {
          best_cost = ws.cost[i];
          have_best = true;
          for (int j = 0; j < h; ++j) {
            ws.candidate[static_cast<std::size_t>(j)] = RobotInput(ws.v(i, j), ws.w(i, j));
          }
        }
      }
      const double lambda = cfg_.temperature * std::max(c_min, 1e-3);
      ws.weight = (-(ws.cost - c_min) / lambda).exp();
      const double total = ws.weight.sum();
      if (!(total > 0.0) || !std::isfinite(total)) break;
      for (int j = 0; j < h; ++j) {
        RobotInput m((ws.weight * ws.v.col(j)).sum() / total,
                     (ws.weight * ws.w.col(j)).sum() / total);
        ws.mean[static_cast<std::size_t>(j)] = m.cwiseMax(lo).cwiseMin(hi);
      }
      // A weighted mean of rate-feasible samples is rate-feasible; this
      // removes round-off only.
      if (rate_v || rate_w) make_rate_feasible(p, ws.mean);
    }
    const MpcEvaluation ev = evaluate(p, ws.mean, {}, {});
    const bool mean_ok = ev.finite && ev.max_violation <= 1e-9;
    if (mean_ok && (!have_best || ev.cost <= best_cost)) {
      std::copy(ws.mean.begin(), ws.mean.end(), inputs.begin());
      out.claims_feasible = true;
    } else if (have_best) {
      const MpcEvaluation eb = evaluate(p, ws.candidate, {}, {});
      std::copy(ws.candidate.begin(), ws.candidate.end(), inputs.begin());
      out.claims_feasible = eb.finite && eb.max_violation <= 1e-9;
    } else {
      std::copy(ws.mean.begin(), ws.mean.end(), inputs.begin());
      out.claims_feasible = false;
    }
    // A sampling method has no optimality test; a full budget counts as done.
    out.converged = out.claims_feasible;
    return out;
  }

  MppiSolverConfig cfg_;
};

}  // namespace

std::unique_ptr<MpcSolver> make_mppi_solver(const ControlConfig& config) {
  return std::make_unique<MppiSolver>(config);
}

}  // namespace strata
