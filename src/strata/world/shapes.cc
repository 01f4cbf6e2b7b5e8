#include "strata/world/shapes.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace strata {
namespace {

// Absolute slack for "on the boundary": shapes whose edges are meant to pass
// exactly through cell centres must not lose them to the last bit of rounding.
constexpr double kBoundaryEps = 1e-12;

bool rectangle_contains(const Rectangle& r, const Vec2& p) {
  const double c = std::cos(r.yaw), s = std::sin(r.yaw);
  const Vec2 d = p - r.center;
  const double lx = c * d.x() + s * d.y();
  const double ly = -s * d.x() + c * d.y();
  return std::abs(lx) <= 0.5 * r.size.x() + kBoundaryEps &&
         std::abs(ly) <= 0.5 * r.size.y() + kBoundaryEps;
}

bool circle_contains(const Circle& c, const Vec2& p) {
  return (p - c.center).norm() <= c.radius + kBoundaryEps;
}

bool polygon_contains(const Polygon& poly, const Vec2& p) {
  const auto& v = poly.vertices;
  const std::size_t n = v.size();
  if (n == 0) return false;
  // Boundary first, so that the closed-shape rule holds for every edge
  // (the crossing test alone is half-open).
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    if (distance_point_segment(p, v[j], v[i]) <= kBoundaryEps) return true;
  }
  if (n < 3) return false;
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = v[i];
    const Vec2& b = v[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x_cross = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x_cross) inside = !inside;
    }
  }
  return inside;
}

// World-frame points whose convex hull covers the shape.
std::vector<Vec2> hull_points(const Shape& shape) {
  if (const auto* r = std::get_if<Rectangle>(&shape)) return rectangle_corners(*r);
  if (const auto* c = std::get_if<Circle>(&shape)) {
    const double r = std::abs(c->radius);
    return {c->center + Vec2(-r, -r), c->center + Vec2(r, -r), c->center + Vec2(r, r),
            c->center + Vec2(-r, r)};
  }
  return std::get<Polygon>(shape).vertices;
}

bool finite(const Vec2& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y());
}

int cells_for(double length_m, double resolution_m, const char* what) {
  const double n = std::ceil(length_m / resolution_m * (1.0 - 1e-9));
  if (!(n >= 1.0) || n > static_cast<double>(kMaxGridSide)) {
    throw std::invalid_argument(std::string("grid ") + what + " of " + std::to_string(length_m) +
                                " m at " + std::to_string(resolution_m) + " m gives a cell count " +
                                "outside 1.." + std::to_string(kMaxGridSide));
  }
  return static_cast<int>(n);
}

// polygon_contains over the cells [x0, x1] x [y0, y1] by scanlines: per
// row the edge crossings are found once and sorted, so the cost is
// rows x edges + cells, where testing every cell was cells x edges (a
// 1000-vertex polygon on a large map took minutes). The same rule holds:
// the crossing parity of a ray towards +x, computed in the grid's frame,
// and then every cell whose centre is within kBoundaryEps of an edge, found
// near each edge and checked in the world frame as polygon_contains does.
void rasterize_polygon(const Polygon& poly, OccupancyGrid& grid, CellState state, int x0, int y0,
                       int x1, int y1) {
  const auto& v = poly.vertices;
  const std::size_t n = v.size();
  const GridOrigin& o = grid.origin();
  const double c = std::cos(o.yaw), sn = std::sin(o.yaw), res = grid.resolution();
  // Vertices in cell units of the grid frame: cell (ix, iy) has its centre at (ix + ½, iy + ½).
  std::vector<Vec2> u(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 d = v[i] - Vec2(o.x, o.y);
    u[i] = Vec2(c * d.x() + sn * d.y(), -sn * d.x() + c * d.y()) / res;
  }
  if (n >= 3) {
    std::vector<double> xs;
    for (int iy = y0; iy <= y1; ++iy) {
      const double yc = iy + 0.5;
      xs.clear();
      for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        const Vec2& a = u[i];
        const Vec2& b = u[j];
        if ((a.y() > yc) != (b.y() > yc)) {
          xs.push_back(a.x() + (yc - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
        }
      }
      std::sort(xs.begin(), xs.end());
      std::size_t passed = 0;  // crossings at or left of the centre
      for (int ix = x0; ix <= x1; ++ix) {
        const double xc = ix + 0.5;
        while (passed < xs.size() && xs[passed] <= xc) ++passed;
        if ((xs.size() - passed) % 2 == 1) grid.set(ix, iy, state);
      }
    }
  }
  // The boundary: the centres near each edge (a margin far above the
  // rounding of the frame change), then the exact test.
  constexpr double kNear = 1e-6;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = u[j];
    const Vec2& b = u[i];
    const double ylo = std::min(a.y(), b.y()) - kNear, yhi = std::max(a.y(), b.y()) + kNear;
    const int r0 = std::max(y0, static_cast<int>(std::ceil(ylo - 0.5)));
    const int r1 = std::min(y1, static_cast<int>(std::floor(yhi - 0.5)));
    for (int iy = r0; iy <= r1; ++iy) {
      const double yc = iy + 0.5;
      double xlo, xhi;
      if (std::abs(b.y() - a.y()) <= kNear) {
        xlo = std::min(a.x(), b.x());
        xhi = std::max(a.x(), b.x());
      } else {
        // x of the edge for y in [yc − kNear, yc + kNear], clipped to the edge.
        auto x_at = [&](double y) {
          const double t = std::clamp((y - a.y()) / (b.y() - a.y()), 0.0, 1.0);
          return a.x() + t * (b.x() - a.x());
        };
        const double xa = x_at(yc - kNear), xb = x_at(yc + kNear);
        xlo = std::min(xa, xb);
        xhi = std::max(xa, xb);
      }
      const int c0 = std::max(x0, static_cast<int>(std::ceil(xlo - kNear - 0.5)));
      const int c1 = std::min(x1, static_cast<int>(std::floor(xhi + kNear - 0.5)));
      for (int ix = c0; ix <= c1; ++ix) {
        if (distance_point_segment(grid.cell_center(ix, iy), v[j], v[i]) <= kBoundaryEps) {
          grid.set(ix, iy, state);
        }
      }
    }
  }
}

}  // namespace

