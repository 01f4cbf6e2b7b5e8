#pragma once
/// @file
/// A recorded walk (one person of a pedestrian recording, world/pedestrian_tracks.h)
/// as a function of time: positions at strictly increasing times, joined by a
/// cubic Hermite spline whose tangents are finite differences of the samples:
/// inside, the three-point difference m_k = (h_{k−1}·d_k + h_k·d_{k−1}) /
/// (h_{k−1} + h_k) of the neighbouring segments' slopes d and lengths h
/// (exact for a walk of constant acceleration; with equal spacing it is the
/// Catmull-Rom tangent, Catmull & Rom 1974), at both ends the end segment's
/// slope. The samples' own times are used, so a gap of missing frames keeps
/// its speed.
///
/// Why not the straight lines between frames: a tracker differentiating
/// positions sampled every 0.1 s from a piecewise-linear path sees its
/// velocity jump at every frame (every 0.4 s in the ETH/UCY scenes); the
/// spline passes through the same samples with a continuous velocity (C1),
/// which is how a walking body moves.
///
/// The person is present from the first to the last sample, gaps of missing
/// frames included (interpolated across). Outside that interval position_at()
/// holds the nearest end and velocity_at() is zero.

#include <string>
#include <vector>

#include "strata/core/geometry.h"

namespace strata {

struct RecordedPath {
  std::vector<double> times_s;  ///< strictly increasing, s
  std::vector<Vec2> positions;  ///< same length, m

  bool empty() const { return times_s.empty(); }
  double start_s() const { return times_s.front(); }  ///< precondition: !empty()
  double end_s() const { return times_s.back(); }     ///< precondition: !empty()
  /// start_s() <= t <= end_s(), within kTimeTolerance_s.
  bool covers(double t) const {
    return !empty() && t >= start_s() - kTimeTolerance_s && t <= end_s() + kTimeTolerance_s;
  }
  /// A run's clock is a sum of Δt steps, which drifts from k·Δt by rounding
  /// (about 1e-13 s over a mission); a microsecond absorbs that, so a track
  /// ending on a tick is present at that tick.
  static constexpr double kTimeTolerance_s = 1e-6;
  /// The spline at t, the nearest end outside the path. Precondition: !empty().
  Vec2 position_at(double t) const;
  /// The spline's derivative at t, m/s; zero outside [start_s(), end_s()] and
  /// for a single sample. Precondition: !empty().
  Vec2 velocity_at(double t) const;
};

/// Throws std::invalid_argument unless the path has at least one sample,
/// times and positions are finite and of the same length, and the times
/// strictly increase. `who` prefixes the message.
void check_recorded_path(const RecordedPath& path, const std::string& who);

}  // namespace strata
