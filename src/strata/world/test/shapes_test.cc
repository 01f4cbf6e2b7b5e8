#include "strata/world/shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "strata/core/rng.h"

namespace strata {
namespace {

std::size_t occupied(const OccupancyGrid& g) {
  return g.count(CellState::kOccupied);
}

TEST(Shapes, AxisAlignedRectangleMarksCellsWhoseCentreIsInside) {
  OccupancyGrid g(10, 10, 1.0);
  // x in [2, 5], y in [3, 4]: the edges pass exactly through cell centres
  // 2.5 .. 4.5 and 3.5; boundary centres count.
  rasterize(Rectangle{.center = {3.5, 3.5}, .size = {2.0, 0.0}}, g);
  EXPECT_EQ(occupied(g), 3u);
  for (int ix = 2; ix <= 4; ++ix) EXPECT_EQ(g.at(ix, 3), CellState::kOccupied) << ix;
  EXPECT_EQ(g.at(1, 3), CellState::kFree);
  EXPECT_EQ(g.at(5, 3), CellState::kFree);
}

TEST(Shapes, RotatedRectangleAgreesWithHalfPlaneOracle) {
  OccupancyGrid g(60, 60, 0.05);
  const Rectangle r{.center = {1.5, 1.4}, .size = {2.0, 0.5}, .yaw = std::numbers::pi / 6};
  rasterize(r, g);
  // Oracle: the rectangle as the intersection of four half-planes written
  // directly with the long-axis direction (cos 30°, sin 30°).
  const Vec2 u(std::sqrt(3.0) / 2, 0.5), v(-0.5, std::sqrt(3.0) / 2);
  std::size_t expected = 0;
  for (int iy = 0; iy < g.height(); ++iy) {
    for (int ix = 0; ix < g.width(); ++ix) {
      const Vec2 d = g.cell_center(ix, iy) - r.center;
      const bool in = std::abs(d.dot(u)) <= 1.0 && std::abs(d.dot(v)) <= 0.25;
      expected += in;
      EXPECT_EQ(g.at(ix, iy) == CellState::kOccupied, in) << ix << "," << iy;
    }
  }
  // Area check: 1 m² is 400 cells of 0.05 m; the sampled count is close.
  EXPECT_NEAR(static_cast<double>(expected), 400.0, 20.0);
}

TEST(Shapes, QuarterTurnSwapsLengthAndWidth) {
  OccupancyGrid a(40, 40, 0.1), b(40, 40, 0.1);
  rasterize(Rectangle{.center = {2.0, 2.0}, .size = {1.2, 0.4}, .yaw = std::numbers::pi / 2}, a);
  rasterize(Rectangle{.center = {2.0, 2.0}, .size = {0.4, 1.2}}, b);
  EXPECT_GT(occupied(a), 0u);
  EXPECT_EQ(a.cells(), b.cells());
}

TEST(Shapes, CircleMatchesBruteForce) {
  OccupancyGrid g(50, 40, 0.1, {-2.0, -1.0, 0.0});
  const Circle c{.center = {0.33, 0.71}, .radius = 0.8};
  rasterize(c, g, CellState::kUnknown);
  std::size_t inside = 0;
  for (int iy = 0; iy < g.height(); ++iy) {
    for (int ix = 0; ix < g.width(); ++ix) {
      const Vec2 p = g.cell_center(ix, iy);
      const bool in = std::hypot(p.x() - 0.33, p.y() - 0.71) <= 0.8;
      inside += in;
      EXPECT_EQ(g.at(ix, iy), in ? CellState::kUnknown : CellState::kFree);
    }
  }
  EXPECT_NEAR(static_cast<double>(inside), std::numbers::pi * 0.64 / 0.01, 8.0);
}

TEST(Shapes, ConcavePolygonEqualsUnionOfRectangles) {
  // An L: [0,3] x [0,1] plus [0,1] x [0,3], in either orientation.
  const Polygon ccw{{{0.0, 0.0}, {3.0, 0.0}, {3.0, 1.0}, {1.0, 1.0}, {1.0, 3.0}, {0.0, 3.0}}};
  Polygon cw = ccw;
  std::reverse(cw.vertices.begin(), cw.vertices.end());
  OccupancyGrid a(40, 40, 0.1, {-0.5, -0.5, 0.0}), b = a, c = a;
  rasterize(ccw, a);
  rasterize(cw, b);
  rasterize(Rectangle{.center = {1.5, 0.5}, .size = {3.0, 1.0}}, c);
  rasterize(Rectangle{.center = {0.5, 1.5}, .size = {1.0, 3.0}}, c);
  EXPECT_EQ(a.cells(), c.cells());
  EXPECT_EQ(b.cells(), c.cells());
  EXPECT_TRUE(shape_contains(ccw, {0.5, 2.5}));
  EXPECT_FALSE(shape_contains(ccw, {2.0, 2.0}));  // the notch
  EXPECT_TRUE(shape_contains(ccw, {2.0, 1.0}));   // on the boundary
}

// Polygons are rasterised by scanlines; the cells must be exactly those
// whose centre shape_contains accepts, edges through cell centres included.
TEST(Shapes, PolygonScanlinesEqualTheCellByCellTest) {
  Rng rng(7);
  int boundary_cells = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const double yaw = trial % 3 == 0 ? 0.0 : rng.uniform(-3.0, 3.0);
    OccupancyGrid g(37, 29, 0.1, {rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), yaw});
    Polygon poly;
    const int n = 3 + static_cast<int>(rng.uniform_index(12));
    for (int k = 0; k < n; ++k) {
      // Every other trial puts the vertices on cell centres of the grid, so
      // that edges run along rows, columns and diagonals through centres.
      if (trial % 2 == 0) {
        poly.vertices.push_back(g.cell_center(static_cast<int>(rng.uniform_index(37)),
                                              static_cast<int>(rng.uniform_index(29))));
      } else {
        poly.vertices.push_back(g.cell_center(0, 0) +
                                Vec2(rng.uniform(-1.0, 4.0), rng.uniform(-1.0, 3.5)));
      }
    }
    OccupancyGrid raster = g;
    rasterize(poly, raster);
    for (int iy = 0; iy < g.height(); ++iy) {
      for (int ix = 0; ix < g.width(); ++ix) {
        const bool in = shape_contains(poly, g.cell_center(ix, iy));
        ASSERT_EQ(raster.at(ix, iy), in ? CellState::kOccupied : CellState::kFree)
            << "trial " << trial << " cell " << ix << "," << iy;
        bool on_edge = false;
        for (std::size_t i = 0, j = poly.vertices.size() - 1; i < poly.vertices.size(); j = i++) {
          on_edge = on_edge || distance_point_segment(g.cell_center(ix, iy), poly.vertices[j],
                                                      poly.vertices[i]) < 1e-12;
        }
        boundary_cells += on_edge ? 1 : 0;
      }
    }
  }
  EXPECT_GT(boundary_cells, 100);  // the snapped trials did exercise the boundary rule
}