bool shape_contains(const Shape& shape, const Vec2& p) {
  if (const auto* r = std::get_if<Rectangle>(&shape)) return rectangle_contains(*r, p);
  if (const auto* c = std::get_if<Circle>(&shape)) return circle_contains(*c, p);
  return polygon_contains(std::get<Polygon>(shape), p);
}

std::vector<Vec2> rectangle_corners(const Rectangle& r) {
  const double c = std::cos(r.yaw), s = std::sin(r.yaw);
  const Vec2 ax(c * 0.5 * r.size.x(), s * 0.5 * r.size.x());
  const Vec2 ay(-s * 0.5 * r.size.y(), c * 0.5 * r.size.y());
  return {r.center - ax - ay, r.center + ax - ay, r.center + ax + ay, r.center - ax + ay};
}

void rasterize(const Shape& shape, OccupancyGrid& grid, CellState state) {
  if (grid.size() == 0) return;
  const std::vector<Vec2> pts = hull_points(shape);
  if (pts.empty()) return;
  int x0 = grid.width(), y0 = grid.height(), x1 = -1, y1 = -1;
  for (const Vec2& p : pts) {
    if (!finite(p)) return;  // a shape with NaN/inf coordinates covers no cell centre
    const CellIndex c = grid.cell_of(p);
    x0 = std::min(x0, c.ix);
    y0 = std::min(y0, c.iy);
    x1 = std::max(x1, c.ix);
    y1 = std::max(y1, c.iy);
  }
  // One cell of margin absorbs the rounding of cell_of at exact cell edges.
  x0 = std::max(x0 - 1, 0);
  y0 = std::max(y0 - 1, 0);
  x1 = std::min(x1 + 1, grid.width() - 1);
  y1 = std::min(y1 + 1, grid.height() - 1);
  if (const auto* poly = std::get_if<Polygon>(&shape)) {
    rasterize_polygon(*poly, grid, state, x0, y0, x1, y1);
    return;
  }
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      if (shape_contains(shape, grid.cell_center(ix, iy))) grid.set(ix, iy, state);
    }
  }
}

OccupancyGrid grid_from_shapes(const GridExtent& extent, std::span<const Shape> shapes) {
  if (!(extent.resolution_m > 0.0) || !std::isfinite(extent.resolution_m)) {
    throw std::invalid_argument("grid resolution must be a positive finite number");
  }
  if (!finite(extent.size_m) || !std::isfinite(extent.origin.x) ||
      !std::isfinite(extent.origin.y) || !std::isfinite(extent.origin.yaw)) {
    throw std::invalid_argument("grid size and origin must be finite");
  }
  const int w = cells_for(extent.size_m.x(), extent.resolution_m, "width");
  const int h = cells_for(extent.size_m.y(), extent.resolution_m, "height");
  if (static_cast<std::size_t>(w) * static_cast<std::size_t>(h) > kMaxGridCells) {
    throw std::invalid_argument("grid of " + std::to_string(w) + " x " + std::to_string(h) +
                                " cells is above the cap of " + std::to_string(kMaxGridCells));
  }
  OccupancyGrid grid(w, h, extent.resolution_m, extent.origin, CellState::kFree);
  for (const Shape& s : shapes) rasterize(s, grid, CellState::kOccupied);
  return grid;
}

}  // namespace strata
