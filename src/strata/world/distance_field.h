#pragma once
/// @file
/// Euclidean distance from any point to the nearest obstacle of an occupancy
/// grid, and the clearance of a disc robot. Used by the planning layer's
/// abstraction (does a primitive hit a wall?) and by MPC (static clearance
/// constraint with its gradient).

#include <vector>

#include "strata/world/occupancy_grid.h"

namespace strata {

struct DistanceFieldOptions {
  bool unknown_is_obstacle = true;  ///< unexplored space is not driven into
  bool border_is_obstacle = true;   ///< the grid's outside counts as a wall
};

class DistanceField {
 public:
  DistanceField() = default;
  /// Exact Euclidean distance transform (Felzenszwalb–Huttenlocher) between
  /// cell centres, O(cells).
  explicit DistanceField(const OccupancyGrid& grid, DistanceFieldOptions options = {});

  /// Distance in metres from a point to the nearest obstacle cell's boundary:
  /// the bilinearly interpolated centre-to-centre distance minus half a cell.
  /// Negative inside obstacles; outside the grid it is −resolution.
  double distance(const Vec2& p) const;
  /// distance(p) and its gradient (d/dx, d/dy) of the interpolant, for MPC.
  double distance(const Vec2& p, Vec2* gradient) const;
  /// Free space between a disc of `radius_m` at p and the nearest obstacle
  /// (negative: the disc overlaps an obstacle).
  double clearance(const Vec2& p, double radius_m) const { return distance(p) - radius_m; }
  bool disc_is_free(const Vec2& p, double radius_m) const { return clearance(p, radius_m) >= 0.0; }

  /// Centre-to-centre distance of a cell to the nearest obstacle cell, metres
  /// (0 for obstacle cells).
  double cell_distance(int ix, int iy) const { return cell_m_[grid_.linear(ix, iy)]; }
  const OccupancyGrid& grid() const { return grid_; }

 private:
  double sample(int ix, int iy) const;

  OccupancyGrid grid_;
  std::vector<double> cell_m_;
  double far_m_ = 0.0;
  // The grid's yaw as a rotation: every query needs it.
  double cos_yaw_ = 1.0, sin_yaw_ = 0.0;
};

}  // namespace strata
