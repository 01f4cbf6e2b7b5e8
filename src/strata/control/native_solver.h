#pragma once
/// @file
/// The native MPC solver: a structure-exploiting Gauss-Newton SQP on the
/// condensed problem (decision variables u_0..u_{H−1} only; the states follow
/// by simulation).
///
/// The paper's sequential scheme, realised as: the optimiser proposes inputs
/// (the QP step), the automaton and the person predictions are simulated
/// exactly (states, locations, constraint slacks), J plus an ℓ1 penalty of the
/// violations is evaluated (the merit of a backtracking line search), iterate
/// until the step vanishes.
///
/// One iteration: forward sensitivities S = ∂x/∂u (lower block triangular,
/// computed by the recursion S_{p+1} = A_p S_p, ∂x_{p+1}/∂u_p = B_p), the
/// Gauss-Newton Hessian 2 SᵀWS (+ the input-rate term), the constraints
/// linearised through S (person separation and static clearance at every step,
/// the goal region at the end; constraints with more slack than
/// `relevance_distance_m` are left out), the input box and the input-rate
/// bounds (|u_j − u_{j−1}| ≤ a·Δt, linear in u) kept exactly, and the
/// QP solved by a dense dual active-set method (dense_qp.h).
///
/// Locations (z1/z2): within one linearisation the location sequence is
/// fixed to the one of the current iterate (the guard has zero derivative
/// almost everywhere); every trial point of the line search is re-simulated
/// with the exact guard, so locations update between iterations and the
/// returned solution is exact. A run that stays infeasible without the
/// violation shrinking by a tenth over `stall_window` iterations stops early;
/// if the run from the initial guess ends infeasible and standing still is
/// feasible, one more run starts from the braking fallback.
///
/// All scratch memory lives in the workspace; solve() does not allocate.

#include <memory>

#include "strata/control/mpc_solver.h"

namespace strata {

std::unique_ptr<MpcSolver> make_native_solver(const ControlConfig& config);

}  // namespace strata
