#pragma once
/// @file
/// The solver_timeout fault (faults.h) as an MpcSolver that wraps the real
/// one: while the mission's schedule has a timeout active, every solve ends
/// with MpcStatus::kTimeout and the braking fallback; otherwise the wrapped
/// solver's hook runs unchanged (same name, same workspace, same answers).

#include <memory>

#include "strata/control/mpc_solver.h"

namespace strata {

struct MissionContext;

/// `solver` itself when the mission's schedule has no solver_timeout, else
/// the wrapper (reading the time from the mission's world). `ctx` must
/// outlive the returned solver.
std::unique_ptr<MpcSolver> with_solver_faults(std::unique_ptr<MpcSolver> solver,
                                              const MissionContext& ctx);

}  // namespace strata
