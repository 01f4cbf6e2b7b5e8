#include "strata/executive/evasion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace strata {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSafeBuffer = 0.05;   // safe manoeuvres keep this much beyond the margin
constexpr double kEarlyWindowS = 0.3;  // "contact is imminent" looks this far ahead
// Hysteresis for the previous manoeuvre, m: an escape under way is kept
// unless another one is clearly better. A tuned value with no physical
// source; it goes with this library when the control layer replaces it.
constexpr double kPreviousBonus = 0.05;
// A person this close: move only to gain clearance (a larger value froze
// escapes still under way, and the person walked into the stopped robot).
// Tuned too, and likewise due to go with this library.
constexpr double kCloseClearanceM = 0.12;

}  // namespace

int EvasionSettings::steps() const {
  return std::max(1, static_cast<int>(std::ceil(horizon_s / dt_s - 1e-9)));
}

ForecastPath constant_velocity_forecast(int person, const MovingDisc& p, const EvasionSettings& s) {
  ForecastPath f{.person = person,
                 .radius_m = p.radius_m,
                 .walking = p.velocity.norm() >= s.walking_speed_m_s,
                 .positions = {}};
  const Vec2 v = f.walking ? p.velocity : Vec2::Zero();
  const int n = s.steps();
  f.positions.reserve(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) f.positions.push_back(p.position + v * (k * s.dt_s));
  return f;
}

ThreatAssessment standing_threat(const Vec2& at, double robot_radius_m,
                                 std::span<const ForecastPath> forecasts,
                                 const EvasionSettings& s) {
  ThreatAssessment a;
  for (const ForecastPath& f : forecasts) {
    if (!f.walking || f.positions.empty()) continue;
    const double now = (f.positions.front() - at).norm() - f.radius_m - robot_radius_m;
    double worst = kInf;
    for (std::size_t k = 1; k < f.positions.size(); ++k) {
      const double t = static_cast<double>(k) * s.dt_s;
      const double c = (f.positions[k] - at).norm() - f.radius_m - robot_radius_m;
      worst = std::min(worst, c - s.growth_m_s * t);
    }
    // Only a person coming closer is a threat; one walking away or past at
    // a distance is not.
    if (worst < now - 0.05 && worst < a.margin_m) {
      a.margin_m = worst;
      a.person = f.person;
    }
  }
  a.threat = a.person >= 0 && a.margin_m < s.margin_m;
  return a;
}

EvasionPlanner::EvasionPlanner(const RobotParams& robot, const EvasionSettings& settings,
                               const DistanceField* map)
    : robot_(robot), s_(settings), map_(map) {
  steps_ = s_.steps();
  // Manoeuvres: (v1, ω1) for n1 steps, then straight at v2. Turning on the
  // spot and then driving covers a robot facing along the person's path;
  // arcs cover one already moving; reversing covers a person ahead.
  const double vmin = robot_.speed_min_m_s, vmax = robot_.speed_max_m_s;
  const double wmin = robot_.turn_rate_min_rad_s, wmax = robot_.turn_rate_max_rad_s;
  const std::vector<double> v1s = {vmin, 0.0, vmax};
  const std::vector<double> w1s = {wmin, 0.5 * wmin, 0.0, 0.5 * wmax, wmax};
  const std::vector<double> v2s = {vmin, 0.0, vmax};
  const std::vector<int> n1s = {steps_ / 6, steps_ / 3, steps_ / 2, steps_};
  for (double v1 : v1s) {
    for (double w1 : w1s) {
      for (int n1 : n1s) {
        for (double v2 : v2s) {
          if (n1 <= 0) continue;
          if (n1 == steps_ && v2 != v2s.front()) continue;           // no second phase
          if (w1 == 0.0 && v2 == v1 && n1 != n1s.front()) continue;  // the same motion
          std::vector<RobotInput> seq(static_cast<std::size_t>(steps_));
          for (int k = 0; k < steps_; ++k) {
            seq[static_cast<std::size_t>(k)] = k < n1 ? RobotInput(v1, w1) : RobotInput(v2, 0.0);
          }
          candidates_.push_back(std::move(seq));
        }
      }
    }
  }
  stand_still_.assign(static_cast<std::size_t>(steps_), RobotInput::Zero());
}

