#pragma once
/// @file
/// Geometric obstacle shapes (rectangles, circles, polygons) and their
/// rasterisation into an OccupancyGrid: the way a geometric scenario map
/// becomes the same kind of grid a ROS map file gives.
///
/// Rasterisation rule: a cell takes the shape's state exactly when the
/// cell's CENTRE lies inside the closed shape (boundary included). A shape
/// thinner than a cell may therefore mark no cell at all; give walls at least
/// one cell of thickness.

#include <span>
#include <variant>
#include <vector>

#include "strata/core/geometry.h"
#include "strata/world/occupancy_grid.h"

namespace strata {

/// A rectangle of `size` (length along its own x axis, width along its own y
/// axis, metres) centred at `center` and rotated by `yaw` (REP-103: from +x,
/// counter-clockwise, rad).
struct Rectangle {
  Vec2 center = Vec2::Zero();
  Vec2 size = Vec2::Zero();
  double yaw = 0.0;
};

/// A disc of `radius` metres.
struct Circle {
  Vec2 center = Vec2::Zero();
  double radius = 0.0;
};

/// A simple polygon given by its vertices in order (either orientation; the
/// closing edge from the last vertex back to the first is implied). Inside is
/// decided by the even-odd rule, so self-intersecting outlines are allowed.
struct Polygon {
  std::vector<Vec2> vertices;
};

using Shape = std::variant<Rectangle, Circle, Polygon>;

/// True when p lies inside the closed shape (points on the boundary count,
/// up to 1e-12 m of rounding).
bool shape_contains(const Shape& shape, const Vec2& p);

/// The four corners of a rectangle, counter-clockwise.
std::vector<Vec2> rectangle_corners(const Rectangle& r);

/// Sets every cell of `grid` whose centre lies inside `shape` to `state`.
/// Cells outside the shape are left untouched; shapes may reach beyond the
/// grid (the part outside is ignored). Cost O(cells of the shape's bounding box).
void rasterize(const Shape& shape, OccupancyGrid& grid, CellState state = CellState::kOccupied);

/// The extent of a grid to build: `size_m` (width, height in metres) from
/// `origin` (the lower-left corner, as in map_server) at `resolution_m`.
/// The cell counts are ceil(size / resolution) (a 1e-9 relative tolerance
/// keeps 8.0 / 0.05 at 160 cells despite rounding).
struct GridExtent {
  Vec2 size_m = Vec2::Zero();
  double resolution_m = 0.05;
  GridOrigin origin;
};

/// A grid of the given extent with all cells free, then every shape
/// rasterised as occupied, in order. Walls are shapes too: the caller adds
/// them. Throws std::invalid_argument when the extent is not positive and
/// finite or exceeds kMaxGridSide / kMaxGridCells (checked before allocating).
OccupancyGrid grid_from_shapes(const GridExtent& extent, std::span<const Shape> shapes);

}  // namespace strata
