#pragma once
/// @file
/// Planar geometry shared by all layers. SI units, radians.
///
/// Heading convention (SPEC §4): inside the robot model the paper's φ is kept,
/// measured from the x2 (y) axis, so that ẋ1 = sin φ·v and ẋ2 = cos φ·v.
/// Exported poses also give the ROS REP-103 yaw, yaw = π/2 − φ.

#include <Eigen/Core>
#include <numbers>

namespace strata {

using Vec2 = Eigen::Vector2d;

/// A planar pose in the paper's convention: position (x1, x2) and heading φ.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double phi = 0.0;  ///< heading from the +y axis towards +x, rad

  Vec2 position() const { return {x, y}; }
};

/// Wraps an angle to (−π, π].
double wrap_angle(double a);

/// REP-103 yaw (from +x, counter-clockwise) of a paper heading φ, wrapped.
inline double yaw_from_phi(double phi) { return wrap_angle(std::numbers::pi / 2 - phi); }
/// Paper heading φ of a REP-103 yaw, wrapped.
inline double phi_from_yaw(double yaw) { return wrap_angle(std::numbers::pi / 2 - yaw); }

/// Distance from point p to segment [a, b].
double distance_point_segment(const Vec2& p, const Vec2& a, const Vec2& b);

/// Smallest distance between two points moving linearly over the same time
/// interval, a from a0 to a1 and b from b0 to b1 (the swept collision check).
double min_distance_linear_motion(const Vec2& a0, const Vec2& a1, const Vec2& b0, const Vec2& b1);

}  // namespace strata