EvasionPlanner::Scored EvasionPlanner::score(const RobotState& x0,
                                             std::span<const ForecastPath> forecasts,
                                             std::span<const RobotInput> inputs,
                                             double give_up_below) {
  const double r = robot_.radius_m;
  const int early = static_cast<int>(std::ceil(kEarlyWindowS / s_.dt_s - 1e-9));
  const double static_floor =
      map_ ? std::min(0.0, map_->distance(x0.head<2>()) - r - s_.static_margin_m) : 0.0;
  Scored out{.score = kInf, .effort = 0.0, .early_min = kInf, .primary = kInf, .end = x0};
  const double primary_level = s_.margin_m + kSafeBuffer;
  RobotState x = x0;
  for (int k = 1; k <= steps_; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const RobotLocation z = location_for_step(x.head<2>(), forecasts, kk);
    const RobotInput& u = inputs[kk - 1];
    x = robot_flow(z, x, u, s_.dt_s);
    const double f = location_speed_factor(z) * s_.dt_s;
    out.effort += f * (std::abs(u[0]) + 0.3 * std::abs(u[1]));
    const Vec2 p = x.head<2>();
    if (map_ && map_->distance(p) - r - s_.static_margin_m < static_floor - 1e-9) {
      out.score = -kInf;
      return out;
    }
    const double t = k * s_.dt_s;
    for (const ForecastPath& fp : forecasts) {
      const double c = (fp.positions[kk] - p).norm() - r - fp.radius_m;
      const double adjusted = fp.walking ? c - s_.growth_m_s * t : c;
      out.score = std::min(out.score, adjusted);
      if (fp.primary) out.primary = std::min(out.primary, adjusted);
      if (k <= early) out.early_min = std::min(out.early_min, c);
    }
    // Can be neither safe nor best, nor safe against the primary hypotheses.
    if (k > early && out.score < give_up_below &&
        (!primary_fallback_ || out.primary < primary_level)) {
      return out;
    }
  }
  out.end = x;
  return out;
}

RobotInput EvasionPlanner::plan(const RobotState& x, std::span<const ForecastPath> forecasts) {
  return plan(x, forecasts, {});
}

RobotLocation EvasionPlanner::location_for_step(const Vec2& p,
                                                std::span<const ForecastPath> forecasts,
                                                std::size_t k) const {
  const double slow2 = robot_.slow_radius_m * robot_.slow_radius_m;
  bool near = false;
  for (const ForecastPath& f : forecasts)
    near = near || (f.positions[k - 1] - p).squaredNorm() < slow2;
  return near ? RobotLocation::kZ2 : RobotLocation::kZ1;
}

double EvasionPlanner::near_min(const RobotState& x0, std::span<const ForecastPath> forecasts,
                                std::span<const RobotInput> inputs) const {
  double out = kInf;
  RobotState x = x0;
  for (std::size_t k = 1; k <= 2 && k <= inputs.size(); ++k) {
    x = robot_flow(location_for_step(x.head<2>(), forecasts, k), x, inputs[k - 1], s_.dt_s);
    for (const ForecastPath& f : forecasts) {
      out = std::min(out, (f.positions[k] - x.head<2>()).norm() - robot_.radius_m - f.radius_m);
    }
  }
  return out;
}

bool EvasionPlanner::closes_in(const RobotState& x0, std::span<const ForecastPath> forecasts,
                               std::span<const RobotInput> inputs) const {
  RobotState x = x0;
  const Vec2 still = x0.head<2>();
  for (std::size_t k = 1; k <= 2 && k <= inputs.size(); ++k) {
    x = robot_flow(location_for_step(x.head<2>(), forecasts, k), x, inputs[k - 1], s_.dt_s);
    for (const ForecastPath& f : forecasts) {
      const double r = robot_.radius_m + f.radius_m;
      if ((f.positions.front() - still).norm() - r >= kCloseClearanceM) continue;
      if ((f.positions[k] - x.head<2>()).norm() < (f.positions[k] - still).norm() - 1e-6) {
        return true;
      }
    }
  }
  return false;
}

