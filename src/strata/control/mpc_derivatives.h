#pragma once
/// @file
/// Analytic first derivatives of the condensed MPC problem (mpc_problem.h)
/// with respect to the stacked inputs u = (u_0, .., u_{H−1}) ∈ R^{2H}, for a
/// fixed location sequence z_0..z_H (the one of the simulated iterate; the
/// guard's derivative is zero almost everywhere). Shared by the native and
/// the IPOPT solver; checked against finite differences in the tests.

#include <Eigen/Core>
#include <span>

#include "strata/control/mpc_problem.h"

namespace strata {

/// S = ∂(x_1..x_H)/∂u, 3H × 2H, lower block triangular:
/// ∂x_{j+1}/∂u_j = B_j, ∂x_{j+1}/∂u_i = A_j ∂x_j/∂u_i (i < j).
/// `s` must be sized 3H × 2H (it is overwritten, not resized).
void input_sensitivities(const MpcProblem& p, std::span<const RobotState> states,
                         std::span<const RobotLocation> locations,
                         std::span<const RobotInput> inputs, Eigen::Ref<Eigen::MatrixXd> s);

/// ∇_u J into `grad` (2H) given the states and S; returns J.
double cost_gradient(const MpcProblem& p, std::span<const RobotState> states,
                     std::span<const RobotInput> inputs, const Eigen::Ref<const Eigen::MatrixXd>& s,
                     Eigen::Ref<Eigen::VectorXd> grad);

/// ∇_u c_l into `grad` (2H) for constraint l of MpcProblem::num_constraints();
/// returns c_l.
double constraint_gradient(const MpcProblem& p, std::span<const RobotState> states,
                           const Eigen::Ref<const Eigen::MatrixXd>& s, int l,
                           Eigen::Ref<Eigen::VectorXd> grad);

}  // namespace strata
