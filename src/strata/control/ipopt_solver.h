#pragma once
/// @file
/// The optimality reference: the condensed MPC problem (decision variables
/// u_0..u_{H−1}, input box as variable bounds, person separation, static
/// clearance and goal region as constraints g_l(u) ≥ 0) solved by IPOPT's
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
/// The IpoptApplication lives in the workspace (set up once); solve() builds
/// one TNLP per call and therefore allocates — it is the reference, not the
/// fast path.

#include <memory>

#include "strata/control/mpc_solver.h"

namespace strata {

std::unique_ptr<MpcSolver> make_ipopt_solver(const ControlConfig& config);

}  // namespace strata
