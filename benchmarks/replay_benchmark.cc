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

void BM_KitchenMission(benchmark::State& state) {
  const strata::Scenario sc = strata::builtin_kitchen();
  for (auto _ : state) {
    strata::MissionResult r = strata::run_mission(sc);
    benchmark::DoNotOptimize(r.samples.data());
  }
}
BENCHMARK(BM_KitchenMission)->Unit(benchmark::kMillisecond);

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
