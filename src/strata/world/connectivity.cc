#include "strata/world/connectivity.h"

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <queue>
#include <stdexcept>
#include <utility>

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

double PathLengthField::length_from(const Vec2& p) const {
  double best = std::numeric_limits<double>::infinity();
  if (length_m_.empty()) return best;
  const CellIndex c = grid_.cell_of(p);
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const int x = c.ix + dx, y = c.iy + dy;
      if (!grid_.contains(x, y)) continue;
      const double l = length_m_[grid_.linear(x, y)];
      if (l < best) best = std::min(best, l + (grid_.cell_center(x, y) - p).norm());
    }
  }
  return best;
}

PathLengthField path_lengths_to(const DistanceField& field, const Vec2& goal, double radius_m) {
  if (!(radius_m >= 0.0) || !std::isfinite(radius_m)) {
    throw std::invalid_argument("path_lengths_to: radius must be a non-negative finite number");
  }
  const OccupancyGrid& g = field.grid();
  PathLengthField out;
  out.grid_ = OccupancyGrid(g.width(), g.height(), g.resolution(), g.origin());
  const double inf = std::numeric_limits<double>::infinity();
  out.length_m_.assign(g.size(), inf);
  if (g.size() == 0) return out;
  std::vector<std::uint8_t> fits(g.size(), 0);
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x)
      fits[g.linear(x, y)] = disc_fits_cell(field, x, y, radius_m);
  }
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const CellIndex s = g.cell_of(goal);
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const int x = s.ix + dx, y = s.iy + dy;
      if (!g.contains(x, y) || !fits[g.linear(x, y)]) continue;
      const double l = (g.cell_center(x, y) - goal).norm();
      const std::size_t i = g.linear(x, y);
      if (l < out.length_m_[i]) {
        out.length_m_[i] = l;
        open.emplace(l, i);
      }
    }
  }
  const double res = g.resolution();
  const double diag = res * std::numbers::sqrt2;
  while (!open.empty()) {
    const auto [l, i] = open.top();
    open.pop();
    if (l > out.length_m_[i]) continue;
    const CellIndex c = g.unlinear(i);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int x = c.ix + dx, y = c.iy + dy;
        if (!g.contains(x, y) || !fits[g.linear(x, y)]) continue;
        if (dx != 0 && dy != 0 &&
            (!fits[g.linear(c.ix + dx, c.iy)] || !fits[g.linear(c.ix, c.iy + dy)]))
          continue;
        const std::size_t j = g.linear(x, y);
        const double nl = l + (dx != 0 && dy != 0 ? diag : res);
        if (nl < out.length_m_[j]) {
          out.length_m_[j] = nl;
          open.emplace(nl, j);
        }
      }
    }
  }
  return out;
}

}  // namespace strata
