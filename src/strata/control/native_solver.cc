#include "strata/control/native_solver.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "strata/control/dense_qp.h"
#include "strata/control/mpc_derivatives.h"

namespace strata {
namespace {

class NativeWorkspace final : public MpcWorkspace {
 public:
  explicit NativeWorkspace(const MpcDims& d)
      : MpcWorkspace(d),
        h(d.horizon),
        n(2 * d.horizon),
        m(d.horizon * (d.persons + (d.has_map ? 1 : 0)) + (d.has_goal ? 1 : 0)),
        // Box (4 per step), input rate (4 per step), nonlinear constraints.
        qp(2 * d.horizon, 8 * d.horizon + m),
        states(static_cast<std::size_t>(h) + 1),
        trial_states(static_cast<std::size_t>(h) + 1),
        locations(static_cast<std::size_t>(h) + 1),
        trial_locations(static_cast<std::size_t>(h) + 1),
        u(static_cast<std::size_t>(h)),
        trial(static_cast<std::size_t>(h)),
        best(static_cast<std::size_t>(h)),
        s(3 * h, n),
        ws(3 * h, n),
        e(3 * h),
        g(n),
        slack(std::max(m, 1)) {}

  int h, n, m;
  DenseQp qp;
  std::vector<RobotState> states, trial_states;
  std::vector<RobotLocation> locations, trial_locations;
  std::vector<RobotInput> u, trial, best;
  Eigen::MatrixXd s, ws;
  Eigen::VectorXd e, g, slack;
};

struct Merit {
  double cost = 0.0;
  double violation_sum = 0.0;
  double violation_max = 0.0;
};

// Exact simulation with the guard, cost and constraint violations (steps 1..H).
Merit simulate(const MpcProblem& p, std::span<const RobotInput> u, std::span<RobotState> x,
               std::span<RobotLocation> z, Eigen::VectorXd* slack) {
  Merit mr;
  const int h = p.horizon();
  const double dt = p.config.dt_s, wh = p.config.heading_weight, rho = p.config.input_rate_weight;
  x[0] = p.x0;
  z[0] = p.z0;
  RobotInput prev = p.previous_input;
  for (int j = 0; j < h; ++j) {
    const std::size_t js = static_cast<std::size_t>(j);
    x[js + 1] = robot_flow(z[js], x[js], u[js], dt);
    z[js + 1] = location_at_step(p, x[js + 1].head<2>(), j + 1);
    const RobotState& y = p.reference[js];
    const double ex = x[js + 1][0] - y[0], ey = x[js + 1][1] - y[1];
    const double ep = wrap_angle(x[js + 1][2] - y[2]);
    mr.cost += ex * ex + ey * ey + wh * ep * ep;
    if (rho > 0.0) mr.cost += rho * (u[js] - prev).squaredNorm();
    prev = u[js];
  }
  const int m = p.num_constraints();
  for (int l = 0; l < m; ++l) {
    const double c = constraint_value(p, x, l, nullptr, nullptr, nullptr, nullptr);
    if (slack) (*slack)[l] = c;
    if (c < 0.0) {
      mr.violation_sum -= c;
      mr.violation_max = std::max(mr.violation_max, -c);
    }
  }
  if (!std::isfinite(mr.cost)) mr.cost = std::numeric_limits<double>::infinity();
  return mr;
}

class NativeSolver final : public MpcSolver {
 public:
  explicit NativeSolver(const ControlConfig& c) : MpcSolver("native"), cfg_(c.native) {}

 private:
  std::unique_ptr<MpcWorkspace> do_make_workspace(const MpcDims& dims) const override {
    return std::make_unique<NativeWorkspace>(dims);
  }

  MpcHookResult do_solve(const MpcProblem& p, MpcWorkspace& base,
                         std::span<RobotInput> inputs) const override {
    auto& w = static_cast<NativeWorkspace&>(base);
    std::copy(inputs.begin(), inputs.end(), w.u.begin());
    MpcHookResult r = run(p, w);
    if (!r.claims_feasible) {
      // Second chance from standing still, which is feasible whenever the
      // current state is and no person walks into the robot.
      const int first_iterations = r.iterations;
      braking_fallback(p, w.u);
      // Only worth it if standing still is feasible itself.
      if (simulate(p, w.u, w.trial_states, w.trial_locations, nullptr).violation_max >
          cfg_.feasibility_tolerance) {
        std::copy(w.best.begin(), w.best.end(), inputs.begin());
        return r;
      }
      MpcHookResult r2 = run(p, w);
      r2.iterations += first_iterations;
      if (r2.claims_feasible) {
        std::copy(w.u.begin(), w.u.end(), inputs.begin());
        return r2;
      }
      r.iterations = r2.iterations;
      std::copy(w.best.begin(), w.best.end(), inputs.begin());
      return r;
    }
    std::copy(w.u.begin(), w.u.end(), inputs.begin());
    return r;
  }

