#include "strata/control/passive_safety.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace strata {
namespace {

RobotParams limited_robot() {
  RobotParams r;
  r.accel_limit_m_s2 = 1.0;
  r.turn_accel_limit_rad_s2 = 2.0;
  return r;
}

// A person walking at constant velocity, forecast exactly: one hypothesis.
PersonForecast exact_forecast(const Vec2& at, const Vec2& v, double t0, double horizon_s) {
  PersonForecast f;
  f.person = 0;
  f.name = "p";
  f.radius_m = 0.25;
  f.t0_s = t0;
  f.step_s = 0.1;
  ForecastHypothesis h;
  const int steps = static_cast<int>(std::lround(horizon_s / f.step_s));
  for (int k = 0; k <= steps; ++k) h.positions.push_back(at + v * (k * f.step_s));
  f.hypotheses.push_back(h);
  return f;
}

// Closest approach of two points moving linearly over one step.
double closest(const Vec2& a0, const Vec2& a1, const Vec2& b0, const Vec2& b1) {
  const Vec2 d0 = a0 - b0;
  const Vec2 dd = (a1 - b1) - d0;
  const double den = dd.squaredNorm();
  const double s = den > 1e-18 ? std::clamp(-d0.dot(dd) / den, 0.0, 1.0) : 0.0;
  return (d0 + s * dd).norm();
}

struct Outcome {
  bool starts_in_ics = false;
  int contacts_moving = 0;
  int contacts_at_rest = 0;
  int ics = 0;
};

// The robot starts at speed v0 heading north and wants to drive on north at
// full speed (a controller that ignores the person); the person walks
// straight at the point where the robot would be after tau seconds at full
// speed, from direction theta.
Outcome drive_at(double v0, double theta, double speed, double tau, bool filter) {
  const RobotParams robot = limited_robot();
  const double dt = 0.1;
  const BrakingCheckConfig cfg{.dt_s = dt, .min_weight = 0.15, .slow_radius_m = 0.8};
  RobotState x(0.0, 0.0, 0.0);
  RobotInput u(v0, 0.0);
  const RobotInput wanted(1.0, 0.0);
  const double reach = v0 * tau + 0.5 * std::max(0.0, tau - (1.0 - v0));  // at full speed
  const Vec2 meet(0.0, std::min(reach, tau));
  const Vec2 dir(std::cos(theta), std::sin(theta));
  Vec2 q = meet + speed * tau * dir;
  const Vec2 v = -speed * dir;
  Outcome out;
  {
    // Passive safety holds from outside the inevitable collision states:
    // a person who starts where even braking at once cannot avoid it (one
    // running up from behind, faster than the robot) is not a case of it.
    const PersonForecast f = exact_forecast(q, v, 0.0, 3.0);
    out.starts_in_ics =
        !check_braking(robot, x, braking_input(robot, u, dt), {&f, 1}, 0.0, cfg).safe;
  }
  bool in_contact = false;
  for (int k = 0; k < 100; ++k) {
    const double t = k * dt;
    const PersonForecast f = exact_forecast(q, v, t, 3.0);
    RobotInput applied = limit_input_rate(robot, u, wanted, dt);
    if (filter) {
      const SafeCommand s = passive_safety(robot, x, u, wanted, {&f, 1}, t, cfg);
      applied = s.input;
      out.ics += s.ics ? 1 : 0;
    }
    const bool near = (q - x.head<2>()).norm() < cfg.slow_radius_m;
    const RobotState x1 =
        robot_flow(near ? RobotLocation::kZ2 : RobotLocation::kZ1, x, applied, dt);
    const Vec2 q1 = q + v * dt;
    const bool contact = closest(x.head<2>(), x1.head<2>(), q, q1) < robot.radius_m + f.radius_m;
    if (contact && !in_contact) {
      if (std::abs(applied[0]) > 1e-9) {
        ++out.contacts_moving;
      } else {
        ++out.contacts_at_rest;
      }
    }
    in_contact = contact;
    x = x1;
    q = q1;
    u = applied;
  }
  return out;
}

TEST(PassiveSafety, EveryContactFromAnyDirectionAndSpeedHappensAtRest) {
  int cases = 0, excluded = 0, moving = 0, at_rest = 0, ics = 0, unfiltered_moving = 0;
  for (const double v0 : {0.0, 1.0}) {
    for (int d = 0; d < 16; ++d) {
      const double theta = d * std::numbers::pi / 8.0;
      for (const double speed : {0.5, 1.0, 1.5, 2.0}) {
        for (const double tau : {2.0, 3.0, 4.0}) {
          const Outcome o = drive_at(v0, theta, speed, tau, true);
          if (o.starts_in_ics) {
            ++excluded;
            // Only a person coming from behind the robot can start there.
            EXPECT_LT(std::sin(theta), 0.0) << "theta " << theta << " speed " << speed;
            continue;
          }
          ++cases;
          moving += o.contacts_moving;
          at_rest += o.contacts_at_rest;
          ics += o.ics;
          unfiltered_moving += drive_at(v0, theta, speed, tau, false).contacts_moving;
          EXPECT_EQ(o.contacts_moving, 0)
              << "v0 " << v0 << " theta " << theta << " speed " << speed << " tau " << tau;
          EXPECT_EQ(o.ics, 0) << "v0 " << v0 << " theta " << theta << " speed " << speed;
        }
      }
    }
  }
  RecordProperty("cases", cases);
  RecordProperty("excluded_starting_in_ics", excluded);
  RecordProperty("contacts_at_rest", at_rest);
  RecordProperty("contacts_moving_without_the_check", unfiltered_moving);
  EXPECT_EQ(moving, 0);
  EXPECT_EQ(ics, 0);
  EXPECT_LT(excluded, cases / 10);
  // The persons do walk into the robot (it stood in their way) and without
  // the check the robot drives into most of them: the test can fail.
  EXPECT_GT(at_rest, 0);
  EXPECT_GT(unfiltered_moving, cases / 2);
}

TEST(PassiveSafety, BrakingFollowsTheAccelerationLimits) {
  const RobotParams robot = limited_robot();
  const RobotInput b = braking_input(robot, RobotInput(0.55, -0.1), 0.1);
  EXPECT_NEAR(b[0], 0.45, 1e-12);
  EXPECT_NEAR(b[1], 0.0, 1e-12);
  RobotParams paper;  // the paper's robot: stops at once
  paper.accel_limit_m_s2 = std::numeric_limits<double>::infinity();
  paper.turn_accel_limit_rad_s2 = std::numeric_limits<double>::infinity();
  EXPECT_EQ(braking_input(paper, RobotInput(1.0, 1.0), 0.1), RobotInput::Zero());
  EXPECT_EQ(limit_input_rate(paper, RobotInput::Zero(), RobotInput(0.7, -0.3), 0.1),
            RobotInput(0.7, -0.3));
  EXPECT_NEAR(limit_input_rate(robot, RobotInput::Zero(), RobotInput(0.7, -0.3), 0.1)[0], 0.1,
              1e-12);
}

TEST(PassiveSafety, AStandingRobotIsSafeAndANonFiniteCommandIsNeverApplied) {
  const RobotParams robot = limited_robot();
  const PersonForecast f = exact_forecast({0.0, 0.5}, {0.0, -1.0}, 0.0, 3.0);
  const BrakingCheckConfig cfg{};
  EXPECT_TRUE(check_braking(robot, RobotState::Zero(), RobotInput::Zero(), {&f, 1}, 0.0, cfg).safe);
  const SafeCommand s = passive_safety(robot, RobotState::Zero(), RobotInput(0.5, 0.0),
                                       RobotInput(std::nan(""), 0.0), {&f, 1}, 0.0, cfg);
  EXPECT_TRUE(s.input.allFinite());
  EXPECT_TRUE(s.braking);
  EXPECT_NEAR(s.input[0], 0.4, 1e-12);
  // Driving at 0.5 m/s towards a person 0.5 m ahead who walks at the robot:
  // no braking stays clear.
  EXPECT_TRUE(s.ics);
}

// Whatever the weights, no person is left out: a forecast split over seven
// hypotheses of weight 1/7 (each below the 0.15 threshold) still stops the
// robot short of the person standing in its way.
TEST(PassiveSafety, APersonWhoseHypothesesAreAllLightIsStillChecked) {
  const RobotParams robot = limited_robot();
  const BrakingCheckConfig cfg{.dt_s = 0.1, .min_weight = 0.15, .slow_radius_m = 0.8};
  const auto split = [](PersonForecast f, int n) {
    const ForecastHypothesis h = f.hypotheses.front();
    f.hypotheses.assign(static_cast<std::size_t>(n), h);
    for (ForecastHypothesis& x : f.hypotheses) x.weight = 1.0 / n;
    return f;
  };
  // At 0.5 m/s the robot needs 0.05 m for the tick and 0.125 m to brake: a
  // person standing 0.6 m ahead (centres) is within reach of the bodies.
  const PersonForecast near = split(exact_forecast({0.0, 0.6}, {0.0, 0.0}, 0.0, 3.0), 7);
  const PersonForecast far = split(exact_forecast({0.0, 3.0}, {0.0, 0.0}, 0.0, 3.0), 7);
  const RobotState x = RobotState::Zero();
  const RobotInput u(0.5, 0.0);
  EXPECT_FALSE(check_braking(robot, x, u, {&near, 1}, 0.0, cfg).safe);
  EXPECT_TRUE(check_braking(robot, x, u, {&far, 1}, 0.0, cfg).safe);
  const SafeCommand s = passive_safety(robot, x, u, RobotInput(0.8, 0.0), {&near, 1}, 0.0, cfg);
  EXPECT_TRUE(s.braking);
  EXPECT_NEAR(s.input[0], 0.4, 1e-12);
}

// The braking manoeuvre is checked against the map too: at 1 m/s the PMB2
// needs 0.5 m to stop, so a wall whose face is 0.4 m ahead of the robot's
// disc calls for braking now, with no person in sight. A robot that grazes
// the wall may still move away from it.
TEST(PassiveSafety, BrakingIsCheckedAgainstTheMap) {
  const RobotParams robot = limited_robot();
  // A 4 m x 4 m room at 5 cm with a wall across it at y = 3.0 .. 3.2.
  OccupancyGrid grid(80, 80, 0.05);
  for (int ix = 0; ix < 80; ++ix) {
    for (int iy = 60; iy < 64; ++iy) grid.set(ix, iy, CellState::kOccupied);
  }
  const DistanceField map(grid);
  BrakingCheckConfig cfg{.dt_s = 0.1, .min_weight = 0.15, .slow_radius_m = 0.8};
  const double face = 3.0 - robot.radius_m;
  const RobotState near(2.0, face - 0.4, 0.0);  // heading north, towards the wall
  const RobotInput fast(1.0, 0.0);
  EXPECT_TRUE(check_braking(robot, near, fast, {}, 0.0, cfg).safe);  // persons only
  cfg.map = &map;
  const BrakingCheck c = check_braking(robot, near, fast, {}, 0.0, cfg);
  EXPECT_FALSE(c.safe);
  EXPECT_TRUE(c.hits_map);
  const RobotState far(2.0, face - 1.0, 0.0);
  EXPECT_TRUE(check_braking(robot, far, fast, {}, 0.0, cfg).safe);
  const SafeCommand s = passive_safety(robot, near, fast, fast, {}, 0.0, cfg);
  EXPECT_TRUE(s.braking);
  EXPECT_NEAR(s.input[0], 0.9, 1e-12);
  // Grazing the wall (1 cm into it) and backing away is allowed.
  const RobotState grazing(2.0, face + 0.01, 0.0);
  EXPECT_TRUE(check_braking(robot, grazing, RobotInput(-0.3, 0.0), {}, 0.0, cfg).safe);
}

}  // namespace
}  // namespace strata