TEST(Shapes, RasterisationFollowsARotatedGrid) {
  // The grid is rotated by 90°: its local +x is world +y.
  OccupancyGrid g(20, 20, 0.1, {0.0, 0.0, std::numbers::pi / 2});
  rasterize(Circle{.center = {-0.55, 0.35}, .radius = 0.01}, g);
  ASSERT_EQ(occupied(g), 1u);
  const CellIndex c = g.cell_of({-0.55, 0.35});
  EXPECT_EQ(g.at(c), CellState::kOccupied);
  EXPECT_EQ(c, (CellIndex{3, 5}));
}

TEST(Shapes, ShapesOutsideTheGridAreClippedAndDegenerateOnesMarkNothing) {
  OccupancyGrid g(10, 10, 0.1);
  rasterize(Circle{.center = {-5.0, -5.0}, .radius = 1.0}, g);
  rasterize(Polygon{}, g);
  rasterize(Rectangle{.center = {std::nan(""), 0.5}, .size = {1.0, 1.0}}, g);
  EXPECT_EQ(occupied(g), 0u);
  rasterize(Rectangle{.center = {0.0, 0.0}, .size = {1.0, 1.0}}, g);  // one quarter inside
  EXPECT_EQ(occupied(g), 25u);
}

TEST(Shapes, GridFromShapesHasTheRequestedExtent) {
  const std::vector<Shape> shapes = {Rectangle{.center = {4.0, 0.05}, .size = {8.0, 0.1}},
                                     Circle{.center = {2.0, 3.0}, .radius = 0.5}};
  const OccupancyGrid g = grid_from_shapes(
      {.size_m = {8.0, 6.0}, .resolution_m = 0.05, .origin = {1.0, 2.0, 0.0}}, shapes);
  EXPECT_EQ(g.width(), 160);
  EXPECT_EQ(g.height(), 120);
  EXPECT_EQ(g.origin().x, 1.0);
  // The shapes were given in world coordinates: the wall's cells lie at
  // y in [0, 0.1], below this grid, so only the part above y = 2 is marked.
  EXPECT_EQ(g.at(0, 0), CellState::kFree);
  EXPECT_EQ(g.state_at({2.0, 3.0}), CellState::kOccupied);
  EXPECT_EQ(g.state_at({2.0, 3.6}), CellState::kFree);
}

TEST(Shapes, GridFromShapesChecksCapsBeforeAllocating) {
  EXPECT_THROW(grid_from_shapes({.size_m = {1e6, 1e6}, .resolution_m = 0.01, .origin = {}}, {}),
               std::invalid_argument);
  EXPECT_THROW(
      grid_from_shapes({.size_m = {19000 * 0.05, 19000 * 0.05}, .resolution_m = 0.05, .origin = {}},
                       {}),
      std::invalid_argument);
  EXPECT_THROW(grid_from_shapes({.size_m = {1.0, 1.0}, .resolution_m = 0.0, .origin = {}}, {}),
               std::invalid_argument);
  EXPECT_THROW(grid_from_shapes({.size_m = {-1.0, 1.0}, .resolution_m = 0.1, .origin = {}}, {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace strata
