#include "strata/world/connectivity.h"

#include <cmath>
#include <stdexcept>

namespace strata {

bool ReachableSet::contains(int ix, int iy) const {
  if (!grid_.contains(ix, iy)) return false;
  return reachable_[grid_.linear(ix, iy)] != 0;
}

bool ReachableSet::contains(const Vec2& world) const {
  if (reachable_.empty()) return false;
  return contains(grid_.cell_of(world));
}

bool disc_fits_cell(const DistanceField& field, int ix, int iy, double radius_m) {
  return field.cell_distance(ix, iy) - 0.5 * field.grid().resolution() >= radius_m;
}

ReachableSet reachable_cells(const DistanceField& field, const Vec2& start, double radius_m) {
  if (!(radius_m >= 0.0) || !std::isfinite(radius_m)) {
    throw std::invalid_argument("reachable_cells: radius must be a non-negative finite number");
  }
  const OccupancyGrid& g = field.grid();
  ReachableSet out;
  if (g.size() == 0) return out;
  out.grid_ = OccupancyGrid(g.width(), g.height(), g.resolution(), g.origin());
  out.reachable_.assign(g.size(), 0);
  const CellIndex s = g.cell_of(start);
  if (!g.contains(s) || !disc_fits_cell(field, s.ix, s.iy, radius_m)) return out;
  out.start_fits_ = true;

  std::vector<CellIndex> stack{s};
  out.reachable_[g.linear(s.ix, s.iy)] = 1;
  out.count_ = 1;
  static constexpr int kDx[4] = {1, -1, 0, 0};
  static constexpr int kDy[4] = {0, 0, 1, -1};
  while (!stack.empty()) {
    const CellIndex c = stack.back();
    stack.pop_back();
    for (int d = 0; d < 4; ++d) {
      const int nx = c.ix + kDx[d], ny = c.iy + kDy[d];
      if (!g.contains(nx, ny) || out.reachable_[g.linear(nx, ny)]) continue;
      if (!disc_fits_cell(field, nx, ny, radius_m)) continue;
      out.reachable_[g.linear(nx, ny)] = 1;
      ++out.count_;
      stack.push_back({nx, ny});
    }
  }
  return out;
}

}  // namespace strata
