#include "strata/control/ipopt_solver.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <vector>

#include "strata/control/mpc_derivatives.h"

namespace strata {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// What a solve leaves for the next one's warm start: the primal answer and
// the multipliers of the variable bounds and the constraints.
struct IpoptMemory {
  std::vector<double> x, z_l, z_u, lambda;
  int per_step = 0;       // nonlinear constraints per step
  int rate_per_step = 0;  // rate constraints per step (finite components)
  bool valid = false;
};

class MpcNlp final : public Ipopt::TNLP {
 public:
  // `warm`: start from memory's multipliers shifted one step (x from inputs).
  MpcNlp(const MpcProblem& p, std::span<RobotInput> inputs, IpoptMemory& memory, bool warm)
      : p_(p),
        inputs_(inputs),
        memory_(memory),
        warm_(warm),
        h_(p.horizon()),
        m_nl_(p.num_constraints()),
        rate_step_(p.robot.input_step_limit(p.config.dt_s)),
        u_(static_cast<std::size_t>(h_)),
        x_(static_cast<std::size_t>(h_) + 1),
        z_(static_cast<std::size_t>(h_) + 1),
        s_(3 * h_, 2 * h_),
        row_(2 * h_) {
    for (int c = 0; c < 2; ++c) {
      if (std::isfinite(rate_step_[c])) rate_comp_[rate_per_step_++] = c;
    }
    m_ = m_nl_ + (h_ - 1) * rate_per_step_;
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = 2 * h_;
    m = m_;
    nnz_jac_g = 0;
    for (int l = 0; l < m_nl_; ++l) nnz_jac_g += 2 * step_of(l);
    nnz_jac_g += 2 * (m_ - m_nl_);  // u_j,c − u_{j−1},c
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = i % 2 == 0 ? p_.robot.speed_min_m_s : p_.robot.turn_rate_min_rad_s;
      x_u[i] = i % 2 == 0 ? p_.robot.speed_max_m_s : p_.robot.turn_rate_max_rad_s;
    }
    // The rate bound of u_0 against the applied input is a variable bound.
    for (int c = 0; c < 2; ++c) {
      if (!std::isfinite(rate_step_[c])) continue;
      x_l[c] = std::max(x_l[c], p_.previous_input[c] - rate_step_[c]);
      x_u[c] = std::min(x_u[c], p_.previous_input[c] + rate_step_[c]);
    }
    for (Index l = 0; l < m_nl_; ++l) {
      g_l[l] = 0.0;
      g_u[l] = 2e19;
    }
    for (Index l = m_nl_; l < m; ++l) {
      const double s = rate_step_[rate_comp_[(l - m_nl_) % rate_per_step_]];
      g_l[l] = -s;
      g_u[l] = s;
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_l, Number* z_u,
                          Index m, bool init_lambda, Number* lambda) override {
    if (init_x) {
      for (Index i = 0; i < n; ++i) x[i] = inputs_[static_cast<std::size_t>(i / 2)][i % 2];
    }
    // Warm start: the previous multipliers one step on (the last step's repeated).
    if (init_z) {
      for (Index i = 0; i < n; ++i) {
        const std::size_t src = static_cast<std::size_t>(std::min<Index>(i + 2, n - 2 + i % 2));
        z_l[i] = warm_ ? memory_.z_l[src] : 0.0;
        z_u[i] = warm_ ? memory_.z_u[src] : 0.0;
      }
    }
    if (init_lambda) {
      for (Index l = 0; l < m; ++l) lambda[l] = warm_ ? memory_.lambda[shifted(l)] : 0.0;
    }
    return true;
  }

  bool eval_f(Index, const Number* x, bool new_x, Number& obj) override {
    update(x, new_x);
    obj = cost_;
    return std::isfinite(obj);
  }

  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* grad) override {
    update(x, new_x);
    Eigen::Map<Eigen::VectorXd>(grad, n) = grad_;
    return true;
  }

