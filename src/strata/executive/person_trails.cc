#include "strata/executive/person_trails.h"

#include <algorithm>
#include <cmath>

namespace strata {

namespace {

// A standing person's newest approach is walked back only this soon after.
constexpr double kReverseMaxAgeS = 10.0;

// Least-squares line through (t_i, p_i) for i in [first, n): position at
// t_now, velocity, and the RMS residual.
void fit_line(const std::vector<Vec2>& p, const std::vector<double>& t, std::size_t first,
              double t_now, Vec2& position, Vec2& velocity, double& rms) {
  const std::size_t n = p.size() - first;
  double tm = 0.0;
  Vec2 pm = Vec2::Zero();
  for (std::size_t i = first; i < p.size(); ++i) {
    tm += t[i];
    pm += p[i];
  }
  tm /= static_cast<double>(n);
  pm /= static_cast<double>(n);
  double stt = 0.0;
  Vec2 stp = Vec2::Zero();
  for (std::size_t i = first; i < p.size(); ++i) {
    stt += (t[i] - tm) * (t[i] - tm);
    stp += (t[i] - tm) * (p[i] - pm);
  }
  velocity = stt > 1e-12 ? Vec2(stp / stt) : Vec2(Vec2::Zero());
  position = pm + velocity * (t_now - tm);
  double ss = 0.0;
  for (std::size_t i = first; i < p.size(); ++i)
    ss += (p[i] - (pm + velocity * (t[i] - tm))).squaredNorm();
  rms = std::sqrt(ss / static_cast<double>(n));
}

}  // namespace

void PersonTrails::observe(int person, const Vec2& measured, double radius_m, double t_s,
                           const EvasionSettings& s) {
  if (person < 0 || !measured.allFinite() || !std::isfinite(t_s)) return;
  if (static_cast<std::size_t>(person) >= trails_.size()) {
    trails_.resize(static_cast<std::size_t>(person) + 1);
  }
  Trail& tr = trails_[static_cast<std::size_t>(person)];
  if (!tr.window_t.empty() && t_s <= tr.window_t.back()) return;
  tr.first_s = std::min(tr.first_s, t_s);
  tr.window.push_back(measured);
  tr.window_t.push_back(t_s);
  while (tr.window_t.front() < t_s - o_.window_s - 1e-9) {
    tr.window.erase(tr.window.begin());
    tr.window_t.erase(tr.window_t.begin());
  }
  Vec2 pos = measured, vel = Vec2::Zero();
  if (tr.window.size() >= 3) {
    double rms = 0.0;
    fit_line(tr.window, tr.window_t, 0, t_s, pos, vel, rms);
    // A turn or a start within the window bends the track: fit its newer half.
    if (rms > 0.05 && tr.window.size() >= 6) {
      fit_line(tr.window, tr.window_t, tr.window.size() / 2, t_s, pos, vel, rms);
    }
  }
  tr.estimate = {.position = pos, .velocity = vel, .radius_m = radius_m};
  tr.has_estimate = true;
  const double speed = vel.norm();
  // The first fixes of a person fit a velocity over a fraction of the window,
  // noise enough to pass for walking: a standing person left a speck of way
  // (and a robot "off the ways" beside it drove on into the real ones).
  const bool settled = tr.window_t.back() - tr.window_t.front() >= 0.5 * o_.window_s - 1e-9;
  if (!settled || speed < s.walking_speed_m_s || t_s - tr.last_s < o_.record_every_s - 1e-9) {
    return;
  }
  if (tr.samples.size() >= o_.max_samples) {
    tr.samples.erase(tr.samples.begin(),
                     tr.samples.begin() + static_cast<std::ptrdiff_t>(tr.samples.size() / 2));
  }
  if (way_map_ && !tr.samples.empty() &&
      t_s - tr.samples.back().time_s <= 3.0 * o_.record_every_s) {
    way_map_->add_segment(person, tr.samples.back().position, pos, radius_m);
  }
  tr.samples.push_back({pos, vel, t_s});
  tr.last_s = t_s;
  tr.max_speed_m_s = std::max(tr.max_speed_m_s, speed);
}

std::vector<Vec2> PersonTrails::ways(double spacing_m) const {
  std::vector<Vec2> out;
  const double s2 = spacing_m * spacing_m;
  for (const Trail& tr : trails_) {
    for (const Sample& p : tr.samples) {
      bool near = false;
      for (const Vec2& q : out) {
        if ((q - p.position).squaredNorm() < s2) {
          near = true;
          break;
        }
      }
      if (!near) out.push_back(p.position);
    }
  }
  return out;
}

void PersonTrails::enable_way_map(const Vec2& lower, const Vec2& extent) {
  way_map_.emplace(lower, extent);
}

double PersonTrails::max_speed(int person) const {
  if (person < 0 || static_cast<std::size_t>(person) >= trails_.size()) return 0.0;
  return trails_[static_cast<std::size_t>(person)].max_speed_m_s;
}

double PersonTrails::first_seen_s(int person) const {
  if (person < 0 || static_cast<std::size_t>(person) >= trails_.size()) return 1e18;
  return trails_[static_cast<std::size_t>(person)].first_s;
}

const MovingDisc* PersonTrails::estimate(int person) const {
  if (person < 0 || static_cast<std::size_t>(person) >= trails_.size()) return nullptr;
  const Trail& tr = trails_[static_cast<std::size_t>(person)];
  return tr.has_estimate ? &tr.estimate : nullptr;
}

std::size_t PersonTrails::samples(int person) const {
  if (person < 0 || static_cast<std::size_t>(person) >= trails_.size()) return 0;
  return trails_[static_cast<std::size_t>(person)].samples.size();
}

void PersonTrails::forecasts(int person, double t_s, const EvasionSettings& s,
                             std::vector<ForecastPath>& out) const {
  forecasts(person, t_s, s, out, o_.trails_while_walking);
}

void PersonTrails::forecasts(int person, double t_s, const EvasionSettings& s,
                             std::vector<ForecastPath>& out, bool walking_trails) const {
  const MovingDisc* est = estimate(person);
  if (est == nullptr) return;
  const MovingDisc& track = *est;
  out.push_back(constant_velocity_forecast(person, track, s));
  const Trail& tr = trails_[static_cast<std::size_t>(person)];
  const std::vector<Sample>& w = tr.samples;
  const double speed_now = track.velocity.norm();
  const bool walking = speed_now >= s.walking_speed_m_s;
  if (walking && o_.way_bound_m > 0.0 && way_map_ &&
      way_map_->distance(person, track.position) < o_.way_bound_m &&
      passed_alike(tr, track.position, Vec2(track.velocity / speed_now), t_s,
                   o_.way_bound_min_cos)) {
    // A habitual way: the straight forecast ends where the way does (the
    // constant-velocity forecast walked anna on past the end of her way,
    // and the robot fled from a person who was about to turn back).
    std::vector<Vec2>& p = out.back().positions;
    for (std::size_t k = 1; k < p.size(); ++k) {
      if (way_map_->distance(person, p[k]) > o_.way_bound_m) {
        std::fill(p.begin() + static_cast<std::ptrdiff_t>(k), p.end(), p[k - 1]);
        break;
      }
    }
    walking_trails = true;
  }
  // A walking person keeps its heading until it stands at a waypoint (the
  // constant-velocity hypothesis); one standing may walk off along any way.
  if (walking && !walking_trails) return;
  const double speed = walking ? speed_now : tr.max_speed_m_s;
  if (speed < s.walking_speed_m_s) return;
  const Vec2 heading = walking ? Vec2(track.velocity / speed_now) : Vec2::Zero();
  const double r2 = o_.match_radius_m * o_.match_radius_m;
  const int steps = s.steps();
  const std::size_t first_new = out.size();
  if (!walking && !w.empty() && t_s - w.back().time_s < kReverseMaxAgeS &&
      (w.back().position - track.position).squaredNorm() < 4.0 * r2) {
    // Most often a person at the end of a way walks back the way it came:
    // its newest approach, reversed (up to where it stood before).
    const Vec2 offset = track.position - w.back().position;
    ForecastPath f{.person = person,
                   .radius_m = track.radius_m,
                   .walking = true,
                   .positions = {},
                   .primary = false};
    f.positions.reserve(static_cast<std::size_t>(steps) + 1);
    f.positions.push_back(track.position);
    follow_trail(w, w.size() - 1, true, 3.0 * o_.record_every_s + 1e-9, offset, speed * s.dt_s,
                 steps, f.positions);
    if ((f.positions.back() - track.position).norm() > 0.3) out.push_back(std::move(f));
  }
  int made = 0;
  // Newest passes first; a pass is a run of consecutive samples near the
  // person, represented by its sample nearest to it.
  std::ptrdiff_t j = static_cast<std::ptrdiff_t>(w.size()) - 1;
  while (j >= 0 && made < o_.max_hypotheses) {
    const Sample& sj = w[static_cast<std::size_t>(j)];
    if (sj.time_s > t_s - o_.recent_s || (sj.position - track.position).squaredNorm() >= r2) {
      --j;
      continue;
    }
    std::ptrdiff_t best = -1;
    double best_d2 = r2;
    std::ptrdiff_t k = j;
    for (; k >= 0 && (w[static_cast<std::size_t>(k)].position - track.position).squaredNorm() < r2;
         --k) {
      const Sample& sk = w[static_cast<std::size_t>(k)];
      const double d2 = (sk.position - track.position).squaredNorm();
      const bool alike = !walking || sk.velocity.dot(heading) > 0.5 * sk.velocity.norm();
      if (alike && d2 < best_d2) {
        best_d2 = d2;
        best = k;
      }
    }
    j = k;
    if (best < 0) continue;
    // Walk the trail on from `best`, shifted to start at the person, at `speed`.
    const Vec2 offset = track.position - w[static_cast<std::size_t>(best)].position;
    ForecastPath f{.person = person,
                   .radius_m = track.radius_m,
                   .walking = true,
                   .positions = {},
                   .primary = false};
    f.positions.reserve(static_cast<std::size_t>(steps) + 1);
    f.positions.push_back(track.position);
    follow_trail(w, static_cast<std::size_t>(best), false, 0.0, offset, speed * s.dt_s, steps,
                 f.positions);
    // A hypothesis ending near an earlier one adds nothing.
    bool duplicate = false;
    for (std::size_t i = first_new; i < out.size(); ++i) {
      duplicate = duplicate || (out[i].positions.back() - f.positions.back()).norm() < 0.5;
    }
    if (duplicate) continue;
    out.push_back(std::move(f));
    ++made;
  }
}

bool PersonTrails::passed_alike(const Trail& tr, const Vec2& at, const Vec2& heading, double t_s,
                                double min_cos) const {
  const double r2 = o_.match_radius_m * o_.match_radius_m;
  for (const Sample& p : tr.samples) {
    if (p.time_s > t_s - o_.recent_s) break;  // samples are oldest first
    if ((p.position - at).squaredNorm() < r2 &&
        p.velocity.dot(heading) > min_cos * p.velocity.norm())
      return true;
  }
  return false;
}

void PersonTrails::follow_trail(const std::vector<Sample>& w, std::size_t seg, bool backwards,
                                double max_gap_s, const Vec2& offset, double step_len, int steps,
                                std::vector<Vec2>& positions) {
  Vec2 at = positions.back();
  auto has_next = [&] {
    return backwards ? seg > 0 && w[seg].time_s - w[seg - 1].time_s <= max_gap_s
                     : seg + 1 < w.size();
  };
  for (int n = 1; n <= steps; ++n) {
    double left = step_len;
    while (left > 0.0 && has_next()) {
      const std::size_t to = backwards ? seg - 1 : seg + 1;
      const Vec2 next = w[to].position + offset;
      const double d = (next - at).norm();
      if (d > left) {
        at += (next - at) * (left / d);
        left = 0.0;
      } else {
        at = next;
        left -= d;
        seg = to;
      }
    }
    positions.push_back(at);
  }
}

}  // namespace strata