RobotInput EvasionPlanner::plan(const RobotState& x, std::span<const ForecastPath> forecasts,
                                const std::function<double(const RobotState&)>& to_goal) {
  for (const ForecastPath& f : forecasts) {
    if (static_cast<int>(f.positions.size()) != steps_ + 1) {
      throw std::invalid_argument("EvasionPlanner::plan: a forecast has the wrong length");
    }
  }
  const double safe_level = s_.margin_m + kSafeBuffer;
  last_braked_ = false;
  // Standing still is the least effort: take it whenever it is safe.
  const Scored still = score(x, forecasts, stand_still_, -kInf);
  if (still.score >= safe_level && !to_goal) {
    previous_.clear();
    last_score_ = still.score;
    return RobotInput::Zero();
  }
  // The previous manoeuvre, one tick on, stopping at its end.
  std::vector<RobotInput> shifted;
  if (static_cast<int>(previous_.size()) == steps_) {
    shifted.assign(previous_.begin() + 1, previous_.end());
    shifted.push_back(RobotInput::Zero());
  }
  const std::vector<RobotInput>* best_safe = nullptr;
  double best_safe_effort = kInf;
  double safe_score = -kInf;
  if (still.score >= safe_level) {
    best_safe = &stand_still_;
    best_safe_effort = to_goal ? to_goal(x) : 0.0;
    safe_score = still.score;
  }
  const std::vector<RobotInput>* best_any = &stand_still_;
  Scored best_any_scored = still;
  double best_any_value = still.score;
  const std::vector<RobotInput>* best_early = &stand_still_;
  double best_early_value = still.early_min;
  // Safe against the primary hypotheses: the largest clearance to all.
  const std::vector<RobotInput>* best_primary = nullptr;
  Scored best_primary_scored = still;
  if (primary_fallback_ && still.primary >= safe_level) best_primary = &stand_still_;
  auto consider = [&](const std::vector<RobotInput>& seq, bool previous) {
    const double bonus = previous ? kPreviousBonus : 0.0;
    const Scored sc = score(x, forecasts, seq, std::min(safe_level, best_any_value - bonus));
    if (std::isinf(sc.score) && sc.score < 0) return;  // leaves the static clearance
    if (sc.score >= safe_level) {
      double effort = sc.effort - (previous ? 2.5 * kPreviousBonus : 0.0);
      if (to_goal) effort = to_goal(sc.end) + 0.01 * sc.effort - (previous ? 0.1 : 0.0);
      if (effort < best_safe_effort) {
        best_safe_effort = effort;
        best_safe = &seq;
        safe_score = sc.score;
      }
    }
    if (sc.score + bonus > best_any_value) {
      best_any_value = sc.score + bonus;
      best_any = &seq;
      best_any_scored = sc;
    }
    if (sc.early_min > best_early_value) {
      best_early_value = sc.early_min;
      best_early = &seq;
    }
    if (primary_fallback_ && sc.primary >= safe_level &&
        (best_primary == nullptr || sc.score + bonus > best_primary_scored.score)) {
      best_primary = &seq;
      best_primary_scored = sc;
      best_primary_scored.score += bonus;
    }
  };
  if (!shifted.empty()) consider(shifted, true);
  for (const std::vector<RobotInput>& c : candidates_) consider(c, false);

  if (best_safe == nullptr && best_primary != nullptr) {
    best_any = best_primary;
    best_any_scored = best_primary_scored;
  }
  const std::vector<RobotInput>* chosen = best_safe != nullptr ? best_safe : best_any;
  double chosen_score = best_safe != nullptr ? safe_score : best_any_scored.score;
  if (best_safe == nullptr && best_any_scored.early_min < 0.02) {
    // Contact within the early window on the clearest manoeuvre: take the
    // one that avoids it longest, or brake when none does.
    if (best_early_value >= 0.02 && best_early != &stand_still_) {
      chosen = best_early;
    } else {
      previous_.clear();
      last_score_ = best_any_scored.score;
      last_braked_ = true;
      return RobotInput::Zero();
    }
  }
  if (chosen == &stand_still_) {
    previous_.clear();
    last_score_ = still.score;
    return RobotInput::Zero();
  }
  // Blame: a contact while the robot moves is the robot's. With a person
  // already this close, moving on is only right when it gains clearance
  // over the next two ticks; otherwise stop and let the person pass.
  double now = kInf;
  for (const ForecastPath& f : forecasts) {
    now = std::min(now, (f.positions.front() - x.head<2>()).norm() - robot_.radius_m - f.radius_m);
  }
  // Turning on the spot does not move the robot's disc: it is never the
  // robot's doing, and it is what a robot facing the wrong way must do
  // first (braking instead kept it facing the person until walked into).
  const bool turns_on_spot = std::all_of(
      chosen->begin(), chosen->begin() + std::min<std::ptrdiff_t>(2, std::ssize(*chosen)),
      [](const RobotInput& u) { return std::abs(u[0]) < 1e-9; });
  if (now < kCloseClearanceM && !turns_on_spot &&
      (near_min(x, forecasts, *chosen) < now + 0.02 || closes_in(x, forecasts, *chosen))) {
    previous_.clear();
    last_score_ = chosen_score;
    last_braked_ = true;
    return RobotInput::Zero();
  }
  if (chosen == &shifted) {
    // `shifted` is local; keep it before returning.
    previous_ = shifted;
    last_score_ = chosen_score;
    return previous_.front();
  }
  previous_ = *chosen;
  last_score_ = chosen_score;
  return previous_.front();
}

}  // namespace strata
