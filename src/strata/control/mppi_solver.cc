#include "strata/control/mppi_solver.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <vector>

#include "strata/core/rng.h"

namespace strata {
namespace mppi_detail {
namespace {

// sin δ and cos δ by their Taylor series up to δ¹³ and δ¹⁴: for |δ| ≤ 0.5
// the first omitted terms are below 3e-17 and 1e-18, under half an ulp of
// the results, so the polynomials are exact to rounding.
constexpr double kPolyTurnMax = 0.5;

void sincos_small(const Eigen::ArrayXd& d, Eigen::ArrayXd& s, Eigen::ArrayXd& c) {
  const Eigen::Index n = d.size();
  const double* x = d.data();
  double* so = s.data();
  double* co = c.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double z = x[i] * x[i];
    so[i] = x[i] * (1.0 + z * (-1.0 / 6.0 +
                               z * (1.0 / 120.0 +
                                    z * (-1.0 / 5040.0 +
                                         z * (1.0 / 362880.0 + z * (-1.0 / 39916800.0 +
                                                                    z * (1.0 / 6227020800.0)))))));
    co[i] =
        1.0 + z * (-0.5 + z * (1.0 / 24.0 +
                               z * (-1.0 / 720.0 +
                                    z * (1.0 / 40320.0 + z * (-1.0 / 3628800.0 +
                                                              z * (1.0 / 479001600.0 +
                                                                   z * (-1.0 / 87178291200.0)))))));
  }
}

// DistanceField::distance with the grid's rotation taken once per rollout
// instead of once per point; the same arithmetic in the same order, so the
// same values to the bit.
class MapSampler {
 public:
  /// `f` may be null (no map: distance() is not called).
  explicit MapSampler(const DistanceField* f) : f_(f) {
    if (!f_) return;
    const OccupancyGrid& g = f_->grid();
    res_ = g.resolution();
    c_ = std::cos(g.origin().yaw);
    s_ = std::sin(g.origin().yaw);
    ox_ = g.origin().x;
    oy_ = g.origin().y;
    width_ = g.width();
    height_ = g.height();
  }

  double distance(double x, double y) const {
    if (width_ <= 0 || height_ <= 0) return f_->distance(Vec2(x, y));
    const double dx = x - ox_, dy = y - oy_;
    const double gx = (c_ * dx + s_ * dy) / res_ - 0.5;
    const double gy = (-s_ * dx + c_ * dy) / res_ - 0.5;
    if (!(gx > -1.0 && gy > -1.0 && gx < width_ && gy < height_)) return -res_;
    const int x0 = static_cast<int>(std::floor(gx)), y0 = static_cast<int>(std::floor(gy));
    const double tx = gx - x0, ty = gy - y0;
    const double d00 = sample(x0, y0), d10 = sample(x0 + 1, y0);
    const double d01 = sample(x0, y0 + 1), d11 = sample(x0 + 1, y0 + 1);
    const double d =
        (1 - tx) * (1 - ty) * d00 + tx * (1 - ty) * d10 + (1 - tx) * ty * d01 + tx * ty * d11;
    return d - 0.5 * res_;
  }

 private:
  double sample(int ix, int iy) const {
    const bool inside = ix >= 0 && iy >= 0 && ix < width_ && iy < height_;
    return inside ? f_->cell_distance(ix, iy) : 0.0;
  }

