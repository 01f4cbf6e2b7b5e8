// What the replay page costs a kitchen run: the mission itself (with its
// samples and horizons recorded, as `strata run` keeps them) against writing
// its replay.html (report/replay_page.h). Counters: the page's bytes and the
// simulated seconds it covers.

#include <benchmark/benchmark.h>

#include <string>

#include "strata/executive/mission.h"
#include "strata/report/replay_page.h"
#include "strata/scenario/scenario.h"

namespace {

// Arg 1: samples, MPC horizons and forecasts recorded (`strata run`); arg 0:
// not (a campaign without --out), so the difference is what recording costs.
void BM_KitchenMission(benchmark::State& state) {
  const strata::Scenario sc = strata::builtin_kitchen();
  strata::MissionOptions options;
  options.record_samples = state.range(0) != 0;
  for (auto _ : state) {
    strata::MissionResult r = strata::run_mission(sc, options);
    benchmark::DoNotOptimize(r.samples.data());
  }
}
BENCHMARK(BM_KitchenMission)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_KitchenReplayPage(benchmark::State& state) {
  const strata::Scenario sc = strata::builtin_kitchen();
  const strata::MissionResult r = strata::run_mission(sc);
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string page = strata::replay_page_html(sc, r);
    bytes = page.size();
    benchmark::DoNotOptimize(page.data());
  }
  state.counters["page_bytes"] = static_cast<double>(bytes);
  state.counters["sim_s"] = r.summary.sim_time_s;
  state.counters["bytes_per_sim_s"] = static_cast<double>(bytes) / r.summary.sim_time_s;
}
BENCHMARK(BM_KitchenReplayPage)->Unit(benchmark::kMillisecond);

}  // namespace
