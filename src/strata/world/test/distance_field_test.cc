#include "strata/world/distance_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "strata/core/rng.h"

namespace strata {
namespace {

// Brute-force centre-to-centre distance to the nearest obstacle, the oracle
// for the linear-time transform.
double brute_force(const OccupancyGrid& g, int ix, int iy) {
  double best = std::numeric_limits<double>::infinity();
  for (int y = -1; y <= g.height(); ++y) {
    for (int x = -1; x <= g.width(); ++x) {
      const bool obstacle = !g.contains(x, y) || g.at(x, y) != CellState::kFree;
      if (obstacle) best = std::min(best, std::hypot(double(x - ix), double(y - iy)));
    }
  }
  return best * g.resolution();
}

TEST(DistanceField, MatchesBruteForceOnRandomGrid) {
  OccupancyGrid g(23, 17, 0.1, {-1.0, 2.0, 0.0});
  Rng rng(9);
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      if (rng.bernoulli(0.08)) g.set(x, y, rng.bernoulli(0.5) ? CellState::kOccupied : CellState::kUnknown);
  const DistanceField df(g);
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) EXPECT_NEAR(df.cell_distance(x, y), brute_force(g, x, y), 1e-9);
}

TEST(DistanceField, ClearanceOfADiscNearAWall) {
  // A 4 m x 4 m room at 0.05 m: the border is the only wall.
  OccupancyGrid g(80, 80, 0.05);
  const DistanceField df(g);
  // Cell centre 1.025 m from the left edge: distance to the wall's boundary
  // (the ring of cells outside the grid) is 1.025 m.
  EXPECT_NEAR(df.distance(g.cell_center(20, 40)), 1.025, 1e-9);
  EXPECT_NEAR(df.clearance(g.cell_center(20, 40), 0.3), 0.725, 1e-9);
  EXPECT_TRUE(df.disc_is_free({2.0, 2.0}, 0.5));
  EXPECT_FALSE(df.disc_is_free({0.2, 2.0}, 0.3));
  EXPECT_LT(df.distance({-1.0, 2.0}), 0.0);
}

TEST(DistanceField, GradientMatchesFiniteDifferences) {
  OccupancyGrid g(40, 40, 0.1);
  for (int y = 15; y < 25; ++y)
    for (int x = 15; x < 25; ++x) g.set(x, y, CellState::kOccupied);
  const DistanceField df(g);
  for (const Vec2& p : {Vec2(1.03, 1.17), Vec2(3.21, 2.04), Vec2(2.02, 3.33)}) {
    Vec2 grad;
    df.distance(p, &grad);
    const double h = 1e-6;
    const double fx = (df.distance(p + Vec2(h, 0)) - df.distance(p - Vec2(h, 0))) / (2 * h);
    const double fy = (df.distance(p + Vec2(0, h)) - df.distance(p - Vec2(0, h))) / (2 * h);
    EXPECT_NEAR(grad.x(), fx, 1e-6);
    EXPECT_NEAR(grad.y(), fy, 1e-6);
  }
}

TEST(OccupancyGrid, RejectsAbsurdSizesBeforeAllocating) {
  EXPECT_THROW(OccupancyGrid(0, 10, 0.1), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(kMaxGridSide + 1, 10, 0.1), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(20000, 20000, 0.1), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(10, 10, -0.1), std::invalid_argument);
}

TEST(OccupancyGrid, WorldCellRoundTripWithRotatedOrigin) {
  const OccupancyGrid g(10, 8, 0.5, {1.0, -2.0, 0.7});
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) EXPECT_EQ(g.cell_of(g.cell_center(x, y)), (CellIndex{x, y}));
}

}  // namespace
}  // namespace strata
