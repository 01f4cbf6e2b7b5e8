#include "strata/world/connectivity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "strata/world/shapes.h"

namespace strata {
namespace {

// A 6 m x 4 m room at 0.05 m, split at x = 3 m by a 0.1 m wall with a door
// of `door_m` centred at y = 2 m.
OccupancyGrid split_room(double door_m) {
  const double half = 0.5 * door_m;
  const std::vector<Shape> walls = {
      Rectangle{.center = {3.0, 0.5 * (2.0 - half)}, .size = {0.1, 2.0 - half}},
      Rectangle{.center = {3.0, 4.0 - 0.5 * (2.0 - half)}, .size = {0.1, 2.0 - half}}};
  return grid_from_shapes({.size_m = {6.0, 4.0}, .resolution_m = 0.05, .origin = {}}, walls);
}

TEST(Connectivity, RobotPassesADoorWiderThanItself) {
  const DistanceField df(split_room(0.8));
  const ReachableSet r = reachable_cells(df, {1.0, 2.0}, 0.2);
  ASSERT_TRUE(r.start_fits());
  EXPECT_TRUE(r.contains(Vec2(5.0, 2.0)));
  EXPECT_TRUE(r.contains(Vec2(1.0, 0.5)));
  // Every reachable cell fits the disc, and the count agrees.
  std::size_t n = 0;
  for (int iy = 0; iy < df.grid().height(); ++iy) {
    for (int ix = 0; ix < df.grid().width(); ++ix) {
      if (!r.contains(ix, iy)) continue;
      ++n;
      EXPECT_TRUE(df.disc_is_free(df.grid().cell_center(ix, iy), 0.2));
    }
  }
  EXPECT_EQ(n, r.count());
}

TEST(Connectivity, DoorNarrowerThanTheRobotSplitsTheRoom) {
  const DistanceField df(split_room(0.5));
  const ReachableSet r = reachable_cells(df, {1.0, 2.0}, 0.3);
  ASSERT_TRUE(r.start_fits());
  EXPECT_FALSE(r.contains(Vec2(5.0, 2.0)));
  EXPECT_TRUE(r.contains(Vec2(2.0, 3.0)));
  // Left half: cells with centre x in [0.3 + 0.025, 2.95 - 0.3 - 0.025] and the
  // same margin in y. Disc fits iff the centre is >= radius + half a cell
  // from every obstacle cell's centre... verified against the per-cell rule.
  std::size_t fits_left = 0;
  for (int iy = 0; iy < df.grid().height(); ++iy)
    for (int ix = 0; ix < 59; ++ix) fits_left += disc_fits_cell(df, ix, iy, 0.3);
  EXPECT_EQ(r.count(), fits_left);
  // A smaller robot gets through the same door.
  EXPECT_TRUE(reachable_cells(df, {1.0, 2.0}, 0.2).contains(Vec2(5.0, 2.0)));
}

TEST(Connectivity, StartInsideAnObstacleReachesNothing) {
  const DistanceField df(split_room(0.8));
  const ReachableSet wall = reachable_cells(df, {3.0, 0.5}, 0.2);
  EXPECT_FALSE(wall.start_fits());
  EXPECT_EQ(wall.count(), 0u);
  EXPECT_FALSE(wall.contains(Vec2(3.0, 0.5)));
  const ReachableSet off = reachable_cells(df, {-1.0, 0.5}, 0.2);
  EXPECT_FALSE(off.start_fits());
  const ReachableSet near_wall = reachable_cells(df, {2.8, 0.5}, 0.2);  // disc overlaps the wall
  EXPECT_FALSE(near_wall.start_fits());
  EXPECT_THROW(reachable_cells(df, {1.0, 1.0}, -0.1), std::invalid_argument);
}

TEST(Connectivity, UnknownCellsBlockLikeObstacles) {
  OccupancyGrid g(40, 20, 0.05);
  for (int iy = 0; iy < 20; ++iy) g.set(20, iy, CellState::kUnknown);
  const DistanceField df(g);
  const ReachableSet r = reachable_cells(df, {0.3, 0.5}, 0.0);
  EXPECT_TRUE(r.start_fits());
  EXPECT_EQ(r.count(), 20u * 20u);  // the left half, radius 0: every free cell fits
  EXPECT_FALSE(r.contains(25, 10));
}

// Through the door the path bends: from (1, 0.5) to (5, 0.5) it goes up to
// the door at y = 2 and down again, longer than the 4 m straight line and
// within the octile metric's 8 % of the bent line's length.
TEST(PathLengths, GoThroughTheDoorAndAreInfiniteBeyondAClosedOne) {
  const DistanceField df(split_room(0.8));
  const PathLengthField f = path_lengths_to(df, {5.0, 0.5}, 0.2);
  EXPECT_NEAR(f.length_from({5.0, 0.5}), 0.0, 0.1);  // via a cell centre: two half-diagonals
  const double bent = 2.0 * std::hypot(2.0, 1.5);    // via the door's centre
  const double l = f.length_from({1.0, 0.5});
  EXPECT_GT(l, 4.2);
  EXPECT_LT(l, 1.08 * bent);
  // Lengths drop by about one step per step towards the goal.
  EXPECT_NEAR(f.length_from({4.0, 0.5}), 1.0, 0.1);
  const PathLengthField closed = path_lengths_to(DistanceField(split_room(0.3)), {5.0, 0.5}, 0.2);
  EXPECT_TRUE(std::isinf(closed.length_from({1.0, 0.5})));
  EXPECT_LT(closed.length_from({4.0, 0.5}), 1.1);
  EXPECT_THROW(path_lengths_to(df, {5.0, 0.5}, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace strata