  bool eval_g(Index, const Number* x, bool new_x, Index m, Number* g) override {
    update(x, new_x);
    for (Index l = 0; l < m_nl_; ++l) {
      g[l] = constraint_value(p_, x_, l, nullptr, nullptr, nullptr, nullptr);
    }
    for (Index l = m_nl_; l < m; ++l) {
      const auto [cur, prev] = rate_pair(l);
      g[l] = x[cur] - x[prev];
    }
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool new_x, Index m, Index, Index* i_row, Index* j_col,
                  Number* values) override {
    Index k = 0;
    if (values == nullptr) {
      for (Index l = 0; l < m_nl_; ++l) {
        for (int c = 0; c < 2 * step_of(l); ++c) {
          i_row[k] = l;
          j_col[k++] = c;
        }
      }
      for (Index l = m_nl_; l < m; ++l) {
        const auto [cur, prev] = rate_pair(l);
        i_row[k] = l;
        j_col[k++] = prev;
        i_row[k] = l;
        j_col[k++] = cur;
      }
      return true;
    }
    update(x, new_x);
    for (Index l = 0; l < m_nl_; ++l) {
      constraint_gradient(p_, x_, s_, l, row_);
      for (int c = 0; c < 2 * step_of(l); ++c) values[k++] = row_[c];
    }
    for (Index l = m_nl_; l < m; ++l) {
      values[k++] = -1.0;
      values[k++] = 1.0;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_l,
                         const Number* z_u, Index m, const Number*, const Number* lambda, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    memory_.x.assign(x, x + n);
    memory_.z_l.assign(z_l, z_l + n);
    memory_.z_u.assign(z_u, z_u + n);
    memory_.lambda.assign(lambda, lambda + m);
    memory_.per_step = per_step();
    memory_.rate_per_step = rate_per_step_;
    memory_.valid = true;
    const RobotInput lo = p_.robot.input_min(), hi = p_.robot.input_max();
    for (Index i = 0; i < n; ++i) {
      // IPOPT may overshoot a bound by its bound_relax_factor; bring the
      // iterate back exactly (finite values only; the base rejects the rest).
      const double v = x[i];
      const int c = i % 2;
      inputs_[static_cast<std::size_t>(i / 2)][c] =
          std::isfinite(v) ? std::clamp(v, lo[c], hi[c]) : v;
    }
  }

  int per_step() const { return p_.num_persons() + (p_.map ? 1 : 0); }

 private:
  int step_of(int l) const {
    const int ps = per_step();
    return l >= h_ * ps ? h_ : l / ps + 1;
  }

  // Rate constraint l (≥ m_nl_): the variable indices of u_j,c and u_{j−1},c.
  std::pair<Index, Index> rate_pair(Index l) const {
    const Index r = l - m_nl_;
    const Index j = 1 + r / rate_per_step_;
    const Index c = rate_comp_[r % rate_per_step_];
    return {2 * j + c, 2 * (j - 1) + c};
  }

  // The constraint of the previous solve that constraint l continues: one
  // step later, the last step's own (and the goal's) kept.
  std::size_t shifted(Index l) const {
    const int ps = per_step();
    if (l < m_nl_) {
      if (l >= h_ * ps) return static_cast<std::size_t>(l);  // goal
      const Index j = l / ps;                                // 0-based step
      return static_cast<std::size_t>(j + 1 < h_ ? l + ps : l);
    }
    const Index r = l - m_nl_;
    const Index j = r / rate_per_step_;
    return static_cast<std::size_t>(m_nl_ + (j + 2 < h_ ? r + rate_per_step_ : r));
  }

  void update(const Number* x, bool new_x) {
    if (!new_x && valid_) return;
    for (int j = 0; j < h_; ++j)
      u_[static_cast<std::size_t>(j)] = RobotInput(x[2 * j], x[2 * j + 1]);
    evaluate(p_, u_, x_, z_);
    input_sensitivities(p_, x_, z_, u_, s_);
    grad_.resize(2 * h_);
    cost_ = cost_gradient(p_, x_, u_, s_, grad_);
    valid_ = true;
  }

  const MpcProblem& p_;
  std::span<RobotInput> inputs_;
  IpoptMemory& memory_;
  bool warm_;
  int h_, m_nl_, m_ = 0;
  RobotInput rate_step_;
  int rate_comp_[2] = {0, 0};
  int rate_per_step_ = 0;
  std::vector<RobotInput> u_;
  std::vector<RobotState> x_;
  std::vector<RobotLocation> z_;
  Eigen::MatrixXd s_;
  Eigen::VectorXd row_, grad_;
  double cost_ = 0.0;
  bool valid_ = false;
};

class IpoptWorkspace final : public MpcWorkspace {
 public:
  IpoptWorkspace(const MpcDims& d, const IpoptSolverConfig& cfg)
      : MpcWorkspace(d), app(IpoptApplicationFactory()) {
    app->Options()->SetIntegerValue("print_level", 0);
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetStringValue("hessian_approximation", "limited-memory");
    app->Options()->SetNumericValue("tol", cfg.tolerance);
    app->Options()->SetNumericValue("constr_viol_tol", cfg.constraint_tolerance);
    app->Options()->SetNumericValue("acceptable_tol", std::max(1e-6, cfg.tolerance));
    app->Options()->SetStringValue("mu_strategy", cfg.mu_strategy);
    app->Options()->SetIntegerValue("max_iter", cfg.max_iterations);
    app->Options()->SetNumericValue("bound_relax_factor", 0.0);
    app->Options()->SetNumericValue("bound_push", 1e-6);
    app->Options()->SetNumericValue("bound_frac", 1e-6);
    ready = app->Initialize() == Ipopt::Solve_Succeeded;
  }
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  bool ready = false;
  IpoptMemory memory;
  bool warm_options = false;  // the options currently set are the warm-start ones
};

// Is `guess` the previous answer shifted one step (as shift_inputs makes it)?
bool is_shifted_previous(const IpoptMemory& m, std::span<const RobotInput> guess) {
  const std::size_t h = guess.size();
  if (!m.valid || m.x.size() != 2 * h || h < 2) return false;
  for (std::size_t j = 0; j + 1 < h; ++j) {
    for (int c = 0; c < 2; ++c) {
      const double prev = m.x[2 * (j + 1) + static_cast<std::size_t>(c)];
      if (std::abs(guess[j][c] - prev) > 1e-6 * (1.0 + std::abs(prev))) return false;
    }
  }
  return true;
}

class IpoptSolver final : public MpcSolver {
 public:
  explicit IpoptSolver(const ControlConfig& c) : MpcSolver("ipopt"), cfg_(c.ipopt) {}

