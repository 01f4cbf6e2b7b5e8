// Planning layer speed (issue 3): TD updates per second and value iteration
// on the kitchen Σ, abstraction builds for the kitchen and a real ROS map.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "strata/core/rng.h"
#include "strata/planning/abstraction.h"
#include "strata/planning/person_penalty.h"
#include "strata/planning/planner.h"
#include "strata/planning/value_iteration.h"
#include "strata/scenario/scenario.h"
#include "strata/world/ros_map.h"

namespace strata {
namespace {

struct Kitchen {
  Scenario scenario = builtin_kitchen();
  Abstraction abstraction{scenario.distance_field, scenario.robot,
                          AbstractionParams::from(scenario.planning),
                          lattice_seeds(scenario.robot_start, scenario.places)};
  TransitionSystem system;

  Kitchen() {
    const Place* from = scenario.find_place("kitchenette");
    const Place* to = scenario.find_place("table");
    system = abstraction.system()
                 .with_start(abstraction.nearest_state(from->approach))
                 .with_goals(abstraction.states_near(to->approach.position(),
                                                     scenario.planning.goal_radius_m));
  }
};

const Kitchen& kitchen() {
  static const Kitchen k;  // built once: the benchmarks measure the learners, not the setup
  return k;
}

// One solve = 20 episodes from a zero Q (long, exploring episodes) or 1000
// episodes from the static solution (short ones); the counter is Q updates
// (environment steps) per second.
void BM_TdUpdatesKitchen(benchmark::State& state, const char* learner, double lambda,
                         bool static_init) {
  const Kitchen& k = kitchen();
  // The scenario's horizons: learning episodes run up to episode_max_steps,
  // the greedy plan computed at the end of a solve up to max_steps.
  PlanningProblem problem{.system = &k.system,
                          .max_steps = k.scenario.planning.max_steps,
                          .episode_max_steps = k.scenario.planning.episode_max_steps};
  if (static_init) problem.initial_q = value_iteration(problem, 0.99).q;
  const auto planner = make_planner(learner, {.alpha = 0.1, .epsilon = 0.1, .lambda = lambda});
  const PlanningBudget budget{.max_episodes = static_init ? 1000 : 20,
                              .track_greedy_return = false,
                              .evaluate_final_return = false,
                              .keep_better_initial = false};
  Rng rng(1);
  std::int64_t updates = 0;
  for (auto _ : state) {
    const PlanResult r = planner->solve(problem, budget, rng);
    updates += r.updates;
    benchmark::DoNotOptimize(r.q.data());
  }
  state.SetItemsProcessed(updates);
  state.counters["states"] = k.system.num_states();
  state.counters["updates_per_solve"] =
      static_cast<double>(updates) / static_cast<double>(state.iterations());
}
BENCHMARK_CAPTURE(BM_TdUpdatesKitchen, sarsa_zero, "sarsa", 0.0, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TdUpdatesKitchen, sarsa_static, "sarsa", 0.0, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TdUpdatesKitchen, q_learning_zero, "q-learning", 0.0, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TdUpdatesKitchen, expected_sarsa_zero, "expected-sarsa", 0.0, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TdUpdatesKitchen, sarsa_lambda_0_9_zero, "sarsa", 0.9, false)
    ->Unit(benchmark::kMillisecond);

void BM_ValueIterationKitchen(benchmark::State& state) {
  const Kitchen& k = kitchen();
  const PlanningProblem problem{.system = &k.system, .max_steps = 300};
  int sweeps = 0;
  for (auto _ : state) {
    const ValueIterationResult vi = value_iteration(problem, 0.99);
    sweeps = vi.iterations;
    benchmark::DoNotOptimize(vi.values.data());
  }
  state.counters["states"] = k.system.num_states();
  state.counters["sweeps"] = sweeps;
}
BENCHMARK(BM_ValueIterationKitchen)->Unit(benchmark::kMicrosecond);

void BM_ValueIterationSweepsKitchen(benchmark::State& state) {
  const Kitchen& k = kitchen();
  const PlanningProblem problem{.system = &k.system, .max_steps = 300};
  int sweeps = 0;
  for (auto _ : state) {
    const ValueIterationResult vi = value_iteration_by_sweeps(problem, 0.99);
    sweeps = vi.iterations;
    benchmark::DoNotOptimize(vi.values.data());
  }
  state.counters["sweeps"] = sweeps;
}
BENCHMARK(BM_ValueIterationSweepsKitchen)->Unit(benchmark::kMicrosecond);

// The reference optimum over the time-expanded Σ (300 steps): without persons
// (the shortest path's return), with persons' penalties on the static plan's
// states for 30 steps (the induction over the states within reach), and with
// those penalties the induction over every (step, state), for comparison.
void BM_TimeExpandedOptimumKitchen(benchmark::State& state, int mode) {
  const Kitchen& k = kitchen();
  PlanningProblem problem{.system = &k.system, .max_steps = 300};
  StepPenalties pen(30, k.system.num_states());
  if (mode >= 1) {
    std::vector<ActionId> plan;
    std::vector<StateId> path;
    greedy_path(problem, value_iteration(problem, 1.0).q, &plan, &path);
    for (std::size_t i = 1; i < path.size() && i < 30; ++i) {
      pen.add(static_cast<int>(i), path[i], 10.0);
    }
    problem.penalties = &pen;
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(mode == 2 ? optimal_expected_return_by_induction(problem)
                                       : optimal_expected_return(problem));
  }
}
BENCHMARK_CAPTURE(BM_TimeExpandedOptimumKitchen, no_persons, 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TimeExpandedOptimumKitchen, persons, 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TimeExpandedOptimumKitchen, full_induction, 2)->Unit(benchmark::kMillisecond);

// The persons' penalties of one replan on the kitchen's Σ: the scenario's
// persons walking their routes and `ways` persons standing on their ways, over
// the planning horizon (person_forecast_s in steps of T).
void BM_PersonPenaltiesKitchen(benchmark::State& state) {
  const Kitchen& k = kitchen();
  const PlanningConfig& pc = k.scenario.planning;
  const double step = k.abstraction.params().primitive_time_s;
  const int steps = static_cast<int>(std::ceil(pc.person_forecast_s / step));
  std::vector<RouteForecast> forecasts;
  for (const PersonSpec& p : k.scenario.persons) {
    forecasts.push_back(forecast_route(p.route, p.loop, 0.5 * (p.speed_min_m_s + p.speed_max_m_s),
                                       0.5 * (p.dwell_min_s + p.dwell_max_s), p.radius_m, step,
                                       steps));
  }
  const int ways = static_cast<int>(state.range(0));
  for (int i = 0; i < ways; ++i) {
    // Spread over the kitchen's floor (about 5 m x 6 m).
    const Vec2 at(0.5 + 4.0 * (i % 5) / 5.0, 0.5 + 5.0 * (i / 5 % 5) / 5.0);
    forecasts.push_back({.positions = std::vector<Vec2>(static_cast<std::size_t>(steps) + 1, at),
                         .step_s = step,
                         .radius_m = 0.25});
  }
  for (auto _ : state) {
    const StepPenalties pen =
        person_penalties(k.abstraction, forecasts, pc.person_penalty, pc.person_margin_m);
    benchmark::DoNotOptimize(pen.row(0));
  }
  state.counters["states"] = k.abstraction.system().num_states();
  state.counters["forecasts"] = static_cast<double>(forecasts.size());
  state.counters["steps"] = steps;
}
BENCHMARK(BM_PersonPenaltiesKitchen)->Arg(0)->Arg(20)->Unit(benchmark::kMicrosecond);

void BM_AbstractionBuildKitchen(benchmark::State& state) {
  const Kitchen& k = kitchen();
  const AbstractionParams params = AbstractionParams::from(k.scenario.planning);
  for (auto _ : state) {
    const Abstraction ab(k.scenario.distance_field, k.scenario.robot, params,
                         lattice_seeds(k.scenario.robot_start, k.scenario.places));
    benchmark::DoNotOptimize(ab.system().num_transitions());
  }
  state.counters["states"] = k.system.num_states();
  state.counters["transitions"] = static_cast<double>(k.system.num_transitions());
}
BENCHMARK(BM_AbstractionBuildKitchen)->Unit(benchmark::kMillisecond);

std::string shared_dir() {
  if (const char* env = std::getenv("STRATA_SHARED_DIR"); env && *env) return env;
  return STRATA_SHARED_DIR;
}

// ROS depot map at 0.25 m cells x 16 headings (T = 1 s, u1 = 0.25 m/s: one
// cell; u2 turns one bin).
void BM_AbstractionBuildDepot(benchmark::State& state) {
  const std::string path = shared_dir() + "/maps/depot.yaml";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("depot map not found at " + path + " (set STRATA_SHARED_DIR)").c_str());
    return;
  }
  const RosMap map = load_ros_map(path);
  const DistanceField field(map.grid);
  RobotParams robot;
  const AbstractionParams params{.cell_size_m = 0.25,
                                 .heading_bins = 16,
                                 .primitive_time_s = 1.0,
                                 .speed_factor_m_s = 0.25,
                                 .turn_rate_factor_rad_s = std::numbers::pi / 2};
  std::size_t states = 0, transitions = 0;
  for (auto _ : state) {
    const Abstraction ab(field, robot, params);
    states = static_cast<std::size_t>(ab.system().num_states());
    transitions = ab.system().num_transitions();
    benchmark::DoNotOptimize(transitions);
  }
  state.counters["states"] = static_cast<double>(states);
  state.counters["transitions"] = static_cast<double>(transitions);
}
BENCHMARK(BM_AbstractionBuildDepot)->Unit(benchmark::kMillisecond);

