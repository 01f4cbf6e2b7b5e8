#include "strata/hybrid/recorded_path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "strata/hybrid/person.h"

namespace strata {
namespace {

// A walk sampled every 0.4 s as a recording is: a curve with a speed change
// and a gap of two missing frames (1.2 s .. 2.4 s).
RecordedPath curved_walk() {
  RecordedPath p;
  for (double t : {0.0, 0.4, 0.8, 1.2, 2.4, 2.8, 3.2}) {
    p.times_s.push_back(t);
    p.positions.emplace_back(1.3 * t, 0.3 * t * t);
  }
  return p;
}

// The velocity of piecewise-linear interpolation, the baseline the spline
// replaces.
Vec2 linear_velocity(const RecordedPath& p, double t) {
  for (std::size_t k = 0; k + 1 < p.times_s.size(); ++k) {
    if (t >= p.times_s[k] && t < p.times_s[k + 1]) {
      return (p.positions[k + 1] - p.positions[k]) / (p.times_s[k + 1] - p.times_s[k]);
    }
  }
  return Vec2::Zero();
}

TEST(RecordedPath, PassesThroughEverySample) {
  const RecordedPath p = curved_walk();
  for (std::size_t k = 0; k < p.times_s.size(); ++k) {
    EXPECT_LT((p.position_at(p.times_s[k]) - p.positions[k]).norm(), 1e-12) << k;
  }
}

TEST(RecordedPath, VelocityIsContinuousAtTheSamplesWhereLinearInterpolationJumps) {
  const RecordedPath p = curved_walk();
  const double eps = 1e-7;
  double spline_jump = 0.0, linear_jump = 0.0;
  for (std::size_t k = 1; k + 1 < p.times_s.size(); ++k) {
    const double t = p.times_s[k];
    spline_jump = std::max(spline_jump, (p.velocity_at(t + eps) - p.velocity_at(t - eps)).norm());
    linear_jump =
        std::max(linear_jump, (linear_velocity(p, t + eps) - linear_velocity(p, t - eps)).norm());
  }
  EXPECT_LT(spline_jump, 1e-5);
  EXPECT_GT(linear_jump, 0.2);  // 0.6 t: 0.24 m/s per 0.4 s frame
}

TEST(RecordedPath, VelocityIsTheDerivativeOfThePosition) {
  const RecordedPath p = curved_walk();
  const double h = 1e-6;
  for (double t = 0.05; t < 3.2; t += 0.1) {
    const Vec2 fd = (p.position_at(t + h) - p.position_at(t - h)) / (2 * h);
    EXPECT_LT((fd - p.velocity_at(t)).norm(), 1e-6) << t;
  }
}

TEST(RecordedPath, AQuadraticWalkIsFollowedClosely) {
  // The three-point tangents are exact for a walk of constant acceleration
  // at interior samples, uneven spacing (the gap) included, and the cubic
  // between two exact ends is exact: the walk is reproduced away from the
  // ends (whose tangents are one-sided).
  const RecordedPath p = curved_walk();
  for (double t = 0.4; t <= 2.8; t += 0.05) {
    EXPECT_LT((p.position_at(t) - Vec2(1.3 * t, 0.3 * t * t)).norm(), 1e-9) << t;
    EXPECT_LT((p.velocity_at(t) - Vec2(1.3, 0.6 * t)).norm(), 1e-9) << t;
  }
  // An equal-spacing Catmull-Rom chord across the gap would be 0.24 m/s off
  // at 1.2 s (the chord's slope is the derivative at 1.6 s).
  EXPECT_NEAR(p.velocity_at(1.2).y(), 0.72, 1e-9);
}

TEST(RecordedPath, OutsideItsSpanItHoldsTheEndsAndStandsStill) {
  const RecordedPath p = curved_walk();
  EXPECT_FALSE(p.covers(-0.01));
  EXPECT_TRUE(p.covers(0.0));
  EXPECT_TRUE(p.covers(3.2));
  EXPECT_FALSE(p.covers(3.21));
  EXPECT_EQ(p.position_at(-5.0), p.positions.front());
  EXPECT_EQ(p.position_at(9.0), p.positions.back());
  EXPECT_EQ(p.velocity_at(-5.0), Vec2::Zero());
  EXPECT_EQ(p.velocity_at(9.0), Vec2::Zero());
}

TEST(RecordedPath, ChecksItsSamples) {
  EXPECT_THROW(check_recorded_path({}, "p: "), std::invalid_argument);
  EXPECT_THROW(
      check_recorded_path({.times_s = {0.0, 0.0}, .positions = {Vec2(0, 0), Vec2(1, 0)}}, "p: "),
      std::invalid_argument);
  EXPECT_THROW(check_recorded_path({.times_s = {0.0}, .positions = {}}, "p: "),
               std::invalid_argument);
  EXPECT_THROW(check_recorded_path({.times_s = {0.0}, .positions = {Vec2(NAN, 0)}}, "p: "),
               std::invalid_argument);
  EXPECT_NO_THROW(check_recorded_path(curved_walk(), "p: "));
}

PersonParams recorded(RecordedPath path) {
  PersonParams p;
  p.name = "r";
  p.model = kRecordedPersonModel;
  p.route = {path.positions.front(), path.positions.back()};
  p.pace_change_mean_s = 0.0;
  p.recording = std::move(path);
  return p;
}

// A track from t = 0.35 s to 1.25 s, stepped at 0.1 s: the person is in the
// scene at exactly the ticks its track covers, 0.4 .. 1.2 s.
TEST(RecordedPerson, AppearsWhenItsTrackStartsAndLeavesWhenItEnds) {
  RecordedPath path;
  for (int k = 0; k < 4; ++k) {
    path.times_s.push_back(0.35 + 0.3 * k);
    path.positions.emplace_back(1.0 + 0.4 * k, 2.0);
  }
  PersonAutomaton person(recorded(path), Rng(1));
  EXPECT_FALSE(person.present());
  EXPECT_EQ(person.location(), PersonLocation::kAway);
  std::vector<int> present_ticks;
  for (int k = 1; k <= 20; ++k) {
    person.step(0.1);
    const double t = 0.1 * k;
    if (person.present()) {
      present_ticks.push_back(k);
      EXPECT_LT((person.position() - path.position_at(t)).norm(), 1e-12) << t;
      EXPECT_LT((person.velocity() - path.velocity_at(t)).norm(), 1e-12) << t;
      EXPECT_EQ(person.location(), PersonLocation::kWalk);
    } else {
      EXPECT_EQ(person.location(), PersonLocation::kAway);
      EXPECT_EQ(person.velocity(), Vec2::Zero());
    }
  }
  EXPECT_EQ(present_ticks, (std::vector<int>{4, 5, 6, 7, 8, 9, 10, 11, 12}));
  EXPECT_STREQ(to_string(PersonLocation::kAway), "away");
}

TEST(RecordedPerson, PresentAtTheStartWalksFromWhereItsRecordingIs) {
  const RecordedPath path = curved_walk();
  RecordedPath shifted = path;
  for (double& t : shifted.times_s) t -= 1.0;  // the run starts 1 s into the track
  PersonAutomaton person(recorded(shifted), Rng(1));
  EXPECT_TRUE(person.present());
  EXPECT_LT((person.position() - path.position_at(1.0)).norm(), 1e-12);
  EXPECT_LT((person.velocity() - path.velocity_at(1.0)).norm(), 1e-12);
  // It ignores a robot on its way (blind, as the recording is).
  const PersonBody robot{person.position() + Vec2(0.3, 0.0), Vec2::Zero(), 0.3};
  person.step(0.1, PersonSurroundings{.robot = robot});
  EXPECT_LT((person.position() - path.position_at(1.1)).norm(), 1e-12);
}

TEST(RecordedPerson, ACopyReplaysTheSameWalk) {
  PersonAutomaton a(recorded(curved_walk()), Rng(1));
  for (int k = 0; k < 7; ++k) a.step(0.1);
  PersonAutomaton b = a;
  for (int k = 0; k < 30; ++k) {
    a.step(0.1);
    b.step(0.1);
    EXPECT_EQ(a.position(), b.position());
    EXPECT_EQ(a.present(), b.present());
  }
  EXPECT_FALSE(a.present());  // past its end at 3.2 s
}

}  // namespace
}  // namespace strata