  const DistanceField* f_;
  double res_ = 1.0, c_ = 1.0, s_ = 0.0, ox_ = 0.0, oy_ = 0.0;
  int width_ = 0, height_ = 0;
};

}  // namespace

RolloutBatch::RolloutBatch(int samples, int horizon)
    : k(samples),
      h(horizon),
      v(samples, horizon),
      w(samples, horizon),
      px(samples, horizon + 1),
      py(samples, horizon + 1),
      phi(samples, horizon + 1),
      cost(samples),
      violation(samples),
      factor(samples),
      sin_phi(samples),
      cos_phi(samples),
      sin_d(samples),
      cos_d(samples),
      tmp(samples),
      tmp2(samples),
      dx(samples),
      dy(samples) {}

void rollout(const MpcProblem& p, double constraint_penalty, RolloutBatch& b) {
  const int h = b.h;
  const double dt = p.config.dt_s, wh = p.config.heading_weight;
  const double rho = p.config.input_rate_weight;
  const double slow2 = p.robot.slow_radius_m * p.robot.slow_radius_m;
  b.px.col(0) = p.x0[0];
  b.py.col(0) = p.x0[1];
  b.phi.col(0) = p.x0[2];
  b.sin_phi = std::sin(p.x0[2]);
  b.cos_phi = std::cos(p.x0[2]);
  b.factor = location_speed_factor(p.z0);
  b.cost = 0.0;
  b.violation = 0.0;
  // The speed factor is at most 1, so |δ| ≤ Δt·max|ω|.
  const bool small_turns = dt * b.w.abs().maxCoeff() <= kPolyTurnMax;
  const MapSampler map(p.map);
  for (int j = 0; j < h; ++j) {
    b.tmp = b.factor * dt * b.v.col(j);
    b.px.col(j + 1) = b.px.col(j) + b.tmp * b.sin_phi;
    b.py.col(j + 1) = b.py.col(j) + b.tmp * b.cos_phi;
    b.dx = b.factor * dt * b.w.col(j);
    b.phi.col(j + 1) = b.phi.col(j) + b.dx;
    if (j + 1 < h) {
      // sin and cos of φ + δ from those of φ and δ (the angle-sum identities).
      if (small_turns) {
        sincos_small(b.dx, b.sin_d, b.cos_d);
      } else {
        b.sin_d = b.dx.sin();
        b.cos_d = b.dx.cos();
      }
      b.tmp2 = b.sin_phi * b.cos_d + b.cos_phi * b.sin_d;
      b.cos_phi = b.cos_phi * b.cos_d - b.sin_phi * b.sin_d;
      b.sin_phi = b.tmp2;
    }
    const RobotState& y = p.reference[static_cast<std::size_t>(j)];
    b.tmp = b.phi.col(j + 1) - y[2];
    b.tmp -=
        2.0 * std::numbers::pi * ((b.tmp + std::numbers::pi) / (2.0 * std::numbers::pi)).floor();
    b.cost +=
        (b.px.col(j + 1) - y[0]).square() + (b.py.col(j + 1) - y[1]).square() + wh * b.tmp.square();
    if (rho > 0.0) {
      if (j == 0) {
        b.cost += rho * ((b.v.col(0) - p.previous_input[0]).square() +
                         (b.w.col(0) - p.previous_input[1]).square());
      } else {
        b.cost +=
            rho * ((b.v.col(j) - b.v.col(j - 1)).square() + (b.w.col(j) - b.w.col(j - 1)).square());
      }
    }
    b.factor = 1.0;
    for (const PredictedDisc& f : p.persons) {
      const Vec2& q = f.positions[static_cast<std::size_t>(j + 1)];
      b.tmp = (b.px.col(j + 1) - q[0]).square() + (b.py.col(j + 1) - q[1]).square();
      b.factor = (b.tmp < slow2).select(0.5, b.factor);
      const double dmin = p.robot.radius_m + f.radius_m + p.config.person_margin_m;
      b.tmp2 = (dmin - b.tmp.sqrt()).max(0.0);
      b.violation += b.tmp2;
    }
    if (p.map) {
      const double need = p.robot.radius_m + p.config.static_margin_m;
      const double* x = b.px.col(j + 1).data();
      const double* yy = b.py.col(j + 1).data();
      for (int i = 0; i < b.k; ++i) {
        const double d = map.distance(x[i], yy[i]);
        if (d < need) b.violation[i] += need - d;
      }
    }
  }
  if (p.has_goal) {
    b.tmp = ((b.px.col(h) - p.goal.center[0]).square() + (b.py.col(h) - p.goal.center[1]).square())
                .sqrt();
    b.violation += (b.tmp - p.goal.radius_m).max(0.0);
  }
  b.cost += constraint_penalty * b.violation;
}

void normal_pairs(Rng& rng, std::span<double> first, std::span<double> second,
                  std::span<double> s) {
  const std::size_t n = first.size();
  // The draws of Rng::normal(), accepted pairs kept in order (a rejected
  // pair is overwritten by the next); only the logarithms differ, Eigen's
  // vectorised ones from the C library's by an ulp or so.
  for (std::size_t q = 0; q < n;) {
    const double u = 2.0 * rng.uniform01() - 1.0;
    const double v = 2.0 * rng.uniform01() - 1.0;
    const double ss = u * u + v * v;
    first[q] = u;
    second[q] = v;
    s[q] = ss;
    q += (ss < 1.0 && ss != 0.0) ? 1 : 0;
  }
  const auto len = static_cast<Eigen::Index>(n);
  Eigen::Map<Eigen::ArrayXd> m(s.data(), len);
  m = (-2.0 * m.log() / m).sqrt();
  Eigen::Map<Eigen::ArrayXd>(first.data(), len) *= m;
  Eigen::Map<Eigen::ArrayXd>(second.data(), len) *= m;
}

}  // namespace mppi_detail

namespace {

using mppi_detail::RolloutBatch;

class MppiWorkspace final : public MpcWorkspace {
 public:
  MppiWorkspace(const MpcDims& d, int samples, std::uint64_t seed)
      : MpcWorkspace(d),
        batch(samples, d.horizon),
        noise_v(samples - 2, d.horizon),
        noise_w(samples - 2, d.horizon),
        noise_s(samples - 2, d.horizon),
        weight(samples),
        mean(static_cast<std::size_t>(d.horizon)),
        candidate(static_cast<std::size_t>(d.horizon)),
        brake(static_cast<std::size_t>(d.horizon)),
        rng(seed) {}

