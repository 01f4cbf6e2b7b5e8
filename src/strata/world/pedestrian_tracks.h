#pragma once
/// @file
/// Recorded pedestrian tracks (the ETH and UCY scenes of the trajectory-
/// prediction literature, data/pedestrians/README.md), loaded and validated.
///
/// The file is CSV with a header naming at least the columns `frame`, `id`,
/// `x_m`, `y_m` (any order; further columns are ignored): one row per person
/// per frame, frames `frame_s` apart (0.4 s in the ETH/UCY releases), positions
/// in metres in the scene's own world frame. Rows come in frame order (a frame
/// never decreases from one row to the next); a person appears at most once in
/// a frame; a person may be missing in some frames (a gap) and is present from
/// its first to its last frame. Blank lines and lines starting with `#` are
/// comments.
///
/// Validation (InputError, `file:line: field: what is wrong`): a missing
/// column, a row with too few fields, a frame or id that is not an integer, a
/// position that is not a finite number, a repeated (frame, id), a frame lower
/// than the row before, and a person moving faster than `max_speed_mps` between
/// two of its frames (a person walks at 1.3 m/s and runs at 3 m/s or more, so
/// a faster step is a tracking or conversion error, not a pedestrian).

#include <istream>
#include <string>
#include <vector>

#include "strata/core/geometry.h"

namespace strata {

struct TrackFileOptions {
  double frame_s = 0.4;        ///< time between consecutive frames, s
  double max_speed_mps = 3.0;  ///< fastest plausible step of a pedestrian, m/s
};

/// One person's positions, frames strictly increasing.
struct PedestrianTrack {
  int id = 0;
  std::vector<int> frames;
  std::vector<Vec2> positions;  ///< same length as frames

  int first_frame() const { return frames.front(); }
  int last_frame() const { return frames.back(); }
};

struct PedestrianTracks {
  std::string source;  ///< the file name as given
  double frame_s = 0.4;
  int rows = 0;
  int frames = 0;                       ///< distinct frames with at least one person
  int first_frame = 0;                  ///< lowest frame in the file (0 when empty)
  int last_frame = -1;                  ///< highest frame in the file
  std::vector<PedestrianTrack> tracks;  ///< ordered by id

  /// Index of the track of person `id` in `tracks`, −1 when absent.
  int index_of(int id) const;
};

/// Parses and validates tracks from `in`; `source` names the input in errors.
/// Throws InputError.
PedestrianTracks parse_pedestrian_tracks(std::istream& in, const std::string& source,
                                         const TrackFileOptions& options = {});
/// Loads `path`. Throws InputError (also when the file cannot be read).
PedestrianTracks load_pedestrian_tracks(const std::string& path,
                                        const TrackFileOptions& options = {});

/// Position of `track` at (fractional) frame `frame`, interpolated linearly
/// between its two neighbouring frames; false when `frame` is outside the
/// track or falls in a gap wider than `max_gap` frames.
bool track_position_at(const PedestrianTrack& track, double frame, Vec2& out, int max_gap = 1);

}  // namespace strata
