#pragma once
/// @file
/// The optimality reference: the condensed MPC problem (decision variables
/// u_0..u_{H−1}, input box as variable bounds — for u_0 tightened by its rate
/// bound against the applied input —, person separation, static clearance and
/// goal region as constraints g_l(u) ≥ 0, the input-rate bounds as linear
/// constraints −a·Δt ≤ u_j − u_{j−1} ≤ a·Δt) solved by IPOPT's
/// interior-point method through its C++ TNLP interface, with exact first
/// derivatives (mpc_derivatives.h) and a limited-memory (L-BFGS) Hessian.
///
/// The paper's sequential scheme, realised as: IPOPT proposes inputs, every
/// evaluation of J, g and their gradients simulates the automaton and the
/// persons exactly, IPOPT iterates until its KKT tolerance is met.
///
/// Locations (z1/z2): each evaluation re-simulates with the exact guard, so
/// the location sequence follows the current iterate; derivatives treat it as
/// fixed (zero derivative of the guard almost everywhere). J is therefore
/// piecewise smooth; IPOPT is a local method and the answer is verified by
/// exact simulation like every other solver's.
///
/// Set up as a user would tune it (control_config.h IpoptSolverConfig): tol
/// 1e-6, mu_strategy adaptive, and a warm start when the initial guess is the
/// previous answer shifted one step (as shift_inputs makes it): then the
/// multipliers of that answer, shifted the same way, start the solve with
/// warm_start_init_point and a small initial barrier parameter. Otherwise (a
/// guess from elsewhere) the solve starts cold.
///
/// The IpoptApplication lives in the workspace (set up once); solve() builds
/// one TNLP per call and therefore allocates — it is the reference, not the
/// fast path.

#include <memory>

#include "strata/control/mpc_solver.h"

namespace strata {

std::unique_ptr<MpcSolver> make_ipopt_solver(const ControlConfig& config);

}  // namespace strata
