#include "strata/planning/person_penalty.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace strata {

RouteForecast forecast_route(std::span<const Vec2> route, bool loop, double speed_m_s,
                             double dwell_s, double radius_m, double step_s, int steps) {
  if (route.empty() || !(speed_m_s > 0) || !(step_s > 0) || steps < 0) {
    throw std::invalid_argument("forecast_route: empty route or non-positive speed or step");
  }
  RouteForecast f;
  f.step_s = step_s;
  f.radius_m = radius_m;
  // Walk the timeline of stand/walk phases while sampling every step_s.
  std::size_t at = 0;  // current waypoint
  double phase_left = std::max(dwell_s, 0.0);
  bool standing = true;
  bool finished = route.size() == 1;
  Vec2 pos = route[0];
  const double dt = step_s;
  f.positions.push_back(pos);
  for (int k = 1; k <= steps; ++k) {
    double left = dt;
    while (left > 0 && !finished) {
      if (standing) {
        const double used = std::min(left, phase_left);
        left -= used;
        phase_left -= used;
        if (phase_left <= 0) {
          if (at + 1 >= route.size() && !loop) {
            finished = true;
            break;
          }
          standing = false;
        }
      } else {
        const Vec2& target = route[(at + 1) % route.size()];
        const double dist = (target - pos).norm();
        const double can = speed_m_s * left;
        if (can >= dist) {
          left -= dist / speed_m_s;
          pos = target;
          at = (at + 1) % route.size();
          standing = true;
          phase_left = std::max(dwell_s, 0.0);
        } else {
          pos += (target - pos) * (can / dist);
          left = 0;
        }
      }
    }
    f.positions.push_back(pos);
  }
  return f;
}

namespace {

// Positions are metres on maps of at most a few hundred metres: rounding in
// the centres and the bucket bounds is below 1e-12 m, so widening each query
// by a micrometre keeps every cell within reach without adding any in practice.
constexpr double kQuerySlackM = 1e-6;

// The persons' positions are sampled at this many instants of each step.
constexpr int kInstants = 4;

}  // namespace

CellBuckets::CellBuckets(const Abstraction& abstraction) {
  const int cells = abstraction.num_drivable_cells();
  const int bins = abstraction.is_lattice() ? 1 : abstraction.params().heading_bins;
  std::vector<Vec2> centre(static_cast<std::size_t>(cells));
  double x1 = 0.0, y1 = 0.0;
  for (int rank = 0; rank < cells; ++rank) {
    centre[rank] = abstraction.state_center(rank * bins);
    if (rank == 0) {
      x0_ = x1 = centre[rank].x();
      y0_ = y1 = centre[rank].y();
    }
    x0_ = std::min(x0_, centre[rank].x());
    x1 = std::max(x1, centre[rank].x());
    y0_ = std::min(y0_, centre[rank].y());
    y1 = std::max(y1, centre[rank].y());
  }
  // About one cell per bucket: a grid's cells are cell_size_m apart, a
  // lattice's representatives at least about merge_distance_m (a millimetre
  // at least, far below any robot's cell, so that a bucket has a size).
  bucket_m_ = std::max(abstraction.is_lattice() ? abstraction.params().merge_distance_m
                                                : abstraction.params().cell_size_m,
                       1e-3);
  // No more buckets than a few per cell (a sparse lattice over a large map).
  while ((std::floor((x1 - x0_) / bucket_m_) + 1) * (std::floor((y1 - y0_) / bucket_m_) + 1) >
         4.0 * cells + 64) {
    bucket_m_ *= 2;
  }
  columns_ = static_cast<int>(std::floor((x1 - x0_) / bucket_m_)) + 1;
  rows_ = static_cast<int>(std::floor((y1 - y0_) / bucket_m_)) + 1;
  const auto bucket_of = [&](const Vec2& c) {
    const int col =
        std::clamp(static_cast<int>(std::floor((c.x() - x0_) / bucket_m_)), 0, columns_ - 1);
    const int row =
        std::clamp(static_cast<int>(std::floor((c.y() - y0_) / bucket_m_)), 0, rows_ - 1);
    return row * columns_ + col;
  };
  start_.assign(static_cast<std::size_t>(columns_) * rows_ + 1, 0);
  for (int rank = 0; rank < cells; ++rank) ++start_[bucket_of(centre[rank]) + 1];
  for (std::size_t b = 1; b < start_.size(); ++b) start_[b] += start_[b - 1];
  ranks_.resize(static_cast<std::size_t>(cells));
  centres_.resize(static_cast<std::size_t>(cells));
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (int rank = 0; rank < cells; ++rank) {
    const int at = fill[bucket_of(centre[rank])]++;
    ranks_[at] = rank;
    centres_[at] = centre[rank];
  }
}

