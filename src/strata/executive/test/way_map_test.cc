// The persons' observed ways as a clearance map (way_map.h) and the way
// PersonTrails records them.

#include "strata/executive/way_map.h"

#include <gtest/gtest.h>

#include <vector>

#include "strata/executive/evasion.h"
#include "strata/executive/person_trails.h"

namespace strata {
namespace {

TEST(WayMap, DistanceToTheWalkedSegmentsUpToTheCap) {
  WayMap m(Vec2(0.0, 0.0), Vec2(8.0, 6.0), 0.1, 1.5);
  EXPECT_TRUE(m.empty());
  EXPECT_DOUBLE_EQ(m.distance(0, Vec2(2.0, 2.0)), 1.5);
  m.add_segment(0, Vec2(1.0, 3.0), Vec2(5.0, 3.0), 0.25);
  EXPECT_FALSE(m.empty());
  // Cell centres: within half a cell diagonal of the exact distance.
  EXPECT_NEAR(m.distance(0, Vec2(3.0, 3.0)), 0.0, 0.08);
  EXPECT_NEAR(m.distance(0, Vec2(3.0, 3.8)), 0.8, 0.08);
  EXPECT_NEAR(m.distance(0, Vec2(0.4, 3.0)), 0.6, 0.08);  // beyond the segment's end
  EXPECT_DOUBLE_EQ(m.distance(0, Vec2(3.0, 5.5)), 1.5);   // capped
  EXPECT_DOUBLE_EQ(m.distance(0, Vec2(-1.0, 3.0)), 1.5);  // outside the grid
  EXPECT_DOUBLE_EQ(m.distance(1, Vec2(3.0, 3.0)), 1.5);   // nobody else walked there
  // Clearance beyond both radii (robot 0.3, person 0.25).
  EXPECT_NEAR(m.clearance(Vec2(3.0, 3.8), 0.3), 0.25, 0.08);
  m.add_segment(1, Vec2(3.0, 0.5), Vec2(3.0, 5.5), 0.4);
  EXPECT_NEAR(m.clearance(Vec2(3.5, 3.8), 0.3), 0.5 - 0.7, 0.08);  // the wider one is nearer
}

TEST(PersonTrails, RecordsTheWalkedWaysInTheWayMap) {
  const EvasionSettings s{};
  PersonTrails trails;
  trails.enable_way_map(Vec2(0.0, 0.0), Vec2(8.0, 6.0));
  ASSERT_NE(trails.way_map(), nullptr);
  double t = 0.0;
  for (double x = 1.0; x < 5.0; x += 0.08, t += 0.1) trails.observe(0, Vec2(x, 2.0), 0.25, t, s);
  // Standing does not add way; the whole walk is way, not only the samples.
  for (int k = 0; k < 20; ++k, t += 0.1) trails.observe(0, Vec2(5.0, 2.0), 0.25, t, s);
  const WayMap& m = *trails.way_map();
  for (double x = 1.5; x < 4.5; x += 0.05) EXPECT_LT(m.distance(0, Vec2(x, 2.0)), 0.08) << x;
  EXPECT_NEAR(m.distance(0, Vec2(3.0, 3.0)), 1.0, 0.08);
  EXPECT_GT(trails.max_speed(0), 0.6);
  EXPECT_LT(trails.max_speed(0), 1.0);
}

TEST(PersonTrails, APersonStandingAtTheEndOfItsFirstWalkIsForecastToTurnBack) {
  // The walk so far is the current one (no older pass): the person, who
  // walked from (0, 0) to (4, 0), may set off back at any moment.
  const EvasionSettings s{};
  PersonTrails trails;
  double t = 0.0;
  for (double x = 0.0; x < 4.0; x += 0.1, t += 0.1) trails.observe(0, Vec2(x, 0.0), 0.25, t, s);
  for (int k = 0; k < 15; ++k, t += 0.1) trails.observe(0, Vec2(4.0, 0.0), 0.25, t, s);
  std::vector<ForecastPath> f;
  trails.forecasts(0, t, s, f);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_FALSE(f[0].walking);
  EXPECT_TRUE(f[1].walking);
  ASSERT_EQ(static_cast<int>(f[1].positions.size()), s.steps() + 1);
  EXPECT_NEAR(f[1].positions.back().x(), 4.0 - s.horizon_s, 0.3);
  EXPECT_NEAR(f[1].positions.back().y(), 0.0, 0.1);
  EXPECT_TRUE(standing_threat({2.5, 0.2}, 0.3, f, s).threat);
}

}  // namespace
}  // namespace strata