// What `strata plan ... --persons none --episodes 0` does after loading: the
// lattice Σ from the seeds, the goal set, the static solution and the greedy
// plan grounded in the continuous dynamics.
struct LegTiming {
  int states = 0;
  std::size_t plan_actions = 0;
  bool reached = false;
};
LegTiming plan_leg(const DistanceField& field, const RobotParams& robot, const PlanningConfig& cfg,
                   std::span<const Pose2> seeds, const Pose2& from, const Pose2& to) {
  const Abstraction ab(field, robot, AbstractionParams::from(cfg), seeds);
  std::vector<StateId> goals = ab.states_near(to.position(), cfg.goal_radius_m);
  const TransitionSystem ts = ab.system().with_start(ab.nearest_state(from)).with_goals(goals);
  const PlanningProblem problem{.system = &ts, .max_steps = cfg.max_steps};
  const ValueIterationResult vi = value_iteration(problem, cfg.gamma);
  const GroundedPlan g = ground_greedy_plan(ab, problem, vi.q, from);
  // The reference optimum `strata plan` reports.
  benchmark::DoNotOptimize(optimal_expected_return(problem));
  return {ts.num_states(), g.actions.size(), g.reached_goal};
}

// The 30 m x 50 m warehouse at 0.03 m (benchmarks/data/warehouse_30x50.yaml),
// dock → far corner; the scenario load (map rasterised, distance field) is
// part of each iteration, as in `strata plan`.
void BM_PlanLegWarehouse50m(benchmark::State& state) {
  const std::string path = std::string(STRATA_SOURCE_DIR) + "/benchmarks/data/warehouse_30x50.yaml";
  LegTiming t;
  for (auto _ : state) {
    const Scenario sc = load_scenario_file(path);
    t = plan_leg(sc.distance_field, sc.robot, sc.planning, lattice_seeds(sc.robot_start, sc.places),
                 sc.find_place("dock")->approach, sc.find_place("far_corner")->approach);
    benchmark::DoNotOptimize(t.plan_actions);
  }
  if (!t.reached) state.SkipWithError("the warehouse leg did not reach its goal");
  state.counters["states"] = t.states;
  state.counters["plan_actions"] = static_cast<double>(t.plan_actions);
}
BENCHMARK(BM_PlanLegWarehouse50m)->Unit(benchmark::kMillisecond);

