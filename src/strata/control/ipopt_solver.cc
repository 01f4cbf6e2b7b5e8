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

class MpcNlp final : public Ipopt::TNLP {
 public:
  MpcNlp(const MpcProblem& p, std::span<RobotInput> inputs)
      : p_(p),
        inputs_(inputs),
        h_(p.horizon()),
        m_(p.num_constraints()),
        u_(static_cast<std::size_t>(h_)),
        x_(static_cast<std::size_t>(h_) + 1),
        z_(static_cast<std::size_t>(h_) + 1),
        s_(3 * h_, 2 * h_),
        row_(2 * h_) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = 2 * h_;
    m = m_;
    nnz_jac_g = 0;
    for (int l = 0; l < m_; ++l) nnz_jac_g += 2 * step_of(l);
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
    for (Index l = 0; l < m; ++l) {
      g_l[l] = 0.0;
      g_u[l] = 2e19;
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (init_x) {
      for (Index i = 0; i < n; ++i) x[i] = inputs_[static_cast<std::size_t>(i / 2)][i % 2];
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
    for (Index l = 0; l < m; ++l) {
      g[l] = constraint_value(p_, x_, l, nullptr, nullptr, nullptr, nullptr);
    }
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool new_x, Index m, Index, Index* i_row, Index* j_col,
                  Number* values) override {
    Index k = 0;
    if (values == nullptr) {
      for (Index l = 0; l < m; ++l) {
        for (int c = 0; c < 2 * step_of(l); ++c) {
          i_row[k] = l;
          j_col[k++] = c;
        }
      }
      return true;
    }
    update(x, new_x);
    for (Index l = 0; l < m; ++l) {
      constraint_gradient(p_, x_, s_, l, row_);
      for (int c = 0; c < 2 * step_of(l); ++c) values[k++] = row_[c];
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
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

 private:
  int step_of(int l) const {
    const int per_step = p_.num_persons() + (p_.map ? 1 : 0);
    return l >= h_ * per_step ? h_ : l / per_step + 1;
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
  int h_, m_;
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
    app->Options()->SetNumericValue("acceptable_tol", 1e-6);
    app->Options()->SetIntegerValue("max_iter", cfg.max_iterations);
    app->Options()->SetNumericValue("bound_relax_factor", 0.0);
    app->Options()->SetNumericValue("bound_push", 1e-6);
    app->Options()->SetNumericValue("bound_frac", 1e-6);
    ready = app->Initialize() == Ipopt::Solve_Succeeded;
  }
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  bool ready = false;
};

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
    Ipopt::SmartPtr<Ipopt::TNLP> nlp = new MpcNlp(p, inputs);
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
