#pragma once
/// @file
/// One interface for every MPC solver of the control layer, and the registry
/// by name. The public entry solve() is non-virtual: it validates the problem
/// (a NaN in the state or a prediction is rejected), calls the solver's hook,
/// rejects non-finite answers, verifies the answer by exact simulation
/// (mpc_problem.h evaluate) and replaces anything unusable by the braking
/// fallback — so every command leaving the control layer is finite and within
/// the input bounds and the input-rate bounds from previous_input, never
/// clamped into range.

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "strata/control/mpc_problem.h"

namespace strata {

enum class MpcStatus : int {
  kOptimal = 0,     ///< converged, feasible
  kFeasible,        ///< feasible, stopped before convergence (iteration limit)
  kInfeasible,      ///< no feasible solution found; `cause` says which constraint
  kInvalidProblem,  ///< the problem failed validation (NaN, dimensions)
  kNumericalError,  ///< the solver produced a non-finite answer
  kTimeout,         ///< no answer within the solver's time (the braking fallback)
};
const char* to_string(MpcStatus s);

/// Problem dimensions a workspace is allocated for.
struct MpcDims {
  int horizon = 10;
  int persons = 2;
  bool has_map = true;
  bool has_goal = false;
};
MpcDims dims_of(const MpcProblem& p);

struct MpcResult {
  MpcStatus status = MpcStatus::kInvalidProblem;
  std::vector<RobotInput> inputs;  ///< H inputs; the braking fallback unless ok()
  std::vector<RobotState> states;  ///< H + 1 states by exact simulation of `inputs`
  double cost = 0.0;               ///< J of `inputs` by exact simulation
  int iterations = 0;
  double max_violation = 0.0;   ///< of the solver's answer, on exact simulation
  ConstraintViolation cause;    ///< the worst violated constraint when infeasible
  double solve_time_us = 0.0;   ///< wall-clock time of solve()
  double solve_cpu_us = 0.0;    ///< CPU time of the calling thread in solve() (not preempted time)
  bool used_fallback = false;   ///< `inputs` is the braking fallback
  bool claim_rejected = false;  ///< the hook claimed feasibility that exact simulation refuted
  std::string message;          ///< why the problem was invalid (empty otherwise)

  bool ok() const { return status == MpcStatus::kOptimal || status == MpcStatus::kFeasible; }
};

/// Scratch memory of one solver for problems of given dimensions, allocated
/// once by make_workspace(); solve() does not allocate while the dimensions match.
class MpcWorkspace {
 public:
  virtual ~MpcWorkspace() = default;
  const MpcDims& dims() const { return dims_; }

 protected:
  explicit MpcWorkspace(MpcDims d) : dims_(d) {}

 private:
  MpcDims dims_;
};

/// What a hook returns (before verification by the base).
struct MpcHookResult {
  bool claims_feasible = false;
  bool converged = false;
  int iterations = 0;
  /// No answer in time: `inputs` are ignored, the result is kTimeout.
  bool timed_out = false;
};

class MpcSolver {
 public:
  virtual ~MpcSolver() = default;
  const std::string& name() const { return name_; }

  std::unique_ptr<MpcWorkspace> make_workspace(const MpcDims& dims) const;

  /// Solves `problem` starting from `warm_start` (H inputs; empty: the
  /// reference feed-forward guess). Never throws on bad data: an invalid
  /// problem gives kInvalidProblem with the fallback. The workspace is
  /// re-made if its dimensions do not match.
  MpcResult solve(const MpcProblem& problem, std::span<const RobotInput> warm_start,
                  std::unique_ptr<MpcWorkspace>& workspace) const;
  /// As solve(), into an existing result: with a matching workspace and a
  /// result already sized for H, this does not allocate (the native solver).
  void solve_into(const MpcProblem& problem, std::span<const RobotInput> warm_start,
                  std::unique_ptr<MpcWorkspace>& workspace, MpcResult& out) const;

 protected:
  explicit MpcSolver(std::string name) : name_(std::move(name)) {}
  /// The hooks of another solver, for a solver that wraps one (the fault
  /// injection of executive/fault_solver.h): the base's checks run once.
  static std::unique_ptr<MpcWorkspace> make_workspace_of(const MpcSolver& inner,
                                                         const MpcDims& dims) {
    return inner.do_make_workspace(dims);
  }
  static MpcHookResult solve_hook_of(const MpcSolver& inner, const MpcProblem& problem,
                                     MpcWorkspace& workspace, std::span<RobotInput> inputs) {
    return inner.do_solve(problem, workspace, inputs);
  }

 private:
  virtual std::unique_ptr<MpcWorkspace> do_make_workspace(const MpcDims& dims) const = 0;
  /// Improve `inputs` (holding the initial guess, within the bounds and the
  /// rate bounds) in place.
  /// The problem is valid and the workspace matches its dimensions.
  virtual MpcHookResult do_solve(const MpcProblem& problem, MpcWorkspace& workspace,
                                 std::span<RobotInput> inputs) const = 0;

  std::string name_;
};

/// Registry of solvers, sorted by name.
struct MpcSolverEntry {
  std::string name;
  std::string description;
  std::function<std::unique_ptr<MpcSolver>(const ControlConfig&)> make;
};
const std::vector<MpcSolverEntry>& mpc_solver_registry();
std::vector<std::string> mpc_solver_names();
/// Throws InputError naming the known solvers when `name` is unknown.
std::unique_ptr<MpcSolver> make_mpc_solver(const std::string& name, const ControlConfig& config);

}  // namespace strata
