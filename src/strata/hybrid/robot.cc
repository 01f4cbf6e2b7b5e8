#include "strata/hybrid/robot.h"

#include <cmath>

namespace strata {

const char* to_string(RobotLocation z) {
  return z == RobotLocation::kZ2 ? "z2" : "z1";
}

RobotState robot_flow(RobotLocation z, const RobotState& x, const RobotInput& u, double dt_s) {
  const double k = location_speed_factor(z) * dt_s;
  return {x[0] + k * std::sin(x[2]) * u[0], x[1] + k * std::cos(x[2]) * u[0], x[2] + k * u[1]};
}

void robot_flow_jacobians(RobotLocation z, const RobotState& x, const RobotInput& u, double dt_s,
                          Eigen::Matrix3d* a, Eigen::Matrix<double, 3, 2>* b) {
  const double k = location_speed_factor(z) * dt_s;
  const double s = std::sin(x[2]), c = std::cos(x[2]);
  if (a) {
    a->setIdentity();
    (*a)(0, 2) = k * c * u[0];
    (*a)(1, 2) = -k * s * u[0];
  }
  if (b) {
    b->setZero();
    (*b)(0, 0) = k * s;
    (*b)(1, 0) = k * c;
    (*b)(2, 1) = k;
  }
}

bool near_any_person(const Vec2& position, std::span<const Vec2> persons, double slow_radius_m) {
  const double r2 = slow_radius_m * slow_radius_m;
  for (const Vec2& p : persons) {
    if ((p - position).squaredNorm() < r2) return true;
  }
  return false;
}

}  // namespace strata
