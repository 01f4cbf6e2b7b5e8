#pragma once
/// @file
/// The static world as one occupancy grid: free, occupied or unknown cells.
/// Both geometric scenario maps and ROS map_server files end up here.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "strata/core/geometry.h"

namespace strata {

enum class CellState : std::uint8_t { kFree = 0, kOccupied = 1, kUnknown = 2 };

/// Largest grid Strata allocates (cells per side and in total); loaders check
/// these caps before allocating, so an absurd header cannot exhaust memory.
inline constexpr int kMaxGridSide = 20000;
inline constexpr std::size_t kMaxGridCells = 64u * 1024u * 1024u;

struct CellIndex {
  int ix = 0;  ///< column, 0 = left
  int iy = 0;  ///< row, 0 = bottom (ROS convention: image row 0 is the top)
  bool operator==(const CellIndex&) const = default;
};

/// The pose of the lower-left corner of cell (0, 0) in the world frame,
/// as map_server's `origin: [x, y, yaw]` (yaw in REP-103 convention).
struct GridOrigin {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  /// Throws std::invalid_argument on non-positive sizes or resolution, or
  /// sizes above the caps.
  OccupancyGrid(int width, int height, double resolution_m, GridOrigin origin = {},
                CellState fill = CellState::kFree);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  const GridOrigin& origin() const { return origin_; }
  std::size_t size() const { return cells_.size(); }

  bool contains(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < width_ && iy < height_; }
  bool contains(CellIndex c) const { return contains(c.ix, c.iy); }
  /// Precondition: contains(ix, iy).
  CellState at(int ix, int iy) const { return cells_[linear(ix, iy)]; }
  CellState at(CellIndex c) const { return at(c.ix, c.iy); }
  void set(int ix, int iy, CellState s) { cells_[linear(ix, iy)] = s; }
  std::size_t linear(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(ix);
  }
  CellIndex unlinear(std::size_t i) const {
    return {static_cast<int>(i % static_cast<std::size_t>(width_)),
            static_cast<int>(i / static_cast<std::size_t>(width_))};
  }
  /// Row-major, row 0 at the bottom.
  const std::vector<CellState>& cells() const { return cells_; }

  /// The cell containing a world point (may lie outside the grid).
  CellIndex cell_of(const Vec2& world) const;
  /// World coordinates of a cell's centre.
  Vec2 cell_center(int ix, int iy) const;
  Vec2 cell_center(CellIndex c) const { return cell_center(c.ix, c.iy); }
  /// The state at a world point; outside the grid counts as occupied.
  CellState state_at(const Vec2& world) const;

  std::size_t count(CellState s) const;
  /// Width and height in metres.
  double width_m() const { return width_ * resolution_; }
  double height_m() const { return height_ * resolution_; }

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 1.0;
  GridOrigin origin_;
  double cos_yaw_ = 1.0;
  double sin_yaw_ = 0.0;
  std::vector<CellState> cells_;
};

}  // namespace strata
