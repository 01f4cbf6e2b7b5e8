#include "strata/control/mpc_solver.h"

#include <algorithm>
#include <chrono>
#include <ctime>

#include "strata/control/ipopt_solver.h"
#include "strata/control/mppi_solver.h"
#include "strata/control/native_solver.h"
#include "strata/core/cpu_time.h"
#include "strata/core/error.h"

namespace strata {
namespace {

constexpr double kFeasibleTolerance = 1e-6;

bool same_dims(const MpcDims& a, const MpcDims& b) {
  return a.horizon == b.horizon && a.persons == b.persons && a.has_map == b.has_map &&
         a.has_goal == b.has_goal;
}

}  // namespace

const char* to_string(MpcStatus s) {
  switch (s) {
    case MpcStatus::kOptimal:
      return "optimal";
    case MpcStatus::kFeasible:
      return "feasible";
    case MpcStatus::kInfeasible:
      return "infeasible";
    case MpcStatus::kInvalidProblem:
      return "invalid_problem";
    case MpcStatus::kNumericalError:
      return "numerical_error";
    case MpcStatus::kTimeout:
      return "timeout";
  }
  return "unknown";
}

MpcDims dims_of(const MpcProblem& p) {
  return {.horizon = p.horizon(),
          .persons = p.num_persons(),
          .has_map = p.map != nullptr,
          .has_goal = p.has_goal};
}

std::unique_ptr<MpcWorkspace> MpcSolver::make_workspace(const MpcDims& dims) const {
  return do_make_workspace(dims);
}

MpcResult MpcSolver::solve(const MpcProblem& problem, std::span<const RobotInput> warm_start,
                           std::unique_ptr<MpcWorkspace>& workspace) const {
  MpcResult out;
  solve_into(problem, warm_start, workspace, out);
  return out;
}

void MpcSolver::solve_into(const MpcProblem& problem, std::span<const RobotInput> warm_start,
                           std::unique_ptr<MpcWorkspace>& workspace, MpcResult& out) const {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_us();
  out.iterations = 0;
  out.used_fallback = false;
  out.claim_rejected = false;
  out.cause = {};
  out.max_violation = 0.0;
  out.message.clear();
  const int h = std::max(problem.horizon(), 0);
  out.inputs.resize(static_cast<std::size_t>(h));
  out.states.resize(static_cast<std::size_t>(h) + 1);
  auto finish = [&] {
    out.solve_time_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    out.solve_cpu_us = thread_cpu_us() - cpu0;
  };
  auto use_fallback = [&] {
    braking_fallback(problem, out.inputs);
    out.used_fallback = true;
    if (h > 0 && problem.horizon() == static_cast<int>(problem.reference.size())) {
      out.cost = evaluate(problem, out.inputs, out.states, {}).cost;
    } else {
      std::fill(out.states.begin(), out.states.end(), problem.x0);
      out.cost = 0.0;
    }
  };

  if (std::string why = validate_problem(problem); !why.empty()) {
    out.status = MpcStatus::kInvalidProblem;
    out.message = std::move(why);
    out.cause.kind = ConstraintKind::kInvalid;
    out.inputs.assign(static_cast<std::size_t>(h), RobotInput::Zero());
    braking_fallback(problem, out.inputs);
    out.used_fallback = true;
    out.states.assign(static_cast<std::size_t>(h) + 1, problem.x0);
    out.cost = 0.0;
    finish();
    return;
  }
  const MpcDims dims = dims_of(problem);
  if (!workspace || !same_dims(workspace->dims(), dims)) workspace = do_make_workspace(dims);

  std::span<RobotInput> u(out.inputs);
  if (static_cast<int>(warm_start.size()) == h) {
    const RobotInput lo = problem.robot.input_min(), hi = problem.robot.input_max();
    for (int j = 0; j < h; ++j) {
      const RobotInput& w = warm_start[static_cast<std::size_t>(j)];
      u[static_cast<std::size_t>(j)] =
          w.allFinite() ? RobotInput(w.cwiseMax(lo).cwiseMin(hi)) : RobotInput::Zero();
    }
    // The hooks start from a point within the rate bounds too (a no-op
    // without acceleration limits).
    if (problem.robot.has_rate_limit()) make_rate_feasible(problem, u);
  } else {
    reference_guess(problem, u);
  }

  const MpcHookResult hook = do_solve(problem, *workspace, u);
  out.iterations = hook.iterations;
  if (hook.timed_out) {
    out.status = MpcStatus::kTimeout;
    use_fallback();
    finish();
    return;
  }
  bool finite = true;
  for (const RobotInput& v : out.inputs) finite = finite && v.allFinite();
  if (!finite) {
    out.status = MpcStatus::kNumericalError;
    out.cause.kind = ConstraintKind::kInvalid;
    out.claim_rejected = hook.claims_feasible;
    use_fallback();
    finish();
    return;
  }
  const MpcEvaluation ev = evaluate(problem, out.inputs, out.states, {});
  out.max_violation = ev.max_violation;
  out.cost = ev.cost;
  if (ev.finite && ev.max_violation <= kFeasibleTolerance) {
    out.status = hook.converged ? MpcStatus::kOptimal : MpcStatus::kFeasible;
  } else {
    out.status = ev.finite ? MpcStatus::kInfeasible : MpcStatus::kNumericalError;
    out.claim_rejected = hook.claims_feasible;
    out.cause = ev.worst;
    use_fallback();
  }
  finish();
}

const std::vector<MpcSolverEntry>& mpc_solver_registry() {
  static const std::vector<MpcSolverEntry> registry = [] {
    std::vector<MpcSolverEntry> r{
        {"ipopt",
         "IPOPT interior point (exact gradients, L-BFGS Hessian): the optimality reference",
         [](const ControlConfig& c) { return make_ipopt_solver(c); }},
        {"mppi", "model predictive path integral: batched sampled rollouts, softmin update",
         [](const ControlConfig& c) { return make_mppi_solver(c); }},
        {"native", "Gauss-Newton SQP, condensed dense QP (Goldfarb-Idnani), l1 merit line search",
         [](const ControlConfig& c) { return make_native_solver(c); }},
    };
    std::sort(r.begin(), r.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
    return r;
  }();
  return registry;
}

std::vector<std::string> mpc_solver_names() {
  std::vector<std::string> names;
  for (const auto& e : mpc_solver_registry()) names.push_back(e.name);
  return names;
}

std::unique_ptr<MpcSolver> make_mpc_solver(const std::string& name, const ControlConfig& config) {
  for (const auto& e : mpc_solver_registry()) {
    if (e.name == name) return e.make(config);
  }
  std::string known;
  for (const auto& e : mpc_solver_registry()) known += (known.empty() ? "" : ", ") + e.name;
  throw InputError({}, "control.solver",
                   "unknown MPC solver '" + name + "' (known: " + known + ")");
}

}  // namespace strata
