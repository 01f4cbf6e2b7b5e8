#include "strata/hybrid/robot.h"

#include <algorithm>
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

RobotInput limit_input_rate(const RobotParams& robot, const RobotInput& previous,
                            const RobotInput& wanted, double dt_s) {
  const RobotInput step = robot.input_step_limit(dt_s);
  const RobotInput lo = robot.input_min(), hi = robot.input_max();
  RobotInput u;
  for (int c = 0; c < 2; ++c) {
    // An infinite step leaves `wanted` as it is (no inf − inf arithmetic);
    // max/min rather than std::clamp: bounds of a bad problem may be crossed.
    double v = wanted[c];
    if (std::isfinite(step[c]) && step[c] >= 0.0 && std::isfinite(previous[c])) {
      v = std::min(std::max(v, previous[c] - step[c]), previous[c] + step[c]);
    }
    u[c] = std::min(std::max(v, lo[c]), hi[c]);
  }
  return u;
}

bool near_any_person(const Vec2& position, std::span<const Vec2> persons, double slow_radius_m) {
  const double r2 = slow_radius_m * slow_radius_m;
  for (const Vec2& p : persons) {
    if ((p - position).squaredNorm() < r2) return true;
  }
  return false;
}

}  // namespace strata
