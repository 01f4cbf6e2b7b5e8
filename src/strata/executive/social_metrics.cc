#include "strata/executive/social_metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace strata {

SocialMetrics::SocialMetrics(std::size_t persons, SocialMetricsParams params)
    : p_(params), in_contact_(persons, false) {}

std::vector<ContactStart> SocialMetrics::add(const MetricTick& t) {
  const std::size_t n = in_contact_.size();
  if (t.persons_before.size() != n || t.persons_after.size() != n || t.person_radii.size() != n ||
      !(t.present.empty() || t.present.size() == n)) {
    throw std::invalid_argument("SocialMetrics::add: person count differs");
  }
  const Vec2 r0 = t.robot_before.position();
  const Vec2 r1 = t.robot_after.position();
  const Vec2 v = (r1 - r0) / t.dt_s;
  const double turn = std::abs(wrap_angle(t.robot_after.phi - t.robot_before.phi)) / t.dt_s;
  const bool moving = v.norm() > p_.moving_speed_m_s;
  std::vector<ContactStart> started;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    if (!t.present.empty() && t.present[i] == 0) {
      in_contact_[i] = false;
      continue;
    }
    const double d = min_distance_linear_motion(r0, r1, t.persons_before[i], t.persons_after[i]);
    const double clearance = d - t.robot_radius_m - t.person_radii[i];
    nearest = std::min(nearest, clearance);
    const bool contact = clearance < 0.0;
    if (contact && !in_contact_[i]) {
      const bool towards = v.dot(t.persons_before[i] - r0) > 0.0;
      started.push_back({.person = i, .robot_on_person = towards, .robot_moving = moving});
      ++(towards ? robot_on_person_ : person_on_robot_);
      if (moving) ++robot_moving_;
    }
    in_contact_[i] = contact;
  }
  min_clearance_m_ = std::min(min_clearance_m_, nearest);
  if (nearest < p_.intimate_m) intimate_s_ += t.dt_s;
  if (nearest < p_.personal_m) personal_s_ += t.dt_s;
  const bool still = v.norm() < p_.still_speed_m_s && turn < p_.still_turn_rad_s;
  if (t.en_route && still && !(nearest < p_.freezing_alone_m)) freezing_s_ += t.dt_s;
  path_m_ += (r1 - r0).norm();
  time_s_ += t.dt_s;
  return started;
}

void StallMeter::add(double t_s, bool judged, int goal, double remaining_m) {
  if (!judged || !std::isfinite(remaining_m) || goal != goal_) {
    window_.clear();
    goal_ = judged ? goal : -1;
    if (!judged || !std::isfinite(remaining_m)) return;
  }
  window_.emplace_back(t_s, remaining_m);
  // Keep the newest sample at or before t − window as the window's start.
  const double start = t_s - p_.window_s + 1e-9;
  while (window_.size() > 1 && window_[1].first <= start) window_.pop_front();
  if (window_.front().first > start) return;  // not a full window yet
  if (window_.front().second - remaining_m < p_.min_progress_m) {
    stalled_s_ += t_s - std::max(window_.front().first, counted_until_s_);
    counted_until_s_ = t_s;
  }
}

}  // namespace strata
