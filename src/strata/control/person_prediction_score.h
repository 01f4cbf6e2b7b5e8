#pragma once
/// @file
/// Forecasts scored on recorded people with the trajectory-prediction
/// literature's protocol (Social GAN, Gupta et al. 2018; Schöller et al. 2020):
/// windows of `obs` observed and `pred` predicted frames (8 + 12 at 0.4 s:
/// 3.2 s + 4.8 s), one window per person and start frame for every person
/// present in all obs + pred frames, stride one frame. The forecaster sees only
/// the window's observed frames of that person. ADE is the mean displacement
/// over the predicted frames, FDE the displacement at the last one; both are
/// averaged over windows. minADE_K / minFDE_K take the best of the forecast's
/// (at most K) hypotheses, each minimum on its own, as the literature does.
///
/// The map of dynamics of the flow hypothesis is learned online, without
/// peeking: a window starting at frame s is forecast with the map of every
/// track step that ended before frame s (all persons, the window's own
/// person's earlier walk included). The uncertainty radii are calibrated
/// online the same way: from the windows whose last frame is before s.

#include <cstdint>
#include <string>
#include <vector>

#include "strata/control/flow_map.h"
#include "strata/control/person_prediction.h"
#include "strata/world/pedestrian_tracks.h"

namespace strata {

struct ForecastProtocol {
  int obs = 8;
  int pred = 12;
  /// Only windows whose first frame lies in [first_frame, last_frame]
  /// (tuning on part of a scene); the defaults take every window.
  int first_frame = 0;
  int last_frame = 1 << 30;
  /// Gaussian noise (std-dev, m) on the observed frames only, drawn from
  /// noise_seed: a tracker's measurements of synthetic persons, whose true
  /// future is scored (0: the recording as it is).
  double observation_noise_m = 0.0;
  std::uint64_t noise_seed = 1;
  /// Learn the map of dynamics online and forecast with it (the flow hypothesis).
  bool flow_map = true;
  double flow_cell_m = 1.0;  ///< FlowMap::kDefaultCellM
};

struct DisplacementError {
  double ade_m = 0.0;
  double fde_m = 0.0;
};

/// The most likely hypothesis' uncertainty radius at one horizon.
struct CalibrationPoint {
  double horizon_s = 0.0;
  double coverage = 0.0;  ///< share of true positions inside the radius
  double radius_m = 0.0;  ///< mean radius
};

struct ForecastScore {
  std::string file;
  int windows = 0;
  DisplacementError cv;           ///< constant velocity, last displacement
  DisplacementError most_likely;  ///< the forecast's first hypothesis
  DisplacementError best_of_k;    ///< min over its hypotheses
  DisplacementError flow;         ///< the flow hypothesis alone (whether among the K or not)
  bool has_flow = false;
  /// At 1.2, 2.4 and 4.8 s (those within the predicted frames).
  std::vector<CalibrationPoint> calibration;
  int k = 0;                   ///< the forecaster's max_hypotheses
  double us_per_person = 0.0;  ///< thread CPU time of one forecast (mean of a timed pass)
};

/// Scores `forecaster` on every window of `tracks` (its own flow map and
/// calibration replaced by the online ones). Throws InputError when obs < 2
/// or pred < 1. `learned`, when given, receives the map of the whole recording.
ForecastScore score_forecasts(const PedestrianTracks& tracks, const ForecastProtocol& protocol,
                              const PersonForecaster& forecaster, FlowMap* learned = nullptr);

/// The window-weighted total of several scenes (file left empty).
ForecastScore total_score(std::span<const ForecastScore> scenes);

}  // namespace strata
