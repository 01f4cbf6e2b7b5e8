#include "strata/executive/social_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace strata {
namespace {

// One person of radius 0.25 beside a robot of radius 0.3: the bodies touch
// at 0.55 m between centres.
struct Trace {
  SocialMetrics metrics{1};
  std::vector<ContactStart> add(Pose2 r0, Pose2 r1, Vec2 p0, Vec2 p1, bool en_route = true) {
    const std::vector<Vec2> before{p0}, after{p1};
    const std::vector<double> radii{0.25};
    return metrics.add({.dt_s = 0.1,
                        .robot_before = r0,
                        .robot_after = r1,
                        .robot_radius_m = 0.3,
                        .persons_before = before,
                        .persons_after = after,
                        .person_radii = radii,
                        .en_route = en_route});
  }
};

TEST(SocialMetrics, ARobotDrivingIntoAStandingPersonIsRobotOnPerson) {
  Trace t;
  // The robot drives east at 1 m/s towards a person standing at x = 1.5.
  for (int k = 0; k < 10; ++k) {
    t.add({0.1 * k, 0, 0}, {0.1 * (k + 1), 0, 0}, Vec2(1.5, 0), Vec2(1.5, 0));
  }
  EXPECT_EQ(t.metrics.contacts_robot_on_person(), 1);  // entering contact counts once
  EXPECT_EQ(t.metrics.contacts_person_on_robot(), 0);
  EXPECT_EQ(t.metrics.contacts_robot_moving(), 1);
  EXPECT_NEAR(t.metrics.path_length_m(), 1.0, 1e-12);
  EXPECT_LT(t.metrics.min_clearance_m(), 0.0);
}

TEST(SocialMetrics, APersonWalkingIntoAStandingOrRetreatingRobotIsPersonOnRobot) {
  Trace rest;
  for (int k = 0; k < 10; ++k) {
    rest.add({0, 0, 0}, {0, 0, 0}, Vec2(1.5 - 0.12 * k, 0), Vec2(1.5 - 0.12 * (k + 1), 0));
  }
  EXPECT_EQ(rest.metrics.contacts_person_on_robot(), 1);
  EXPECT_EQ(rest.metrics.contacts_robot_on_person(), 0);
  EXPECT_EQ(rest.metrics.contacts_robot_moving(), 0);

  // The robot backs away west at 0.2 m/s while the person catches up at 1.2.
  Trace away;
  for (int k = 0; k < 10; ++k) {
    away.add({-0.02 * k, 0, 0}, {-0.02 * (k + 1), 0, 0}, Vec2(1.5 - 0.12 * k, 0),
             Vec2(1.5 - 0.12 * (k + 1), 0));
  }
  EXPECT_EQ(away.metrics.contacts_person_on_robot(), 1);
  EXPECT_EQ(away.metrics.contacts_robot_on_person(), 0);
  EXPECT_EQ(away.metrics.contacts_robot_moving(), 1);  // 0.2 m/s is moving
}

TEST(SocialMetrics, IntrusionsCountTheTicksWithinIntimateAndPersonalDistance) {
  Trace t;
  const Pose2 r{0, 0, 0};
  // 3 ticks at 0.3 m body to body (intimate and personal), 5 at 1.0 m
  // (personal only), 2 at 2.5 m (neither).
  for (int k = 0; k < 3; ++k) t.add(r, r, Vec2(0.85, 0), Vec2(0.85, 0));
  for (int k = 0; k < 5; ++k) t.add(r, r, Vec2(1.55, 0), Vec2(1.55, 0));
  for (int k = 0; k < 2; ++k) t.add(r, r, Vec2(3.05, 0), Vec2(3.05, 0));
  EXPECT_NEAR(t.metrics.intimate_intrusion_s(), 0.3, 1e-12);
  EXPECT_NEAR(t.metrics.personal_intrusion_s(), 0.8, 1e-12);
  EXPECT_NEAR(t.metrics.min_clearance_m(), 0.3, 1e-12);
  EXPECT_EQ(t.metrics.contacts(), 0);
  EXPECT_NEAR(t.metrics.time_s(), 1.0, 1e-12);
}

TEST(SocialMetrics, FreezingIsStandingOnTheWayWithNoOneNear) {
  Trace t;
  const Pose2 r{0, 0, 0};
  // 4 ticks standing on the way, the person 5 m away: freezing.
  for (int k = 0; k < 4; ++k) t.add(r, r, Vec2(5.55, 0), Vec2(5.55, 0));
  // 3 ticks standing on the way, the person 1.5 m away: explained, not freezing.
  for (int k = 0; k < 3; ++k) t.add(r, r, Vec2(2.05, 0), Vec2(2.05, 0));
  // 2 ticks standing while handling an object: not freezing.
  for (int k = 0; k < 2; ++k) t.add(r, r, Vec2(5.55, 0), Vec2(5.55, 0), false);
  // 1 tick turning on the spot at 0.5 rad/s: not standing still.
  t.add(r, {0, 0, 0.05}, Vec2(5.55, 0), Vec2(5.55, 0));
  // 1 tick creeping at 0.03 m/s, under the 0.05 m/s threshold: standing still.
  t.add(r, {0.003, 0, 0}, Vec2(5.55, 0), Vec2(5.55, 0));
  EXPECT_NEAR(t.metrics.freezing_s(), 0.5, 1e-12);
  EXPECT_NEAR(t.metrics.freezing_fraction(), 0.5 / 1.1, 1e-12);
}

// Issue 19: a recorded person away from the scene stands where it left; the
// robot driving through that spot meets no one.
TEST(SocialMetrics, AnAbsentPersonHasNoContactNoIntrusionAndNoClearance) {
  SocialMetrics m(2);
  const std::vector<double> radii{0.25, 0.25};
  int contacts = 0;
  for (int k = 0; k < 10; ++k) {
    const std::vector<Vec2> persons{Vec2(0.5, 0), Vec2(9, 9)};  // the first is on the way
    const std::vector<std::uint8_t> present{0, 1};
    contacts += static_cast<int>(m.add({.dt_s = 0.1,
                                        .robot_before = {0.1 * k, 0, 0},
                                        .robot_after = {0.1 * (k + 1), 0, 0},
                                        .robot_radius_m = 0.3,
                                        .persons_before = persons,
                                        .persons_after = persons,
                                        .person_radii = radii,
                                        .present = present,
                                        .en_route = true})
                                     .size());
  }
  EXPECT_EQ(contacts, 0);
  EXPECT_EQ(m.contacts(), 0);
  EXPECT_EQ(m.intimate_intrusion_s(), 0.0);
  EXPECT_EQ(m.personal_intrusion_s(), 0.0);
  EXPECT_GT(m.min_clearance_m(), 10.0);  // the one present, 9 m away
  // Once it is in the scene, the same spot is a contact.
  const std::vector<Vec2> persons{Vec2(1.2, 0), Vec2(9, 9)};
  const std::vector<std::uint8_t> present{1, 1};
  EXPECT_EQ(m.add({.dt_s = 0.1,
                   .robot_before = {1.0, 0, 0},
                   .robot_after = {1.1, 0, 0},
                   .robot_radius_m = 0.3,
                   .persons_before = persons,
                   .persons_after = persons,
                   .person_radii = radii,
                   .present = present})
                .size(),
            1u);
}

TEST(SocialMetrics, RejectsTicksWithTheWrongNumberOfPersons) {
  SocialMetrics m(2);
  const std::vector<Vec2> one{Vec2(1, 1)};
  const std::vector<double> radii{0.25};
  EXPECT_THROW(m.add({.persons_before = one, .persons_after = one, .person_radii = radii}),
               std::invalid_argument);
}

// Failure to progress: a robot that drives on is never stalled; one that
// stands, or oscillates, is stalled for the whole time it does (its first
// window counts back to where it stopped progressing); handling is not
// judged.
TEST(StallMeter, CountsStandingAndOscillatingButNotProgressOrHandling) {
  const double dt = 0.1;
  StallMeter driving;
  for (int k = 0; k <= 300; ++k) driving.add(k * dt, true, 0, 20.0 - 0.5 * k * dt);
  EXPECT_EQ(driving.stalled_s(), 0.0);

  StallMeter standing;
  for (int k = 0; k <= 200; ++k) standing.add(k * dt, true, 0, 7.0);
  EXPECT_NEAR(standing.stalled_s(), 20.0, 1e-9);

  // Back and forth by 0.5 m every second: no net progress.
  StallMeter oscillating;
  for (int k = 0; k <= 200; ++k) {
    oscillating.add(k * dt, true, 0, 7.0 + 0.25 * std::sin(2.0 * 3.14159265358979 * k * dt));
  }
  EXPECT_GT(oscillating.stalled_s(), 19.0);

  // Ten seconds of handling, then a new goal reached by driving.
  StallMeter handling;
  for (int k = 0; k <= 100; ++k) handling.add(k * dt, false, 0, 0.0);
  for (int k = 0; k <= 100; ++k) handling.add(10.0 + k * dt, true, 1, 10.0 - 0.3 * k * dt);
  EXPECT_EQ(handling.stalled_s(), 0.0);

  // Progress of 0.1 m per 5 s is too little; a new goal restarts the window.
  StallMeter slow;
  for (int k = 0; k <= 100; ++k) slow.add(k * dt, true, 0, 5.0 - 0.02 * k * dt);
  EXPECT_NEAR(slow.stalled_s(), 10.0, 1e-9);
  StallMeter switching;
  for (int k = 0; k <= 100; ++k) switching.add(k * dt, true, k / 40, 5.0);
  EXPECT_EQ(switching.stalled_s(), 0.0);  // no window of 5 s on one goal
}

}  // namespace
}  // namespace strata
