// Issue 19: recorded pedestrians replayed at the control step, as the sensor
// and the person tracker see them. The recording has a frame every 0.4 s;
// between frames the replay is a C1 spline (hybrid/recorded_path.h). Straight
// lines between frames would make the walk's velocity jump at every frame: at
// 0.1 s ticks a jump of Δv is an acceleration of Δv / 0.1 s, which no walker
// has, and the tracker's estimate follows the jumps.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <vector>

#include "strata/control/person_prediction.h"
#include "strata/hybrid/recorded_path.h"
#include "strata/world/pedestrian_tracks.h"

namespace strata {
namespace {

struct Accelerations {
  std::vector<double> walk;     // |p_{k+1} − 2 p_k + p_{k−1}| / Δt², the sampled walk's
  std::vector<double> tracker;  // |v̂_{k+1} − v̂_k| / Δt, the tracker's estimate's
};

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

// Samples every track at 0.1 s through `at` and feeds the samples to a
// person tracker, as the simulator and person_tracker do.
template <class PositionAt>
Accelerations replay(const PedestrianTracks& tracks, PositionAt at) {
  constexpr double kDt = 0.1;
  Accelerations a;
  for (const PedestrianTrack& t : tracks.tracks) {
    if (t.frames.size() < 10) continue;
    PersonTracker tracker(PredictionConfig{}, 0.02, 0.25);
    std::vector<Vec2> p;
    Vec2 last_v = Vec2::Zero();
    const double t0 = t.first_frame() * tracks.frame_s, t1 = t.last_frame() * tracks.frame_s;
    for (int k = 0; t0 + k * kDt <= t1; ++k) {
      p.push_back(at(t, t0 + k * kDt));
      tracker.update(p.back(), kDt);
      // After a second, once the filter has settled on the walk.
      if (k > 10) a.tracker.push_back((tracker.velocity() - last_v).norm() / kDt);
      last_v = tracker.velocity();
    }
    for (std::size_t k = 1; k + 1 < p.size(); ++k) {
      a.walk.push_back((p[k + 1] - 2.0 * p[k] + p[k - 1]).norm() / (kDt * kDt));
    }
  }
  return a;
}

TEST(RecordedTracking, TheSplineReplaysWalkerLikeAccelerationsStraightLinesDoNot) {
  const std::filesystem::path file =
      std::filesystem::path(STRATA_SOURCE_DIR) / "data/pedestrians/eth_hotel.csv";
  const PedestrianTracks tracks = load_pedestrian_tracks(file.string());
  const Accelerations spline = replay(tracks, [&](const PedestrianTrack& t, double s) {
    RecordedPath path;
    for (std::size_t k = 0; k < t.frames.size(); ++k) {
      path.times_s.push_back(t.frames[k] * tracks.frame_s);
      path.positions.push_back(t.positions[k]);
    }
    return path.position_at(s);
  });
  const Accelerations linear = replay(tracks, [&](const PedestrianTrack& t, double s) {
    Vec2 p = Vec2::Zero();
    const double frame =
        std::clamp(s / tracks.frame_s, 1.0 * t.first_frame(), 1.0 * t.last_frame());
    track_position_at(t, frame, p, t.last_frame() - t.first_frame());
    return p;
  });
  ASSERT_GT(spline.walk.size(), 10000u);
  // The sampled walk: the spline's largest accelerations are less than
  // half the kinks' of straight lines.
  EXPECT_LT(quantile(spline.walk, 1.0), 0.6 * quantile(linear.walk, 1.0));
  EXPECT_LT(quantile(spline.walk, 0.99), 0.7 * quantile(linear.walk, 0.99));
  // The tracker's velocity estimate changes less abruptly with it.
  EXPECT_LT(quantile(spline.tracker, 1.0), 0.8 * quantile(linear.tracker, 1.0));
  // And it stays near what people do: a walker regains its 1.3 m/s within
  // the relaxation time τ = 0.54 s (Moussaïd et al. 2009), about 2.4 m/s²;
  // the recordings' jitter (positions of 0.01 m) adds to that.
  EXPECT_LT(quantile(spline.walk, 0.99), 4.0);
}

}  // namespace
}  // namespace strata
