#include "strata/planning/person_penalty.h"

#include <algorithm>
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

StepPenalties person_penalties(const Abstraction& abstraction,
                               std::span<const RouteForecast> forecasts, double cost,
                               double margin_m) {
  const TransitionSystem& ts = abstraction.system();
  if (forecasts.empty() || cost == 0.0) return {};
  int steps = static_cast<int>(forecasts[0].positions.size());
  for (const RouteForecast& f : forecasts)
    steps = std::min(steps, static_cast<int>(f.positions.size()));
  const double step_ratio = abstraction.params().primitive_time_s;
  StepPenalties pen(steps, ts.num_states());
  // A lattice state is its own cell (num_drivable_cells() = |S|).
  const int bins = abstraction.is_lattice() ? 1 : abstraction.params().heading_bins;
  constexpr int kInstants = 4;
  // The persons' positions at the instants of step k do not depend on the
  // cell: computed once per step, then every cell is tested against them.
  std::vector<Vec2> points;
  std::vector<double> reaches;
  points.reserve(forecasts.size() * kInstants);
  reaches.reserve(forecasts.size() * kInstants);
  for (int k = 1; k < steps; ++k) {
    points.clear();
    reaches.clear();
    for (const RouteForecast& f : forecasts) {
      const double reach = f.radius_m + abstraction.robot().radius_m + margin_m;
      for (int j = 1; j <= kInstants; ++j) {
        // Time of instant j in forecast steps (forecasts may use another step than T).
        const double t = ((k - 1) + static_cast<double>(j) / kInstants) * step_ratio / f.step_s;
        const int i0 =
            std::min(static_cast<int>(std::floor(t)), static_cast<int>(f.positions.size()) - 1);
        const int i1 = std::min(i0 + 1, static_cast<int>(f.positions.size()) - 1);
        const double w = std::clamp(t - i0, 0.0, 1.0);
        points.push_back((1 - w) * f.positions[i0] + w * f.positions[i1]);
        reaches.push_back(reach);
      }
    }
    for (int rank = 0; rank < abstraction.num_drivable_cells(); ++rank) {
      const Vec2 c = abstraction.state_center(rank * bins);
      bool occupied = false;
      for (std::size_t i = 0; i < points.size() && !occupied; ++i) {
        occupied = (points[i] - c).norm() < reaches[i];
      }
      if (occupied) {
        for (int h = 0; h < bins; ++h) pen.add(k, rank * bins + h, cost);
      }
    }
  }
  return pen;
}

}  // namespace strata