 private:
  std::unique_ptr<MpcWorkspace> do_make_workspace(const MpcDims& dims) const override {
    return std::make_unique<IpoptWorkspace>(dims, cfg_);
  }

  MpcHookResult do_solve(const MpcProblem& p, MpcWorkspace& base,
                         std::span<RobotInput> inputs) const override {
    auto& ws = static_cast<IpoptWorkspace&>(base);
    MpcHookResult out;
    if (!ws.ready) return out;
    // A warm start needs multipliers of a problem of the same shape.
    const int rate_per_step = (std::isfinite(p.robot.input_step_limit(p.config.dt_s)[0]) ? 1 : 0) +
                              (std::isfinite(p.robot.input_step_limit(p.config.dt_s)[1]) ? 1 : 0);
    const int m = p.num_constraints() + (p.horizon() - 1) * rate_per_step;
    const bool warm = cfg_.warm_start && is_shifted_previous(ws.memory, inputs) &&
                      static_cast<int>(ws.memory.lambda.size()) == m &&
                      ws.memory.per_step == p.num_persons() + (p.map ? 1 : 0) &&
                      ws.memory.rate_per_step == rate_per_step;
    if (warm != ws.warm_options) {
      // Warm: the point is near the optimum, so a small barrier parameter
      // and small pushes away from the bounds keep it there (the setting
      // IPOPT's documentation gives for warm starts).
      Ipopt::SmartPtr<Ipopt::OptionsList> o = ws.app->Options();
      o->SetStringValue("warm_start_init_point", warm ? "yes" : "no");
      o->SetNumericValue("mu_init", warm ? 1e-6 : 0.1);
      o->SetNumericValue("warm_start_bound_push", 1e-6);
      o->SetNumericValue("warm_start_slack_bound_push", 1e-6);
      o->SetNumericValue("warm_start_mult_bound_push", 1e-6);
      ws.warm_options = warm;
    }
    ws.memory.valid = false;  // set again by this solve's finalize_solution
    Ipopt::SmartPtr<Ipopt::TNLP> nlp = new MpcNlp(p, inputs, ws.memory, warm);
    const Ipopt::ApplicationReturnStatus st = ws.app->OptimizeTNLP(nlp);
    Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = ws.app->Statistics();
    if (Ipopt::IsValid(stats)) out.iterations = stats->IterationCount();
    out.converged = st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level;
    const MpcEvaluation ev = evaluate(p, inputs, {}, {});
    out.claims_feasible = out.converged && ev.finite && ev.max_violation <= 1e-7;
    return out;
  }

  IpoptSolverConfig cfg_;
};

}  // namespace

std::unique_ptr<MpcSolver> make_ipopt_solver(const ControlConfig& config) {
  return std::make_unique<IpoptSolver>(config);
}

}  // namespace strata
