#include "strata/core/geometry.h"

#include <gtest/gtest.h>

#include <cmath>

namespace strata {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Geometry, WrapAngleIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrap_angle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
  EXPECT_NEAR(wrap_angle(3 * kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(-0.5 - 4 * kPi), -0.5, 1e-12);
}

TEST(Geometry, YawAndPhiAreRep103Conversions) {
  // φ = 0 points along +y, which is REP-103 yaw π/2.
  EXPECT_NEAR(yaw_from_phi(0.0), kPi / 2, 1e-15);
  EXPECT_NEAR(yaw_from_phi(kPi / 2), 0.0, 1e-15);
  EXPECT_NEAR(phi_from_yaw(yaw_from_phi(1.234)), 1.234, 1e-12);
}

TEST(Geometry, PointSegmentDistance) {
  EXPECT_DOUBLE_EQ(distance_point_segment({0, 1}, {-1, 0}, {1, 0}), 1.0);
  EXPECT_DOUBLE_EQ(distance_point_segment({3, 4}, {0, 0}, {0, 0}), 5.0);
  EXPECT_DOUBLE_EQ(distance_point_segment({2, 0}, {-1, 0}, {1, 0}), 1.0);
}

TEST(Geometry, SweptDistanceCatchesCrossingBetweenSamples) {
  // Both endpoints are 2 m apart, but the two points pass through each other.
  EXPECT_NEAR(min_distance_linear_motion({-1, 0}, {1, 0}, {1, 0}, {-1, 0}), 0.0, 1e-12);
  EXPECT_NEAR(min_distance_linear_motion({0, 0}, {1, 0}, {0, 2}, {1, 2}), 2.0, 1e-12);
}

}  // namespace
}  // namespace strata
