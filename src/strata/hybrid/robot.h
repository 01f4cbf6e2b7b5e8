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
#include <numbers>
#include <span>

#include "strata/core/geometry.h"

namespace strata {

using RobotState = Eigen::Vector3d;  ///< (x1 m, x2 m, φ rad)
using RobotInput = Eigen::Vector2d;  ///< (v m/s, ω rad/s)

enum class RobotLocation : int { kZ1 = 0, kZ2 = 1 };

const char* to_string(RobotLocation z);

/// PAL Robotics' PMB2 base (below): linear and angular acceleration limits.
inline constexpr double kPmb2AccelLimitMS2 = 1.0;
inline constexpr double kPmb2TurnAccelLimitRadS2 = 2.0 * std::numbers::pi / 3.0;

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
  /// |dv/dt| and |dω/dt| the base can follow. The paper's robot changes its
  /// input at once (infinity gives back exactly that model). The defaults are
  /// those of PAL Robotics' PMB2 base (the base of TIAGo), whose speed bounds
  /// the defaults above already are: its diff_drive_controller configuration
  /// (pal-robotics/pmb2_robot, pmb2_controller_configuration/config/
  /// mobile_base_controller.yaml) limits linear acceleration to 1.0 m/s² and
  /// angular acceleration to 120 °/s² = 2π/3 rad/s² (kPmb2AccelLimitMS2 and
  /// kPmb2TurnAccelLimitRadS2 above); from full speed the robot then needs 1 s and 0.5 m to stop.
  /// The default is still the paper's robot: the executive's evasion
  /// heuristics assume a robot that stops at once, and with the PMB2 limits
  /// they drive it into walls (README, "A robot that cannot stop at once").
  double accel_limit_m_s2 = std::numeric_limits<double>::infinity();
  double turn_accel_limit_rad_s2 = std::numeric_limits<double>::infinity();

  RobotInput input_min() const { return {speed_min_m_s, turn_rate_min_rad_s}; }
  RobotInput input_max() const { return {speed_max_m_s, turn_rate_max_rad_s}; }
  /// (|dv/dt|, |dω/dt|) limits; components may be infinite.
  RobotInput input_rate_limit() const { return {accel_limit_m_s2, turn_accel_limit_rad_s2}; }
  /// The largest change of each input component in one step of dt_s (a·Δt;
  /// infinite when the limit is).
  RobotInput input_step_limit(double dt_s) const { return input_rate_limit() * dt_s; }
  bool has_rate_limit() const {
    return accel_limit_m_s2 < std::numeric_limits<double>::infinity() ||
           turn_accel_limit_rad_s2 < std::numeric_limits<double>::infinity();
  }
};

/// The input the base applies when `wanted` is commanded after `previous`
/// for one step of dt_s: each component moved towards `wanted` by at most
/// a·Δt (the acceleration limits), then clamped to the input bounds. With
/// infinite limits this is the paper's model: `wanted` clamped to the bounds.
RobotInput limit_input_rate(const RobotParams& robot, const RobotInput& previous,
                            const RobotInput& wanted, double dt_s);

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
