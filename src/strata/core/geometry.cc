#include "strata/core/geometry.h"

#include <algorithm>
#include <cmath>

namespace strata {

double wrap_angle(double a) {
  if (!std::isfinite(a)) return a;
  constexpr double two_pi = 2.0 * std::numbers::pi;
  a = std::fmod(a, two_pi);
  if (a <= -std::numbers::pi) a += two_pi;
  if (a > std::numbers::pi) a -= two_pi;
  return a;
}

double distance_point_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0.0) return (p - a).norm();
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

double min_distance_linear_motion(const Vec2& a0, const Vec2& a1, const Vec2& b0,
                                  const Vec2& b1) {
  // Relative motion d(t) = d0 + t (d1 − d0), t in [0, 1]: its closest approach
  // to the origin is the point-segment distance to the origin.
  return distance_point_segment(Vec2::Zero(), a0 - b0, a1 - b1);
}

}  // namespace strata
