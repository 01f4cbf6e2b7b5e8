#pragma once
/// @file
/// Which cells a disc robot can reach from a start position without touching
/// an obstacle: a flood fill over the cells where the disc fits. Scenario
/// validation uses it to reject places the robot cannot get to.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "strata/core/geometry.h"
#include "strata/world/distance_field.h"

namespace strata {

/// The cells reachable from a start, on the distance field's grid.
class ReachableSet {
 public:
  ReachableSet() = default;

  /// False when the disc does not fit at the start (or the start lies off
  /// the grid); the set is then empty.
  bool start_fits() const { return start_fits_; }
  std::size_t count() const { return count_; }
  /// Precondition: the grid contains (ix, iy); otherwise false is returned.
  bool contains(int ix, int iy) const;
  bool contains(CellIndex c) const { return contains(c.ix, c.iy); }
  /// Whether the cell containing a world point is reachable.
  bool contains(const Vec2& world) const;

 private:
  friend ReachableSet reachable_cells(const DistanceField&, const Vec2&, double);
  OccupancyGrid grid_;  // geometry only (size, resolution, origin) for lookups
  std::vector<std::uint8_t> reachable_;
  std::size_t count_ = 0;
  bool start_fits_ = false;
};

/// Shortest static path lengths to one goal for a disc robot: Dijkstra over
/// the cells where the disc fits (disc_fits_cell), 8-connected, a diagonal
/// step only where both side cells fit too (the disc must not cut a corner).
/// The length of a path between cell centres, so it over-estimates the
/// Euclidean shortest path by at most 8 % (the octile metric's bound).
class PathLengthField {
 public:
  PathLengthField() = default;

  /// Length of the shortest path from `p` to the goal, m: from the best of
  /// the 3 x 3 cells around p (plus the straight distance to that cell's
  /// centre), so a robot whose own cell is too tight for the conservative
  /// centre test still has a length. +∞ where no such cell reaches the goal.
  double length_from(const Vec2& p) const;

 private:
  friend PathLengthField path_lengths_to(const DistanceField&, const Vec2&, double);
  OccupancyGrid grid_;  // geometry only
  std::vector<double> length_m_;
};

/// The path lengths to `goal` (seeded from the fitting cells of the 3 x 3
/// around it, like PathLengthField::length_from). Cost O(cells log cells).
/// Throws std::invalid_argument when radius_m is negative or not finite.
PathLengthField path_lengths_to(const DistanceField& field, const Vec2& goal, double radius_m);

/// True when a disc of `radius_m` centred at the cell's centre touches no
/// obstacle: the distance field's clearance at the centre is >= 0
/// (cell_distance − resolution/2 >= radius_m, the same test as
/// DistanceField::disc_is_free at the centre).
bool disc_fits_cell(const DistanceField& field, int ix, int iy, double radius_m);

/// Flood fill from the cell containing `start` over cells where the disc
/// fits, stepping along rows and columns. (A diagonal step that is safe,
/// i.e. whose two side cells also fit, adds nothing: the side cells connect
/// the same pair, so 4-connectivity is not a restriction.) Cost O(cells).
/// Throws std::invalid_argument when radius_m is negative or not finite.
ReachableSet reachable_cells(const DistanceField& field, const Vec2& start, double radius_m);

}  // namespace strata
