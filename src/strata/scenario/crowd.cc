#include "strata/scenario/crowd.h"

#include <algorithm>
#include <cmath>

namespace strata {

Vec2 CrowdTransform::apply(const Vec2& p) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * p.x() - s * p.y() + x, s * p.x() + c * p.y() + y};
}

std::vector<const PedestrianTrack*> CrowdSpec::selected() const {
  std::vector<const PedestrianTrack*> out;
  if (ids.empty()) {
    for (const PedestrianTrack& t : tracks.tracks) out.push_back(&t);
    return out;
  }
  std::vector<int> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  for (int id : sorted) {
    const int i = tracks.index_of(id);
    if (i >= 0) out.push_back(&tracks.tracks[static_cast<std::size_t>(i)]);
  }
  return out;
}

std::string CrowdSpec::person_name(int id) const {
  return name_prefix + "_" + std::to_string(id);
}

double draw_crowd_start_s(const CrowdSpec& crowd, double horizon_s, Rng rng) {
  if (crowd.start_s) return *crowd.start_s;
  const double lo = crowd.first_s(), hi = crowd.last_s();
  const double latest = hi - horizon_s;
  return latest > lo ? rng.uniform(lo, latest) : rng.uniform(lo, hi);
}

std::vector<PersonParams> crowd_persons(const CrowdSpec& crowd, double start_s, double horizon_s) {
  std::vector<PersonParams> out;
  const double dt = crowd.tracks.frame_s;
  for (const PedestrianTrack* t : crowd.selected()) {
    const double first = t->first_frame() * dt - start_s;
    const double last = t->last_frame() * dt - start_s;
    if (last < 0.0 || first > horizon_s) continue;
    PersonParams p;
    p.name = crowd.person_name(t->id);
    p.radius_m = crowd.radius_m;
    p.model = kRecordedPersonModel;
    p.loop = false;
    p.pace_change_mean_s = 0.0;
    p.dwell_min_s = p.dwell_max_s = 0.0;
    p.skip_probability = p.turn_back_probability = 0.0;
    p.sees_robot = 0.0;  // as blind to the robot as the recording
    for (std::size_t k = 0; k < t->frames.size(); ++k) {
      p.recording.times_s.push_back(t->frames[k] * dt - start_s);
      p.recording.positions.push_back(crowd.transform.apply(t->positions[k]));
    }
    // The route and the pace describe the walk to readers of PersonParams
    // (its ends, its mean speed); the recorded model follows the recording.
    p.route = {p.recording.positions.front(), p.recording.positions.back()};
    double length = 0.0;
    for (std::size_t k = 1; k < t->frames.size(); ++k) {
      length += (p.recording.positions[k] - p.recording.positions[k - 1]).norm();
    }
    const double duration = last - first;
    if (duration > 0.0 && length > 0.0) p.speed_min_m_s = p.speed_max_m_s = length / duration;
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace strata
