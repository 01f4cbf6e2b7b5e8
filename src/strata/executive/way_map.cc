#include "strata/executive/way_map.h"

#include <algorithm>
#include <cmath>

namespace strata {

namespace {

double point_segment_distance(const Vec2& q, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double l2 = d.squaredNorm();
  const double s = l2 > 1e-12 ? std::clamp((q - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (q - (a + s * d)).norm();
}

}  // namespace

WayMap::WayMap(const Vec2& lower, const Vec2& extent, double resolution_m, double max_distance_m)
    : lower_(lower), res_(resolution_m), max_d_(max_distance_m) {
  nx_ = std::max(1, static_cast<int>(std::ceil(extent.x() / res_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(extent.y() / res_)));
}

int WayMap::cell_index(const Vec2& q) const {
  const int ix = static_cast<int>(std::floor((q.x() - lower_.x()) / res_));
  const int iy = static_cast<int>(std::floor((q.y() - lower_.y()) / res_));
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return -1;
  return iy * nx_ + ix;
}

void WayMap::add_segment(int person, const Vec2& a, const Vec2& b, double radius_m) {
  if (person < 0 || !a.allFinite() || !b.allFinite()) return;
  if (static_cast<std::size_t>(person) >= people_.size()) {
    people_.resize(static_cast<std::size_t>(person) + 1);
    for (Person& p : people_) {
      if (p.distance.empty()) {
        p.distance.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_),
                          static_cast<float>(max_d_));
      }
    }
  }
  Person& p = people_[static_cast<std::size_t>(person)];
  p.radius_m = radius_m;
  // The cells within max_d_ of the segment's bounding box.
  const int x0 = std::max(
      0, static_cast<int>(std::floor((std::min(a.x(), b.x()) - max_d_ - lower_.x()) / res_)));
  const int x1 = std::min(
      nx_ - 1, static_cast<int>(std::floor((std::max(a.x(), b.x()) + max_d_ - lower_.x()) / res_)));
  const int y0 = std::max(
      0, static_cast<int>(std::floor((std::min(a.y(), b.y()) - max_d_ - lower_.y()) / res_)));
  const int y1 = std::min(
      ny_ - 1, static_cast<int>(std::floor((std::max(a.y(), b.y()) + max_d_ - lower_.y()) / res_)));
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      const Vec2 c = lower_ + Vec2((ix + 0.5) * res_, (iy + 0.5) * res_);
      float& cell = p.distance[static_cast<std::size_t>(iy * nx_ + ix)];
      cell = std::min(cell, static_cast<float>(point_segment_distance(c, a, b)));
    }
  }
}

double WayMap::distance(int person, const Vec2& q) const {
  if (person < 0 || static_cast<std::size_t>(person) >= people_.size()) return max_d_;
  const int i = cell_index(q);
  if (i < 0) return max_d_;
  return people_[static_cast<std::size_t>(person)].distance[static_cast<std::size_t>(i)];
}

double WayMap::clearance(const Vec2& q, double robot_radius_m) const {
  double best = max_d_ - robot_radius_m - 0.25;
  const int i = cell_index(q);
  if (i < 0) return best;
  for (const Person& p : people_) {
    best = std::min(best, p.distance[static_cast<std::size_t>(i)] - robot_radius_m - p.radius_m);
  }
  return best;
}

}  // namespace strata
