#include "strata/control/mpc_derivatives.h"

#include <cmath>

namespace strata {

void input_sensitivities(const MpcProblem& p, std::span<const RobotState> states,
                         std::span<const RobotLocation> locations,
                         std::span<const RobotInput> inputs, Eigen::Ref<Eigen::MatrixXd> s) {
  const int h = p.horizon();
  s.setZero();
  for (int j = 0; j < h; ++j) {
    const std::size_t js = static_cast<std::size_t>(j);
    Eigen::Matrix3d a;
    Eigen::Matrix<double, 3, 2> b;
    robot_flow_jacobians(locations[js], states[js], inputs[js], p.config.dt_s, &a, &b);
    const int row = 3 * j;
    if (j > 0) {
      // A_j = I + (column 2 terms): rows 0 and 1 pick up the heading row.
      s.block(row, 0, 3, 2 * j) = s.block(row - 3, 0, 3, 2 * j);
      s.block(row, 0, 1, 2 * j) += a(0, 2) * s.block(row - 1, 0, 1, 2 * j);
      s.block(row + 1, 0, 1, 2 * j) += a(1, 2) * s.block(row - 1, 0, 1, 2 * j);
    }
    s.block<3, 2>(row, 2 * j) = b;
  }
}

double cost_gradient(const MpcProblem& p, std::span<const RobotState> states,
                     std::span<const RobotInput> inputs, const Eigen::Ref<const Eigen::MatrixXd>& s,
                     Eigen::Ref<Eigen::VectorXd> grad) {
  const int h = p.horizon();
  const double wh = p.config.heading_weight, rho = p.config.input_rate_weight;
  grad.setZero();
  double cost = 0.0;
  for (int j = 0; j < h; ++j) {
    const RobotState& x = states[static_cast<std::size_t>(j + 1)];
    const RobotState& y = p.reference[static_cast<std::size_t>(j)];
    const double ex = x[0] - y[0], ey = x[1] - y[1], ep = wrap_angle(x[2] - y[2]);
    cost += ex * ex + ey * ey + wh * ep * ep;
    const int cols = 2 * (j + 1);
    grad.head(cols) += 2.0 * (ex * s.row(3 * j).head(cols) + ey * s.row(3 * j + 1).head(cols) +
                              wh * ep * s.row(3 * j + 2).head(cols))
                                 .transpose();
  }
  if (rho > 0.0) {
    RobotInput prev = p.previous_input;
    for (int j = 0; j < h; ++j) {
      const RobotInput du = inputs[static_cast<std::size_t>(j)] - prev;
      cost += rho * du.squaredNorm();
      grad.segment<2>(2 * j) += 2.0 * rho * du;
      if (j > 0) grad.segment<2>(2 * (j - 1)) -= 2.0 * rho * du;
      prev = inputs[static_cast<std::size_t>(j)];
    }
  }
  return cost;
}

double constraint_gradient(const MpcProblem& p, std::span<const RobotState> states,
                           const Eigen::Ref<const Eigen::MatrixXd>& s, int l,
                           Eigen::Ref<Eigen::VectorXd> grad) {
  Vec2 gpos;
  int step = 0;
  const double c = constraint_value(p, states, l, &gpos, &step, nullptr, nullptr);
  grad.setZero();
  const int row = 3 * (step - 1);
  const int cols = 2 * step;
  grad.head(cols) =
      (gpos[0] * s.row(row).head(cols) + gpos[1] * s.row(row + 1).head(cols)).transpose();
  return c;
}

}  // namespace strata
