#include "strata/hybrid/robot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace strata {
namespace {

TEST(RobotFlow, Z1IsThePapersEquation) {
  const RobotState x(1.0, 2.0, 0.3);
  const RobotInput u(0.8, -0.25);
  const double dt = 0.1;
  const RobotState next = robot_flow(RobotLocation::kZ1, x, u, dt);
  EXPECT_DOUBLE_EQ(next[0], 1.0 + std::sin(0.3) * 0.8 * dt);
  EXPECT_DOUBLE_EQ(next[1], 2.0 + std::cos(0.3) * 0.8 * dt);
  EXPECT_DOUBLE_EQ(next[2], 0.3 + -0.25 * dt);
}

TEST(RobotFlow, Z2MovesAtHalfSpeed) {
  const RobotState x(0.0, 0.0, 1.1);
  const RobotInput u(1.0, 0.5);
  const RobotState next = robot_flow(RobotLocation::kZ2, x, u, 0.1);
  EXPECT_DOUBLE_EQ(next[0], 0.5 * std::sin(1.1) * 1.0 * 0.1);
  EXPECT_DOUBLE_EQ(next[1], 0.5 * std::cos(1.1) * 1.0 * 0.1);
  EXPECT_DOUBLE_EQ(next[2], 1.1 + 0.5 * 0.5 * 0.1);
}

TEST(RobotFlow, HeadingZeroDrivesAlongX2) {
  const RobotState next =
      robot_flow(RobotLocation::kZ1, RobotState(0, 0, 0), RobotInput(1, 0), 1.0);
  EXPECT_NEAR(next[0], 0.0, 1e-15);
  EXPECT_NEAR(next[1], 1.0, 1e-15);
}

TEST(RobotFlow, JacobiansMatchFiniteDifferences) {
  const RobotState x(0.4, -1.0, 2.2);
  const RobotInput u(0.7, 0.3);
  for (RobotLocation z : {RobotLocation::kZ1, RobotLocation::kZ2}) {
    Eigen::Matrix3d a;
    Eigen::Matrix<double, 3, 2> b;
    robot_flow_jacobians(z, x, u, 0.1, &a, &b);
    const double h = 1e-6;
    for (int j = 0; j < 3; ++j) {
      RobotState xp = x, xm = x;
      xp[j] += h;
      xm[j] -= h;
      const Eigen::Vector3d fd = (robot_flow(z, xp, u, 0.1) - robot_flow(z, xm, u, 0.1)) / (2 * h);
      EXPECT_LT((fd - a.col(j)).norm(), 1e-8);
    }
    for (int j = 0; j < 2; ++j) {
      RobotInput up = u, um = u;
      up[j] += h;
      um[j] -= h;
      const Eigen::Vector3d fd = (robot_flow(z, x, up, 0.1) - robot_flow(z, x, um, 0.1)) / (2 * h);
      EXPECT_LT((fd - b.col(j)).norm(), 1e-8);
    }
  }
}

TEST(RobotLocationGuard, StrictlyInsideTheSlowCircle) {
  const std::vector<Vec2> persons{{0.0, 0.0}, {5.0, 0.0}};
  EXPECT_EQ(robot_location_at({0.5, 0.0}, persons, 1.0), RobotLocation::kZ2);
  EXPECT_EQ(robot_location_at({1.0, 0.0}, persons, 1.0), RobotLocation::kZ1);
  EXPECT_EQ(robot_location_at({4.2, 0.0}, persons, 1.0), RobotLocation::kZ2);
  EXPECT_EQ(robot_location_at({2.5, 0.0}, persons, 1.0), RobotLocation::kZ1);
  EXPECT_EQ(robot_location_at({0.0, 0.0}, {}, 1.0), RobotLocation::kZ1);
}

}  // namespace
}  // namespace strata
