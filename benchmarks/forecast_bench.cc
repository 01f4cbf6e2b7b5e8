// The one person forecast per person and tick (issue 19 target: <= 5 us), on
// the recorded zara01 windows (12 steps of 0.4 s) and at the control layer's
// rate (3 s of 0.1 s steps from noisy 0.1 s measurements); and the MPC's
// spatial query over a recorded crowd of 80.

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "strata/control/mpc_bench.h"
#include "strata/control/person_prediction.h"
#include "strata/core/rng.h"
#include "strata/world/pedestrian_tracks.h"

namespace strata {
namespace {

const PedestrianTracks& zara() {
  static const PedestrianTracks t =
      load_pedestrian_tracks(STRATA_SOURCE_DIR "/data/pedestrians/ucy_zara01.csv");
  return t;
}

// The observed 8 frames of every protocol window of zara01.
struct Windows {
  std::vector<std::vector<Vec2>> seen;
  std::vector<double> times;
  Windows() {
    for (int i = 0; i < 8; ++i) times.push_back(0.4 * i);
    for (const PedestrianTrack& t : zara().tracks) {
      for (std::size_t s = 0; s + 20 <= t.frames.size(); ++s) {
        if (t.frames[s + 19] - t.frames[s] != 19) continue;
        seen.emplace_back(t.positions.begin() + static_cast<std::ptrdiff_t>(s),
                          t.positions.begin() + static_cast<std::ptrdiff_t>(s + 8));
      }
    }
  }
};

void BM_PersonForecastProtocol(benchmark::State& state) {
  static const Windows w;
  const PersonForecaster forecaster;
  PersonForecast f;
  std::size_t i = 0;
  for (auto _ : state) {
    forecaster.forecast(w.seen[i], w.times, 12, 0.4, f);
    benchmark::DoNotOptimize(f.hypotheses.data());
    i = (i + 1) % w.seen.size();
  }
  state.SetLabel("one person, 6 hypotheses x 12 steps of 0.4 s");
}
BENCHMARK(BM_PersonForecastProtocol);

void BM_PersonForecastControlTick(benchmark::State& state) {
  // A person walking a gentle curve, measured every 0.1 s with 0.02 m noise.
  Rng rng(7);
  std::vector<std::vector<Vec2>> tracks;
  std::vector<double> times;
  for (int i = 0; i < 16; ++i) times.push_back(0.1 * i);
  for (int k = 0; k < 256; ++k) {
    std::vector<Vec2> p;
    const double heading = rng.uniform(-3.0, 3.0), turn = rng.uniform(-0.3, 0.3);
    Vec2 at(rng.uniform(0.0, 5.0), rng.uniform(0.0, 5.0));
    for (int i = 0; i < 16; ++i) {
      const double a = heading + turn * 0.1 * i;
      at += 0.1 * 1.2 * Vec2(std::cos(a), std::sin(a));
      p.push_back(at + Vec2(rng.normal(0.0, 0.02), rng.normal(0.0, 0.02)));
    }
    tracks.push_back(std::move(p));
  }
  const PersonForecaster forecaster;
  PersonForecast f;
  std::size_t i = 0;
  for (auto _ : state) {
    forecaster.forecast(tracks[i], times, 30, 0.1, f);
    benchmark::DoNotOptimize(f.hypotheses.data());
    i = (i + 1) % tracks.size();
  }
  state.SetLabel("one person, 6 hypotheses x 30 steps of 0.1 s");
}
BENCHMARK(BM_PersonForecastControlTick);

void BM_KeepReachableDiscs80(benchmark::State& state) {
  CrowdBenchSetup s;
  s.scenes = {&zara()};
  Rng rng(1);
  const std::vector<MpcProblem> problems = crowd_mpc_problems(s, 80, 64, rng);
  DiscGrid grid;
  std::vector<int> scratch;
  std::size_t i = 0;
  MpcProblem p;
  for (auto _ : state) {
    state.PauseTiming();
    p = problems[i];
    state.ResumeTiming();
    benchmark::DoNotOptimize(keep_reachable_discs(p, grid, scratch));
    i = (i + 1) % problems.size();
  }
  state.SetLabel("80 recorded persons, their hypotheses as discs");
}
BENCHMARK(BM_KeepReachableDiscs80);

}  // namespace
}  // namespace strata
