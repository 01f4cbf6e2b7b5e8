#include "strata/executive/fault_solver.h"

#include "strata/executive/components.h"
#include "strata/executive/faults.h"

namespace strata {
namespace {

class TimeoutSolver final : public MpcSolver {
 public:
  TimeoutSolver(std::unique_ptr<MpcSolver> inner, const MissionContext& ctx)
      : MpcSolver(inner->name()), inner_(std::move(inner)), ctx_(ctx) {}

 private:
  std::unique_ptr<MpcWorkspace> do_make_workspace(const MpcDims& dims) const override {
    return make_workspace_of(*inner_, dims);
  }
  MpcHookResult do_solve(const MpcProblem& problem, MpcWorkspace& workspace,
                         std::span<RobotInput> inputs) const override {
    if (ctx_.faults->solver_timeout(ctx_.world->time_s())) return {.timed_out = true};
    return solve_hook_of(*inner_, problem, workspace, inputs);
  }

  std::unique_ptr<MpcSolver> inner_;
  const MissionContext& ctx_;
};

}  // namespace

std::unique_ptr<MpcSolver> with_solver_faults(std::unique_ptr<MpcSolver> solver,
                                              const MissionContext& ctx) {
  if (ctx.faults == nullptr || !ctx.faults->has(FaultKind::kSolverTimeout)) return solver;
  return std::make_unique<TimeoutSolver>(std::move(solver), ctx);
}

}  // namespace strata