  RolloutBatch batch;
  // Samples 2.. of every step: the speed and turn-rate noise, and scratch.
  Eigen::ArrayXXd noise_v, noise_w, noise_s;
  Eigen::ArrayXd weight;
  std::vector<RobotInput> mean, candidate, brake;
  Rng rng;
};

std::span<double> all_of(Eigen::ArrayXXd& a) {
  return {a.data(), static_cast<std::size_t>(a.size())};
}

class MppiSolver final : public MpcSolver {
 public:
  explicit MppiSolver(const ControlConfig& c) : MpcSolver("mppi"), cfg_(c.mppi) {}

 private:
  std::unique_ptr<MpcWorkspace> do_make_workspace(const MpcDims& dims) const override {
    return std::make_unique<MppiWorkspace>(dims, std::max(cfg_.samples, 2),
                                           static_cast<std::uint64_t>(cfg_.seed));
  }

  // Sample 0 is the mean itself, sample 1 brakes: both always in the batch;
  // the others are the mean plus noise, clamped to the input box and, with
  // rate bounds, step by step to the rate box around their previous input.
  void draw_inputs(const MpcProblem& p, MppiWorkspace& ws) const {
    RolloutBatch& b = ws.batch;
    const int h = b.h, n = b.k - 2;
    const RobotInput lo = p.robot.input_min(), hi = p.robot.input_max();
    const RobotInput step = p.robot.input_step_limit(p.config.dt_s);
    const bool rate_v = std::isfinite(step[0]), rate_w = std::isfinite(step[1]);
    if (n > 0) {
      mppi_detail::normal_pairs(ws.rng, all_of(ws.noise_v), all_of(ws.noise_w), all_of(ws.noise_s));
    }
    for (int j = 0; j < h; ++j) {
      const RobotInput& m = ws.mean[static_cast<std::size_t>(j)];
      b.v(0, j) = m[0];
      b.w(0, j) = m[1];
      b.v(1, j) = ws.brake[static_cast<std::size_t>(j)][0];
      b.w(1, j) = ws.brake[static_cast<std::size_t>(j)][1];
      if (n <= 0) continue;
      auto v = b.v.col(j).tail(n);
      auto w = b.w.col(j).tail(n);
      v = (m[0] + cfg_.noise_speed_m_s * ws.noise_v.col(j)).max(lo[0]).min(hi[0]);
      w = (m[1] + cfg_.noise_turn_rate_rad_s * ws.noise_w.col(j)).max(lo[1]).min(hi[1]);
      if (rate_v) {
        if (j == 0) {
          const double pv = p.previous_input[0];
          v = v.max(pv - step[0]).min(pv + step[0]).max(lo[0]).min(hi[0]);
        } else {
          const auto pv = b.v.col(j - 1).tail(n);
          v = v.max(pv - step[0]).min(pv + step[0]).max(lo[0]).min(hi[0]);
        }
      }
      if (rate_w) {
        if (j == 0) {
          const double pw = p.previous_input[1];
          w = w.max(pw - step[1]).min(pw + step[1]).max(lo[1]).min(hi[1]);
        } else {
          const auto pw = b.w.col(j - 1).tail(n);
          w = w.max(pw - step[1]).min(pw + step[1]).max(lo[1]).min(hi[1]);
        }
      }
    }
  }

  MpcHookResult do_solve(const MpcProblem& p, MpcWorkspace& base,
                         std::span<RobotInput> inputs) const override {
    auto& ws = static_cast<MppiWorkspace&>(base);
    RolloutBatch& b = ws.batch;
    const int h = b.h, k = b.k;
    const RobotInput lo = p.robot.input_min(), hi = p.robot.input_max();
    std::copy(inputs.begin(), inputs.end(), ws.mean.begin());
    const RobotInput step = p.robot.input_step_limit(p.config.dt_s);
    const bool rate_v = std::isfinite(step[0]), rate_w = std::isfinite(step[1]);
    braking_fallback(p, ws.brake);
    MpcHookResult out;
    double best_cost = std::numeric_limits<double>::infinity();
    bool have_best = false;
    for (int it = 0; it < cfg_.iterations; ++it) {
      out.iterations = it + 1;
      draw_inputs(p, ws);
      mppi_detail::rollout(p, cfg_.constraint_penalty, b);
      int arg_best = 0;
      const double c_min = b.cost.minCoeff(&arg_best);
      // Track the best sample with no violation over all iterations.
      for (int i = 0; i < k; ++i) {
        if (b.violation[i] <= 0.0 && b.cost[i] < best_cost) {
          best_cost = b.cost[i];
          have_best = true;
          for (int j = 0; j < h; ++j) {
            ws.candidate[static_cast<std::size_t>(j)] = RobotInput(b.v(i, j), b.w(i, j));
          }
        }
      }
      const double lambda = cfg_.temperature * std::max(c_min, 1e-3);
      ws.weight = (-(b.cost - c_min) / lambda).exp();
      const double total = ws.weight.sum();
      if (!(total > 0.0) || !std::isfinite(total)) break;
      for (int j = 0; j < h; ++j) {
        RobotInput m((ws.weight * b.v.col(j)).sum() / total,
                     (ws.weight * b.w.col(j)).sum() / total);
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