  // One SQP run from w.u; leaves the final iterate in w.u (a copy in w.best).
  MpcHookResult run(const MpcProblem& p, NativeWorkspace& w) const {
    MpcHookResult out;
    const int h = w.h, m = w.m;
    const double wh = p.config.heading_weight;
    const double rho = p.config.input_rate_weight;
    const RobotInput lo = p.robot.input_min(), hi = p.robot.input_max();
    // The rate bounds of u_0 against the applied input tighten its box; those
    // of u_j − u_{j−1} (j ≥ 1) are general linear constraints of the QP.
    const RobotInput rate_step = p.robot.input_step_limit(p.config.dt_s);
    const bool rate_limited = p.robot.has_rate_limit();
    RobotInput lo0 = lo, hi0 = hi;
    for (int c = 0; c < 2; ++c) {
      if (!std::isfinite(rate_step[c])) continue;
      lo0[c] = std::max(lo[c], p.previous_input[c] - rate_step[c]);
      hi0[c] = std::min(hi[c], p.previous_input[c] + rate_step[c]);
    }
    const double sqrt_wh = std::sqrt(wh);
    double mu = 10.0;
    Merit cur = simulate(p, w.u, w.states, w.locations, &w.slack);
    double violation_mark = cur.violation_max;  // for the stagnation test
    for (int it = 0; it < cfg_.max_iterations; ++it) {
      out.iterations = it + 1;
      // Sensitivities S = ∂x_{1..H}/∂u with the current location sequence.
      input_sensitivities(p, w.states, w.locations, w.u, w.s);
      for (int j = 0; j < h; ++j) {
        const RobotState& x = w.states[static_cast<std::size_t>(j) + 1];
        const RobotState& y = p.reference[static_cast<std::size_t>(j)];
        w.e[3 * j] = x[0] - y[0];
        w.e[3 * j + 1] = x[1] - y[1];
        w.e[3 * j + 2] = sqrt_wh * wrap_angle(x[2] - y[2]);
      }
      w.ws = w.s;
      for (int j = 0; j < h; ++j) w.ws.row(3 * j + 2) *= sqrt_wh;
      DenseQp& qp = w.qp;
      qp.G.noalias() = 2.0 * w.ws.transpose() * w.ws;
      w.g.noalias() = 2.0 * w.ws.transpose() * w.e;
      if (rho > 0.0) {
        for (int j = 0; j < h; ++j) {
          const RobotInput prev = j > 0 ? w.u[static_cast<std::size_t>(j - 1)] : p.previous_input;
          const RobotInput du = w.u[static_cast<std::size_t>(j)] - prev;
          for (int c = 0; c < 2; ++c) {
            const int i = 2 * j + c;
            w.g[i] += 2.0 * rho * du[c];
            qp.G(i, i) += 2.0 * rho;
            if (j > 0) {
              w.g[i - 2] -= 2.0 * rho * du[c];
              qp.G(i - 2, i - 2) += 2.0 * rho;
              qp.G(i, i - 2) -= 2.0 * rho;
              qp.G(i - 2, i) -= 2.0 * rho;
            }
          }
        }
      }
      const double reg = 1e-9 * (1.0 + qp.G.diagonal().maxCoeff());
      qp.G.diagonal().array() += reg;
      qp.a = w.g;
      int k = 0;
      for (int j = 0; j < h; ++j) {
        for (int c = 0; c < 2; ++c) {
          // Bounds and differences go through the QP's fast paths (no column).
          const int i = 2 * j + c;
          qp.unit[static_cast<std::size_t>(k)] = i + 1;
          qp.pair[static_cast<std::size_t>(k)] = 0;
          qp.b[k++] = (j == 0 ? lo0[c] : lo[c]) - w.u[static_cast<std::size_t>(j)][c];
          qp.unit[static_cast<std::size_t>(k)] = -(i + 1);
          qp.pair[static_cast<std::size_t>(k)] = 0;
          qp.b[k++] = w.u[static_cast<std::size_t>(j)][c] - (j == 0 ? hi0[c] : hi[c]);
        }
      }
      for (int j = 1; j < h && rate_limited; ++j) {
        for (int c = 0; c < 2; ++c) {
          if (!std::isfinite(rate_step[c])) continue;
          const int i = 2 * j + c;
          const double diff =
              w.u[static_cast<std::size_t>(j)][c] - w.u[static_cast<std::size_t>(j - 1)][c];
          // −s ≤ (u_j + Δu_j) − (u_{j−1} + Δu_{j−1}) ≤ s
          qp.unit[static_cast<std::size_t>(k)] = i + 1;
          qp.pair[static_cast<std::size_t>(k)] = i - 1;  // index i − 2, one-based
          qp.b[k++] = -rate_step[c] - diff;
          qp.unit[static_cast<std::size_t>(k)] = -(i + 1);
          qp.pair[static_cast<std::size_t>(k)] = i - 1;
          qp.b[k++] = diff - rate_step[c];
        }
      }
      const int first_nl = k;
      for (int l = 0; l < m; ++l) {
        if (w.slack[l] > cfg_.relevance_distance_m) continue;
        constraint_gradient(p, w.states, w.s, l, qp.normals.col(k));
        qp.unit[static_cast<std::size_t>(k)] = 0;
        qp.pair[static_cast<std::size_t>(k)] = 0;
        qp.b[k++] = -w.slack[l];
      }
      qp.num_constraints = k;
      const DenseQp::Status st = qp.solve();
      if (st == DenseQp::Status::kNotConvex || st == DenseQp::Status::kIterationLimit) break;
      double lam_max = 0.0;
      for (int i = first_nl; i < k; ++i) lam_max = std::max(lam_max, qp.multiplier(i));
      mu = std::max(mu, 1.5 * lam_max + 1.0);
      const Eigen::VectorXd& du = qp.x();
      const double phi = cur.cost + mu * cur.violation_sum;
      const double slope = w.g.dot(du) - mu * cur.violation_sum;
      double alpha = 1.0;
      bool accepted = false;
      Merit trial_merit;
      for (int ls = 0; ls < 12; ++ls) {
        for (int j = 0; j < h; ++j) {
          const std::size_t js = static_cast<std::size_t>(j);
          w.trial[js] = (w.u[js] + alpha * du.segment<2>(2 * j)).cwiseMax(lo).cwiseMin(hi);
        }
        // A convex combination of rate-feasible points is rate-feasible; this
        // removes round-off, and a step of a QP that skipped a constraint.
        if (rate_limited) make_rate_feasible(p, w.trial);
        trial_merit = simulate(p, w.trial, w.trial_states, w.trial_locations, nullptr);
        const double phi_t = trial_merit.cost + mu * trial_merit.violation_sum;
        if (phi_t <= phi + 1e-4 * alpha * std::min(slope, 0.0) &&
            (phi_t < phi || alpha * du.lpNorm<Eigen::Infinity>() < cfg_.step_tolerance)) {
          accepted = true;
          break;
        }
        alpha *= 0.5;
      }
      if (!accepted) break;
      std::swap(w.u, w.trial);
      cur = simulate(p, w.u, w.states, w.locations, &w.slack);
      const double phi_new = cur.cost + mu * cur.violation_sum;
      // Still infeasible and the violation shrank by less than a tenth over
      // the last stall_window iterations: a local infeasibility; give up early.
      if ((it + 1) % cfg_.stall_window == 0) {
        if (cur.violation_max > cfg_.feasibility_tolerance &&
            cur.violation_max > 0.9 * violation_mark) {
          break;
        }
        violation_mark = cur.violation_max;
      }
      // Gauss-Newton converges linearly on these residuals: stop when a full
      // iteration gains less than cost_tolerance of the merit.
      const bool small_gain = phi - phi_new <= cfg_.cost_tolerance * std::max(phi, 1e-9);
      if ((small_gain || alpha * du.lpNorm<Eigen::Infinity>() < cfg_.step_tolerance) &&
          cur.violation_max <= cfg_.feasibility_tolerance) {
        out.converged = true;
        break;
      }
    }
    // The loop may also end on a rejected line search at a stationary point:
    // a tiny QP step there means converged.
    if (!out.converged && cur.violation_max <= cfg_.feasibility_tolerance &&
        w.qp.x().lpNorm<Eigen::Infinity>() < 1e3 * cfg_.step_tolerance) {
      out.converged = true;
    }
    out.claims_feasible = cur.violation_max <= cfg_.feasibility_tolerance;
    std::copy(w.u.begin(), w.u.end(), w.best.begin());
    return out;
  }

  NativeSolverConfig cfg_;
};

}  // namespace

std::unique_ptr<MpcSolver> make_native_solver(const ControlConfig& config) {
  return std::make_unique<NativeSolver>(config);
}

}  // namespace strata
