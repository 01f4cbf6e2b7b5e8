#include "strata/hybrid/robot_automaton.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace strata {
namespace {

SharedVariables persons_at(const std::vector<Vec2>& persons) {
  SharedVariables shared;
  shared.set(kPersonPositionsVar, flatten_positions(persons));
  return shared;
}

TEST(RobotAutomaton, FlowsAreThePapersEquations) {
  const HybridAutomaton ha = make_robot_automaton(RobotParams{});
  const double dt = 0.1, phi = 0.7, v = 0.6, w = -0.3;
  Eigen::VectorXd u(2);
  u << v, w;
  for (LocationId z : {kRobotZ1, kRobotZ2}) {
    const double k = z == kRobotZ2 ? 0.5 : 1.0;
    // The persons are placed so that no transition fires from either location.
    const SharedVariables shared =
        z == kRobotZ1 ? persons_at({Vec2(50.0, 50.0)}) : persons_at({Vec2(1.1, 2.1)});
    HybridState s{.location = z, .x = Eigen::Vector3d(1.0, 2.0, phi)};
    const StepResult r = ha.step(s, u, shared, dt);
    EXPECT_FALSE(r.fired);
    EXPECT_DOUBLE_EQ(s.x[0], 1.0 + k * std::sin(phi) * v * dt);
    EXPECT_DOUBLE_EQ(s.x[1], 2.0 + k * std::cos(phi) * v * dt);
    EXPECT_DOUBLE_EQ(s.x[2], phi + k * w * dt);
  }
}

TEST(RobotAutomaton, SwitchesToZ2OnTheStepTheGuardBecomesTrueAndBack) {
  RobotParams params;
  params.slow_radius_m = 1.0;
  const HybridAutomaton ha = make_robot_automaton(params);
  const Eigen::VectorXd stop = Eigen::Vector2d::Zero();
  HybridState s{.location = kRobotZ1, .x = Eigen::Vector3d(0.0, 0.0, 0.0)};
  // A person walks along x towards the robot, 0.1 m per step: distance 1.3, 1.2, ... 0.5, then
  // away.
  int entered = -1, left = -1;
  for (int k = 0; k < 20; ++k) {
    const double d = k <= 8 ? 1.3 - 0.1 * k : 0.5 + 0.1 * (k - 8);
    const StepResult r = ha.step(s, stop, persons_at({Vec2(d, 0.0)}), 0.1);
    if (r.fired && s.location == kRobotZ2) entered = k;
    if (r.fired && s.location == kRobotZ1) left = k;
    EXPECT_EQ(s.location, d < 1.0 ? kRobotZ2 : kRobotZ1) << "step " << k << " distance " << d;
  }
  EXPECT_EQ(entered, 4);  // d = 0.9 is the first distance below r_slow
  EXPECT_EQ(left, 13);    // d = 1.0 is not inside the open circle any more
}

TEST(RobotAutomaton, Z2HalvesTheDistanceDrivenOnTheSwitchingStep) {
  RobotParams params;
  params.slow_radius_m = 1.2;
  const HybridAutomaton ha = make_robot_automaton(params);
  Eigen::VectorXd u(2);
  u << 1.0, 0.0;
  HybridState s{.location = kRobotZ1, .x = Eigen::Vector3d(0.0, 0.0, 0.0)};
  ha.step(s, u, persons_at({Vec2(0.0, 1.0)}), 0.1);  // inside r_slow = 1.2 already at t_k
  EXPECT_EQ(s.location, kRobotZ2);
  EXPECT_DOUBLE_EQ(s.x[1], 0.05);
}

TEST(RobotAutomaton, NoPersonsMeansZ1AndInputsAreBounded) {
  RobotParams params;
  params.speed_max_m_s = 0.5;
  const HybridAutomaton ha = make_robot_automaton(params);
  Eigen::VectorXd u(2);
  u << 2.0, 0.0;
  HybridState s{.location = kRobotZ1, .x = Eigen::Vector3d(0.0, 0.0, 0.0)};
  const StepResult r = ha.step(s, u, SharedVariables{}, 1.0);
  EXPECT_TRUE(r.input_saturated);
  EXPECT_EQ(s.location, kRobotZ1);
  EXPECT_DOUBLE_EQ(s.x[1], 0.5);
  EXPECT_EQ(ha.initial_location(s.x, persons_at({Vec2(0.0, 0.6)})), kRobotZ2);
}

}  // namespace
}  // namespace strata
