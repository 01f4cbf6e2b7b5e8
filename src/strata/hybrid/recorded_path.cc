#include "strata/hybrid/recorded_path.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace strata {
namespace {

// The slope of segment [k, k + 1].
Vec2 slope(const RecordedPath& p, std::size_t k) {
  return (p.positions[k + 1] - p.positions[k]) / (p.times_s[k + 1] - p.times_s[k]);
}

// The tangent at sample k (file comment).
Vec2 tangent(const RecordedPath& p, std::size_t k) {
  const std::size_t n = p.times_s.size();
  if (k == 0) return slope(p, 0);
  if (k + 1 == n) return slope(p, k - 1);
  const double left = p.times_s[k] - p.times_s[k - 1];
  const double right = p.times_s[k + 1] - p.times_s[k];
  return (left * slope(p, k) + right * slope(p, k - 1)) / (left + right);
}

// The segment [k, k + 1] holding t (clamped to the path's segments) and the
// local parameter s in [0, 1].
std::size_t segment_of(const RecordedPath& p, double t, double& s) {
  const auto it = std::upper_bound(p.times_s.begin(), p.times_s.end(), t);
  std::size_t k = static_cast<std::size_t>(it - p.times_s.begin());
  k = std::clamp<std::size_t>(k, 1, p.times_s.size() - 1) - 1;
  const double h = p.times_s[k + 1] - p.times_s[k];
  s = std::clamp((t - p.times_s[k]) / h, 0.0, 1.0);
  return k;
}

}  // namespace

Vec2 RecordedPath::position_at(double t) const {
  if (times_s.size() == 1 || t <= start_s()) return positions.front();
  if (t >= end_s()) return positions.back();
  double s = 0.0;
  const std::size_t k = segment_of(*this, t, s);
  const double h = times_s[k + 1] - times_s[k];
  // The cubic Hermite basis.
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
  const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  return h00 * positions[k] + h10 * h * tangent(*this, k) + h01 * positions[k + 1] +
         h11 * h * tangent(*this, k + 1);
}

Vec2 RecordedPath::velocity_at(double t) const {
  if (times_s.size() == 1 || !covers(t)) return Vec2::Zero();
  double s = 0.0;
  const std::size_t k = segment_of(*this, t, s);
  const double h = times_s[k + 1] - times_s[k];
  const double s2 = s * s;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1;
  const double d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
  return (d00 * positions[k] + d01 * positions[k + 1]) / h + d10 * tangent(*this, k) +
         d11 * tangent(*this, k + 1);
}

void check_recorded_path(const RecordedPath& path, const std::string& who) {
  if (path.empty()) throw std::invalid_argument(who + "empty recording");
  if (path.times_s.size() != path.positions.size()) {
    throw std::invalid_argument(who + "recording times and positions differ in length");
  }
  for (std::size_t k = 0; k < path.times_s.size(); ++k) {
    if (!std::isfinite(path.times_s[k]) || !path.positions[k].allFinite()) {
      throw std::invalid_argument(who + "non-finite recording sample");
    }
    if (k > 0 && !(path.times_s[k] > path.times_s[k - 1])) {
      throw std::invalid_argument(who + "recording times do not increase");
    }
  }
}

}  // namespace strata
