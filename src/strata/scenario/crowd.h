#pragma once
/// @file
/// A recorded crowd: the scenario's `crowd:` block, which replays every track
/// of a pedestrian recording (world/pedestrian_tracks.h) as a person of the
/// `recorded` model (hybrid/person_model.h), as SocNavBench replays the ETH
/// and UCY scenes around a robot.
///
///   crowd:
///     tracks: ../data/pedestrians/eth_hotel.csv   # relative to the scenario file
///     frame_s: 0.4          # time between frames (the ETH/UCY releases: 0.4 s)
///     max_speed_mps: 3.0    # the loader's plausibility check (pedestrian_tracks.h)
///     transform: {x: 5.25, y: 12.31, theta: 0.0}  # scene → world: rotate by theta, then shift
///     start_s: 120.0        # optional: the recording's time at the run's t = 0
///     ids: all              # or a list of track ids
///     radius: 0.25          # every recorded person's disc, m
///
/// Recorded time: a frame f is at f · frame_s. Without start_s every run draws
/// its own start (draw_crowd_start_s), so the seeds of a campaign are
/// different moments of the same crowd.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "strata/core/geometry.h"
#include "strata/core/rng.h"
#include "strata/hybrid/person.h"
#include "strata/world/pedestrian_tracks.h"

namespace strata {

/// The scene → world transform: p_world = R(theta) · p_scene + (x, y).
struct CrowdTransform {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;  ///< rad, counter-clockwise
  Vec2 apply(const Vec2& scene) const;
};

struct CrowdSpec {
  PedestrianTracks tracks;  ///< loaded and validated (tracks.frame_s is the block's frame_s)
  CrowdTransform transform{};
  std::optional<double> start_s{};  ///< the file's start, recorded time
  std::vector<int> ids{};           ///< the replayed track ids; empty: all
  double radius_m = 0.25;
  std::string name_prefix;  ///< person names are <prefix>_<id> (the file's stem)

  /// The recording's first and last frame in recorded time, s.
  double first_s() const { return tracks.first_frame * tracks.frame_s; }
  double last_s() const { return tracks.last_frame * tracks.frame_s; }
  /// The replayed tracks (all, or those of `ids`), in id order.
  std::vector<const PedestrianTrack*> selected() const;
  /// The person name of track `id`.
  std::string person_name(int id) const;
};

/// The recorded time at the run's t = 0: the file's start_s, else drawn
/// uniformly in [first_s, last_s − horizon_s] from `rng`, so that the crowd
/// lasts the whole run (horizon_s: how long the run may last); over the whole
/// recording when it is shorter than the horizon.
double draw_crowd_start_s(const CrowdSpec& crowd, double horizon_s, Rng rng);

/// The persons of the replay that starts at recorded time start_s and lasts
/// horizon_s: every selected track present in [start_s, start_s + horizon_s],
/// with its recording in the run's time (t = f · frame_s − start_s) and the
/// world frame, model `recorded`.
std::vector<PersonParams> crowd_persons(const CrowdSpec& crowd, double start_s, double horizon_s);

}  // namespace strata
