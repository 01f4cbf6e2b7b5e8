#include "strata/world/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace strata {

OccupancyGrid::OccupancyGrid(int width, int height, double resolution_m, GridOrigin origin,
                             CellState fill)
    : width_(width), height_(height), resolution_(resolution_m), origin_(origin) {
  if (width <= 0 || height <= 0 || width > kMaxGridSide || height > kMaxGridSide ||
      static_cast<std::size_t>(width) * static_cast<std::size_t>(height) > kMaxGridCells) {
    throw std::invalid_argument("grid size " + std::to_string(width) + " x " +
                                std::to_string(height) + " is outside 1.." +
                                std::to_string(kMaxGridSide) + " per side or above " +
                                std::to_string(kMaxGridCells) + " cells");
  }
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw std::invalid_argument("grid resolution must be a positive finite number");
  }
  cos_yaw_ = std::cos(origin.yaw);
  sin_yaw_ = std::sin(origin.yaw);
  cells_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill);
}

CellIndex OccupancyGrid::cell_of(const Vec2& world) const {
  const double dx = world.x() - origin_.x, dy = world.y() - origin_.y;
  const double lx = cos_yaw_ * dx + sin_yaw_ * dy;
  const double ly = -sin_yaw_ * dx + cos_yaw_ * dy;
  // Clamp before the cast so far-away points cannot overflow int.
  const double limit = 4.0 * kMaxGridSide;
  return {static_cast<int>(std::floor(std::clamp(lx / resolution_, -limit, limit))),
          static_cast<int>(std::floor(std::clamp(ly / resolution_, -limit, limit)))};
}

Vec2 OccupancyGrid::cell_center(int ix, int iy) const {
  const double lx = (ix + 0.5) * resolution_, ly = (iy + 0.5) * resolution_;
  return {origin_.x + cos_yaw_ * lx - sin_yaw_ * ly, origin_.y + sin_yaw_ * lx + cos_yaw_ * ly};
}

CellState OccupancyGrid::state_at(const Vec2& world) const {
  const CellIndex c = cell_of(world);
  return contains(c) ? at(c) : CellState::kOccupied;
}

std::size_t OccupancyGrid::count(CellState s) const {
  return static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), s));
}

}  // namespace strata
