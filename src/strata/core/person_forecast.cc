#include "strata/core/person_forecast.h"

#include <algorithm>

namespace strata {

const char* to_string(HypothesisKind k) {
  switch (k) {
    case HypothesisKind::kConstantVelocity:
      return "constant_velocity";
    case HypothesisKind::kStop:
      return "stop";
    case HypothesisKind::kAlongWay:
      return "along_way";
    case HypothesisKind::kVeerLeft:
      return "veer_left";
    case HypothesisKind::kVeerRight:
      return "veer_right";
    case HypothesisKind::kSlowDown:
      return "slow_down";
    case HypothesisKind::kFlow:
      return "flow";
  }
  return "unknown";
}

Vec2 PersonForecast::position_at(std::size_t h, double t_s) const {
  const std::vector<Vec2>& p = hypotheses[h].positions;
  const double s = (t_s - t0_s) / step_s;
  if (!(s > 0.0)) return p.front();
  const double last = static_cast<double>(p.size() - 1);
  if (s >= last) return p.back();
  const std::size_t i = static_cast<std::size_t>(s);
  const double f = s - static_cast<double>(i);
  return (1.0 - f) * p[i] + f * p[i + 1];
}

void PersonForecast::append_discs(double min_weight, double dt_s, int horizon,
                                  std::vector<PredictedDisc>& out) const {
  for (std::size_t h = 0; h < hypotheses.size(); ++h) {
    if (hypotheses[h].weight < min_weight) continue;
    PredictedDisc d;
    d.radius_m = radius_m;
    d.positions.resize(static_cast<std::size_t>(std::max(horizon, 0)) + 1);
    for (int j = 0; j <= horizon; ++j) {
      d.positions[static_cast<std::size_t>(j)] = position_at(h, t0_s + j * dt_s);
    }
    out.push_back(std::move(d));
  }
}

}  // namespace strata
