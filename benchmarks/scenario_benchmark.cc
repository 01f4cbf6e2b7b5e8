// Cost of loading and validating a scenario (parse, rasterise, distance field,
// flood fill, route checks) and of one world-simulator step, for the kitchen.

#include <benchmark/benchmark.h>

#include <string>

#include "strata/executive/simulator.h"
#include "strata/scenario/scenario.h"

namespace {

void BM_LoadAndValidateKitchen(benchmark::State& state) {
  const std::string text(strata::builtin_kitchen_yaml());
  for (auto _ : state) {
    strata::Scenario s = strata::load_scenario_text(text, "kitchen.yaml");
    benchmark::DoNotOptimize(s.grid.cells().data());
  }
}
BENCHMARK(BM_LoadAndValidateKitchen)->Unit(benchmark::kMicrosecond);

// One Δt of the world: the robot automaton's guards and flow, both persons.
void BM_WorldStepKitchen(benchmark::State& state) {
  const strata::Scenario s = strata::builtin_kitchen();
  strata::WorldSimulator sim(s, 1);
  for (auto _ : state) {
    sim.step(strata::RobotInput(0.3, 0.1));
    benchmark::DoNotOptimize(sim.robot_pose());
  }
}
BENCHMARK(BM_WorldStepKitchen)->Unit(benchmark::kNanosecond);

}  // namespace
