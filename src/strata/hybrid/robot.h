#pragma once
/// @file
/// The paper's robot on the control layer (SPEC §1.3): state x = (x1, x2, φ),
/// input u = (u1, u2) = (speed v, turn rate ω), two locations.
///
///   z1 (kitchen):            x⁺ = x + (sin φ·u1, cos φ·u1, u2)ᵀ·Δt
///   z2 (near a person):      x⁺ = x + 0.5·(sin φ·u1, cos φ·u1, u2)ᵀ·Δt
///
/// φ is measured from the x2 axis (see core/geometry.h). The robot is in z2
/// while its position lies inside a circle of radius r_slow around any person.

#include <Eigen/Core>
#include <limits>
#include <span>

#include "strata/core/geometry.h"

namespace strata {

using RobotState = Eigen::Vector3d;  ///< (x1 m, x2 m, φ rad)
using RobotInput = Eigen::Vector2d;  ///< (v m/s, ω rad/s)

enum class RobotLocation : int { kZ1 = 0, kZ2 = 1 };

const char* to_string(RobotLocation z);

/// The robot's physical parameters and input bounds.
struct RobotParams {
  double radius_m = 0.3;
  double speed_min_m_s = -0.2;
  double speed_max_m_s = 1.0;
  double turn_rate_min_rad_s = -1.0;
  double turn_rate_max_rad_s = 1.0;
  /// r_slow: z2 (half speed) inside this circle around a person. The paper
  /// gives no value; 0.8 m is the one the shipped kitchen was tuned with
  /// (scenarios/kitchen.yaml says why), so that a scenario that leaves it out
  /// drives like the kitchen.
  double slow_radius_m = 0.8;
  /// |u1(t_{k+1}) − u1(t_k)| ≤ accel_limit·Δt, |u2 ...| ≤ turn_accel_limit·Δt
  /// (∞: the paper's robot, which changes its input at once).
  double accel_limit_m_s2 = std::numeric_limits<double>::infinity();
  double turn_accel_limit_rad_s2 = std::numeric_limits<double>::infinity();

  RobotInput input_min() const { return {speed_min_m_s, turn_rate_min_rad_s}; }
  RobotInput input_max() const { return {speed_max_m_s, turn_rate_max_rad_s}; }
};

/// Speed factor of a location: 1 in z1, 0.5 in z2.
inline double location_speed_factor(RobotLocation z) {
  return z == RobotLocation::kZ2 ? 0.5 : 1.0;
}

/// One step of the discrete-time flow f(z, x, u), exactly the paper's equation.
RobotState robot_flow(RobotLocation z, const RobotState& x, const RobotInput& u, double dt_s);

/// Jacobians of robot_flow: A = ∂f/∂x (3x3), B = ∂f/∂u (3x2).
void robot_flow_jacobians(RobotLocation z, const RobotState& x, const RobotInput& u, double dt_s,
                          Eigen::Matrix3d* a, Eigen::Matrix<double, 3, 2>* b);

/// The guard of z1 → z2 (and its negation z2 → z1): is the position inside the
/// slow circle (distance < r_slow) of any person?
bool near_any_person(const Vec2& position, std::span<const Vec2> persons, double slow_radius_m);

/// The location the robot is in at `position`.
inline RobotLocation robot_location_at(const Vec2& position, std::span<const Vec2> persons,
                                       double slow_radius_m) {
  return near_any_person(position, persons, slow_radius_m) ? RobotLocation::kZ2
                                                           : RobotLocation::kZ1;
}

}  // namespace strata