bool CellBuckets::range(double v, double reach_m, double origin, int n, int& lo, int& hi) const {
  const double a = std::floor((v - reach_m - kQuerySlackM - origin) / bucket_m_);
  const double b = std::floor((v + reach_m + kQuerySlackM - origin) / bucket_m_);
  // NaN fails both comparisons and is skipped, as it occupies nothing.
  if (!(b >= 0.0) || !(a < static_cast<double>(n))) return false;
  lo = a < 0.0 ? 0 : static_cast<int>(a);
  hi = b >= static_cast<double>(n - 1) ? n - 1 : static_cast<int>(b);
  return true;
}

PersonOccupancy::PersonOccupancy(const Abstraction& abstraction, double margin_m)
    : abstraction_(&abstraction),
      margin_m_(margin_m),
      buckets_(abstraction),
      seen_(static_cast<std::size_t>(abstraction.num_drivable_cells()), 0) {}

void PersonOccupancy::assign(std::span<const RouteForecast> forecasts) {
  occupied_.clear();
  for (const RouteForecast& f : forecasts) occupied_.push_back(occupy(f));
}

void PersonOccupancy::set(std::size_t i, const RouteForecast& forecast) {
  if (i > occupied_.size()) throw std::out_of_range("PersonOccupancy::set: no such forecast");
  if (i == occupied_.size()) {
    occupied_.push_back(occupy(forecast));
  } else {
    occupied_[i] = occupy(forecast);
  }
}

int PersonOccupancy::steps() const {
  if (occupied_.empty()) return 0;
  int steps = occupied_[0].steps;
  for (const Cells& c : occupied_) steps = std::min(steps, c.steps);
  return steps;
}

PersonOccupancy::Cells PersonOccupancy::occupy(const RouteForecast& f) {
  const Abstraction& a = *abstraction_;
  Cells out;
  out.steps = static_cast<int>(f.positions.size());
  out.start.push_back(0);
  const double step_ratio = a.params().primitive_time_s;
  const double reach = f.radius_m + a.robot().radius_m + margin_m_;
  const int last = static_cast<int>(f.positions.size()) - 1;
  std::array<Vec2, kInstants> points, previous;
  for (int k = 1; k < out.steps; ++k) {
    for (int j = 1; j <= kInstants; ++j) {
      // Time of instant j in forecast steps (forecasts may use another step than T).
      const double t = ((k - 1) + static_cast<double>(j) / kInstants) * step_ratio / f.step_s;
      const int i0 = std::min(static_cast<int>(std::floor(t)), last);
      const int i1 = std::min(i0 + 1, last);
      const double w = std::clamp(t - i0, 0.0, 1.0);
      points[j - 1] = (1 - w) * f.positions[i0] + w * f.positions[i1];
    }
    if (k > 1 && points == previous) {
      // A person standing (a way, a forecast held at its horizon): the same
      // points occupy the same cells as in the step before.
      const int from = out.start[k - 2], to = out.start[k - 1];
      out.ranks.reserve(out.ranks.size() + static_cast<std::size_t>(to - from));
      for (int i = from; i < to; ++i) out.ranks.push_back(out.ranks[i]);
    } else {
      if (++visit_ == 0) {  // wrapped: forget every earlier visit
        std::fill(seen_.begin(), seen_.end(), 0);
        visit_ = 1;
      }
      for (const Vec2& p : points) {
        buckets_.near(p, reach, [&](int rank, const Vec2& c) {
          if (seen_[rank] != visit_ && (p - c).norm() < reach) {
            seen_[rank] = visit_;
            out.ranks.push_back(rank);
          }
        });
      }
    }
    previous = points;
    out.start.push_back(static_cast<int>(out.ranks.size()));
  }
  return out;
}

StepPenalties PersonOccupancy::penalties(double cost) const {
  if (occupied_.empty() || cost == 0.0) return {};
  const int steps = this->steps();
  const Abstraction& a = *abstraction_;
  StepPenalties pen(steps, a.system().num_states());
  // A lattice state is its own cell (num_drivable_cells() = |S|).
  const int bins = a.is_lattice() ? 1 : a.params().heading_bins;
  std::vector<int> marked(static_cast<std::size_t>(a.num_drivable_cells()), 0);
  for (int k = 1; k < steps; ++k) {
    for (const Cells& c : occupied_) {
      for (int i = c.start[k - 1]; i < c.start[k]; ++i) {
        const int rank = c.ranks[i];
        if (marked[rank] == k) continue;  // another person's, already costed
        marked[rank] = k;
        for (int h = 0; h < bins; ++h) pen.add(k, rank * bins + h, cost);
      }
    }
  }
  return pen;
}

StepPenalties person_penalties(const Abstraction& abstraction,
                               std::span<const RouteForecast> forecasts, double cost,
                               double margin_m) {
  if (forecasts.empty() || cost == 0.0) return {};
  PersonOccupancy occupancy(abstraction, margin_m);
  occupancy.assign(forecasts);
  return occupancy.penalties(cost);
}

}  // namespace strata