// The warehouse's lattice alone (the map loaded once).
void BM_LatticeBuildWarehouse50m(benchmark::State& state) {
  static const Scenario sc =
      load_scenario_file(std::string(STRATA_SOURCE_DIR) + "/benchmarks/data/warehouse_30x50.yaml");
  const AbstractionParams params = AbstractionParams::from(sc.planning);
  const std::vector<Pose2> seeds = lattice_seeds(sc.robot_start, sc.places);
  int states = 0;
  for (auto _ : state) {
    const Abstraction ab(sc.distance_field, sc.robot, params, seeds);
    states = ab.system().num_states();
    benchmark::DoNotOptimize(states);
  }
  state.counters["states"] = states;
}
BENCHMARK(BM_LatticeBuildWarehouse50m)->Unit(benchmark::kMillisecond);

// The depot ROS map (scenarios/depot.yaml if the repository holds it, else
// the shared maps folder), between its two free poses farthest apart in scan
// order with 0.6 m clearance, the map's load included.
void BM_PlanLegDepot(benchmark::State& state) {
  std::string path = std::string(STRATA_SOURCE_DIR) + "/scenarios/maps/depot.yaml";
  if (!std::filesystem::exists(path)) path = shared_dir() + "/maps/depot.yaml";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("depot map not found at " + path + " (set STRATA_SHARED_DIR)").c_str());
    return;
  }
  const PlanningConfig cfg;
  RobotParams robot;
  robot.radius_m = 0.3;
  LegTiming t;
  for (auto _ : state) {
    const RosMap map = load_ros_map(path);
    const DistanceField field(map.grid);
    std::optional<Pose2> first, last;
    for (int iy = 0; iy < map.grid.height(); iy += 4) {
      for (int ix = 0; ix < map.grid.width(); ix += 4) {
        const Vec2 p = map.grid.cell_center(ix, iy);
        if (field.clearance(p, robot.radius_m) < 0.6) continue;
        if (!first) first = Pose2{p.x(), p.y(), 0.0};
        last = Pose2{p.x(), p.y(), 0.0};
      }
    }
    if (!first) {
      state.SkipWithError("no free pose on the depot map");
      return;
    }
    const Pose2 seeds[] = {*first, *last};
    t = plan_leg(field, robot, cfg, seeds, *first, *last);
    benchmark::DoNotOptimize(t.plan_actions);
  }
  state.counters["states"] = t.states;
  state.counters["plan_actions"] = static_cast<double>(t.plan_actions);
  state.counters["reached_goal"] = t.reached ? 1 : 0;
}
BENCHMARK(BM_PlanLegDepot)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace strata
