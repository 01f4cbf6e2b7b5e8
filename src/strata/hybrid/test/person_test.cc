#include "strata/hybrid/person.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace strata {
namespace {

PersonParams square_route() {
  return PersonParams{.name = "walker",
                      .route = {Vec2(0, 0), Vec2(3, 0), Vec2(3, 3), Vec2(0, 3)},
                      .speed_min_m_s = 0.5,
                      .speed_max_m_s = 1.2,
                      .dwell_min_s = 0.0,
                      .dwell_max_s = 1.5,
                      .skip_probability = 0.1,
                      .turn_back_probability = 0.1,
                      .pace_change_mean_s = 2.0};
}

std::vector<double> run(const PersonParams& p, std::uint64_t seed, int steps) {
  PersonAutomaton person(p, Rng(seed));
  std::vector<double> trace;
  for (int k = 0; k < steps; ++k) {
    person.step(0.1);
    trace.push_back(person.position().x());
    trace.push_back(person.position().y());
    trace.push_back(static_cast<double>(person.location()));
  }
  return trace;
}

TEST(PersonAutomaton, SameSeedIsBitIdenticalDifferentSeedDiffers) {
  const PersonParams p = square_route();
  const std::vector<double> a = run(p, 42, 600);
  const std::vector<double> b = run(p, 42, 600);
  const std::vector<double> c = run(p, 43, 600);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;  // exact, not near
  EXPECT_NE(a, c);
}

TEST(PersonAutomaton, WalksTheRouteWithinItsSpeedRangeAndStandsAtWaypoints) {
  PersonParams p = square_route();
  p.skip_probability = 0.0;
  p.turn_back_probability = 0.0;
  PersonAutomaton person(p, Rng(7));
  EXPECT_EQ(person.location(), PersonLocation::kStand);
  EXPECT_EQ(person.position(), Vec2(0, 0));
  int stands = 0;
  std::vector<int> visited;
  PersonLocation previous = person.location();
  for (int k = 0; k < 2000; ++k) {
    const Vec2 before = person.position();
    person.step(0.1);
    const double moved = (person.position() - before).norm();
    EXPECT_LE(moved, p.speed_max_m_s * 0.1 + 1e-12);
    if (person.location() == PersonLocation::kWalk) {
      const double speed = person.velocity().norm();
      EXPECT_GE(speed, p.speed_min_m_s - 1e-12);
      EXPECT_LE(speed, p.speed_max_m_s + 1e-12);
    } else {
      EXPECT_EQ(person.velocity(), Vec2::Zero());
      if (previous == PersonLocation::kWalk) {
        ++stands;
        visited.push_back(person.target_waypoint());
        EXPECT_EQ(person.position(), p.route[static_cast<std::size_t>(person.target_waypoint())]);
      }
    }
    previous = person.location();
  }
  ASSERT_GT(stands, 8);
  for (std::size_t i = 1; i < visited.size(); ++i) {
    EXPECT_EQ(visited[i], (visited[i - 1] + 1) % 4) << "without skips the route is walked in order";
  }
}

TEST(PersonAutomaton, SkipsAndTurnsBackSometimes) {
  PersonParams p = square_route();
  p.skip_probability = 0.3;
  p.turn_back_probability = 0.3;
  p.dwell_max_s = 0.2;
  PersonAutomaton person(p, Rng(3));
  int forward = 0, skipped = 0, back = 0, last = 0;
  PersonLocation previous = person.location();
  for (int k = 0; k < 20000; ++k) {
    person.step(0.1);
    if (person.location() == PersonLocation::kWalk && previous == PersonLocation::kStand) {
      const int step = (person.target_waypoint() - last + 4) % 4;
      forward += step == 1;
      skipped += step == 2;
      back += step == 3;
      last = person.target_waypoint();
    }
    previous = person.location();
  }
  EXPECT_GT(forward, 10);
  EXPECT_GT(skipped, 10);
  EXPECT_GT(back, 10);
}

TEST(PersonAutomaton, OpenRouteEndsAtTheLastWaypoint) {
  PersonParams p = square_route();
  p.loop = false;
  p.skip_probability = 0.0;
  p.turn_back_probability = 0.0;
  PersonAutomaton person(p, Rng(1));
  for (int k = 0; k < 3000; ++k) person.step(0.1);
  EXPECT_EQ(person.location(), PersonLocation::kStand);
  EXPECT_EQ(person.position(), p.route.back());
}

TEST(PersonAutomaton, CopyContinuesIdentically) {
  PersonAutomaton a(square_route(), Rng(9));
  for (int k = 0; k < 77; ++k) a.step(0.1);
  PersonAutomaton b = a;
  for (int k = 0; k < 500; ++k) {
    a.step(0.1);
    b.step(0.1);
    ASSERT_EQ(a.position(), b.position());
  }
}

TEST(PersonAutomaton, RejectsBadParameters) {
  PersonParams p = square_route();
  p.route.clear();
  EXPECT_THROW(PersonAutomaton(p, Rng(1)), std::invalid_argument);
  p = square_route();
  p.speed_min_m_s = 2.0;
  EXPECT_THROW(PersonAutomaton(p, Rng(1)), std::invalid_argument);
  p = square_route();
  p.dwell_max_s = std::nan("");
  EXPECT_THROW(PersonAutomaton(p, Rng(1)), std::invalid_argument);
}

}  // namespace
}  // namespace strata
