#include "strata/world/distance_field.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace strata {
namespace {

// 1-D squared distance transform of sampled function f (Felzenszwalb &
// Huttenlocher 2012): lower envelope of parabolas rooted at each sample.
void edt_1d(const double* f, int n, double* d, int* v, double* z) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  int k = 0;
  v[0] = 0;
  z[0] = -inf;
  z[1] = inf;
  for (int q = 1; q < n; ++q) {
    if (f[q] == inf) continue;
    if (f[v[0]] == inf) {
      v[0] = q;
      continue;
    }
    double s;
    while (true) {
      const int p = v[k];
      s = ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * q - 2.0 * p);
      if (s > z[k] || k == 0) break;
      --k;
    }
    if (s <= z[k] && k == 0) {
      v[0] = q;
      z[1] = inf;
      continue;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = inf;
  }
  if (f[v[0]] == inf) {
    for (int q = 0; q < n; ++q) d[q] = inf;
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

DistanceField::DistanceField(const OccupancyGrid& grid, DistanceFieldOptions options)
    : grid_(grid), cos_yaw_(std::cos(grid.origin().yaw)), sin_yaw_(std::sin(grid.origin().yaw)) {
  // Work on a grid with a one-cell ring so that the border can act as a wall.
  const int pad = 1;
  const int w = grid.width() + 2 * pad, h = grid.height() + 2 * pad;
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::vector<double> f(static_cast<std::size_t>(w) * h, inf);
  auto idx = [w](int x, int y) { return static_cast<std::size_t>(y) * w + x; };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int gx = x - pad, gy = y - pad;
      bool obstacle;
      if (!grid.contains(gx, gy)) {
        obstacle = options.border_is_obstacle;
      } else {
        const CellState s = grid.at(gx, gy);
        obstacle =
            s == CellState::kOccupied || (options.unknown_is_obstacle && s == CellState::kUnknown);
      }
      if (obstacle) f[idx(x, y)] = 0.0;
    }
  }
  const int n = std::max(w, h);
  std::vector<double> line(n), out(n), z(n + 1);
  std::vector<int> v(n);
  for (int x = 0; x < w; ++x) {
    for (int y = 0; y < h; ++y) line[y] = f[idx(x, y)];
    edt_1d(line.data(), h, out.data(), v.data(), z.data());
    for (int y = 0; y < h; ++y) f[idx(x, y)] = out[y];
  }
  for (int y = 0; y < h; ++y) {
    edt_1d(&f[idx(0, y)], w, out.data(), v.data(), z.data());
    std::copy(out.begin(), out.begin() + w, f.begin() + static_cast<std::ptrdiff_t>(idx(0, y)));
  }
  const double res = grid.resolution();
  far_m_ = std::hypot(grid.width_m(), grid.height_m());
  cell_m_.resize(grid.size());
  for (int gy = 0; gy < grid.height(); ++gy) {
    for (int gx = 0; gx < grid.width(); ++gx) {
      const double d2 = f[idx(gx + pad, gy + pad)];
      cell_m_[grid.linear(gx, gy)] = d2 == inf ? far_m_ : std::sqrt(d2) * res;
    }
  }
}

double DistanceField::sample(int ix, int iy) const {
  if (!grid_.contains(ix, iy)) return 0.0;
  return cell_m_[grid_.linear(ix, iy)];
}

double DistanceField::distance(const Vec2& p) const {
  return distance(p, nullptr);
}

double DistanceField::distance(const Vec2& p, Vec2* gradient) const {
  const double res = grid_.resolution();
  if (gradient) gradient->setZero();
  if (cell_m_.empty()) return -res;
  // Local grid coordinates measured in cells from the centre of cell (0, 0).
  const GridOrigin& o = grid_.origin();
  const double c = cos_yaw_, s = sin_yaw_;
  const double dx = p.x() - o.x, dy = p.y() - o.y;
  const double gx = (c * dx + s * dy) / res - 0.5;
  const double gy = (-s * dx + c * dy) / res - 0.5;
  if (!(gx > -1.0 && gy > -1.0 && gx < grid_.width() && gy < grid_.height())) return -res;
  const int x0 = static_cast<int>(std::floor(gx)), y0 = static_cast<int>(std::floor(gy));
  const double tx = gx - x0, ty = gy - y0;
  const double d00 = sample(x0, y0), d10 = sample(x0 + 1, y0);
  const double d01 = sample(x0, y0 + 1), d11 = sample(x0 + 1, y0 + 1);
  const double d =
      (1 - tx) * (1 - ty) * d00 + tx * (1 - ty) * d10 + (1 - tx) * ty * d01 + tx * ty * d11;
  if (gradient) {
    const double ddx = ((1 - ty) * (d10 - d00) + ty * (d11 - d01)) / res;
    const double ddy = ((1 - tx) * (d01 - d00) + tx * (d11 - d10)) / res;
    // Back from grid axes to world axes.
    *gradient = Vec2(c * ddx - s * ddy, s * ddx + c * ddy);
  }
  return d - 0.5 * res;
}

}  // namespace strata
