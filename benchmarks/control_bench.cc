// Side-by-side benchmarks of the control layer: the three MPC solvers on the
// same kitchen problems, and the k-d tree against the linear index.

#include <benchmark/benchmark.h>

#include <array>
#include <map>
#include <memory>
#include <vector>

#include "strata/control/experience_policy.h"
#include "strata/control/mpc_bench.h"
#include "strata/control/mpc_solver.h"
#include "strata/knowledge/knowledge_base.h"
#include "strata/planning/abstraction.h"
#include "strata/planning/value_iteration.h"
#include "strata/scenario/scenario.h"

namespace strata {
namespace {

// The kitchen, planned reference paths between its places, and 64 problems.
struct KitchenProblems {
  Scenario scenario = builtin_kitchen();
  MpcBenchSetup setup;
  std::vector<MpcProblem> problems;

  KitchenProblems() {
    const Abstraction abstraction(scenario.distance_field, scenario.robot,
                                  AbstractionParams::from(scenario.planning),
                                  lattice_seeds(scenario.robot_start, scenario.places));
    setup.map = &scenario.distance_field;
    setup.robot = scenario.robot;
    setup.control = scenario.control;
    setup.knowledge = scenario.knowledge_base;
    for (const TaskSpec& t : scenario.tasks) {
      const PlaceSpec* from = scenario.find_place(t.from);
      const PlaceSpec* to = scenario.find_place(t.to);
      const std::vector<StateId> goals =
          abstraction.states_near(to->approach.position(), scenario.planning.goal_radius_m);
      if (goals.empty()) continue;
      const TransitionSystem system = abstraction.system()
                                          .with_start(abstraction.nearest_state(from->approach))
                                          .with_goals(goals);
      PlanningProblem problem;
      problem.system = &system;
      problem.max_steps = scenario.planning.max_steps;
      const ValueIterationResult vi = value_iteration(problem, scenario.planning.gamma);
      const GroundedPlan plan = ground_greedy_plan(abstraction, problem, vi.q, from->approach);
      if (plan.reached_goal && !plan.actions.empty()) {
        setup.paths.push_back(reference_trajectory(abstraction, from->approach, plan.actions));
      }
    }
    Rng rng(42);
    problems = random_mpc_problems(setup, 64, rng);
  }
};

const KitchenProblems& kitchen() {
  static const KitchenProblems k;  // built once: planning the paths takes a while
  return k;
}

void BM_MpcSolve(benchmark::State& state, const char* solver_name) {
  const KitchenProblems& k = kitchen();
  ControlConfig cfg = k.setup.control;
  const auto solver = make_mpc_solver(solver_name, cfg);
  std::unique_ptr<MpcWorkspace> ws;
  MpcResult r;
  std::size_t i = 0;
  int feasible = 0, solves = 0;
  for (auto _ : state) {
    solver->solve_into(k.problems[i], {}, ws, r);
    benchmark::DoNotOptimize(r.cost);
    feasible += r.ok();
    ++solves;
    i = (i + 1) % k.problems.size();
  }
  state.counters["feasible_rate"] = solves ? static_cast<double>(feasible) / solves : 0.0;
}
BENCHMARK_CAPTURE(BM_MpcSolve, native, "native")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_MpcSolve, mppi, "mppi")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_MpcSolve, ipopt, "ipopt")->Unit(benchmark::kMicrosecond)->Iterations(64);

// Exact re-simulation of an input sequence: the cost of a knowledge-base hit test.
void BM_Evaluate(benchmark::State& state) {
  const KitchenProblems& k = kitchen();
  std::vector<RobotInput> u = braking_fallback(k.problems[0]);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(evaluate(k.problems[i], u, {}, {}).cost);
    i = (i + 1) % k.problems.size();
  }
}
BENCHMARK(BM_Evaluate);

void BM_KbLookup(benchmark::State& state, const char* index) {
  const KitchenProblems& k = kitchen();
  KnowledgeConfig cfg = k.setup.knowledge;
  cfg.index = index;
  cfg.capacity = static_cast<int>(state.range(0));
  KnowledgeBase kb(cfg);
  Rng rng(7);
  const std::vector<RobotInput> none;
  while (static_cast<int>(kb.size()) < cfg.capacity) {
    const int chunk = std::min(5000, cfg.capacity - static_cast<int>(kb.size()));
    for (const MpcProblem& p : random_mpc_problems(k.setup, chunk, rng)) {
      kb.insert(situation_of(p, none, 0.0));
    }
  }
  std::vector<SituationKey> queries;
  for (const MpcProblem& p : random_mpc_problems(k.setup, 512, rng)) {
    queries.push_back(kb.key_of(situation_of(p, none, 0.0)));
  }
  std::array<Neighbor, 1> nn{};
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kb.lookup(queries[i], cfg.max_distance, nn));
    i = (i + 1) % queries.size();
  }
}
BENCHMARK_CAPTURE(BM_KbLookup, kdtree, "kdtree")->Arg(1000)->Arg(10000)->Arg(100000);
BENCHMARK_CAPTURE(BM_KbLookup, linear, "linear")->Arg(1000)->Arg(10000)->Arg(100000);

// The figure `strata bench mpc` reports as kb.lookup_us: a stored situation
// seen again with measurement noise (make_kb_lookup_fixture), queries in turn,
// in a base of 1000/10000/100000 situations. The base is built once per size
// (Google Benchmark calls this function several times while it calibrates).
void BM_KbLookupRevisit(benchmark::State& state) {
  static std::map<std::int64_t, KbLookupFixture> fixtures;
  auto it = fixtures.find(state.range(0));
  if (it == fixtures.end()) {
    Rng rng(11);
    it = fixtures
             .emplace(state.range(0),
                      make_kb_lookup_fixture(kitchen().setup, static_cast<int>(state.range(0)),
                                             2000, rng))
             .first;
  }
  const KbLookupFixture& f = it->second;
  const double radius = f.kb->config().max_distance;
  std::array<Neighbor, 1> nn{};
  std::size_t i = 0, found = 0, lookups = 0;
  for (auto _ : state) {
    found += f.kb->lookup(f.revisit[i], radius, nn);
    benchmark::DoNotOptimize(nn[0].id);
    ++lookups;
    i = (i + 1) % f.revisit.size();
  }
  state.counters["found_rate"] = lookups ? static_cast<double>(found) / lookups : 0.0;
}
BENCHMARK(BM_KbLookupRevisit)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);

void BM_KbInsert(benchmark::State& state) {
  const KitchenProblems& k = kitchen();
  KnowledgeConfig cfg = k.setup.knowledge;
  cfg.capacity = 20000;
  KnowledgeBase kb(cfg);
  Rng rng(9);
  const std::vector<RobotInput> none;
  std::vector<Situation> pool;
  for (const MpcProblem& p : random_mpc_problems(k.setup, 4096, rng)) {
    pool.push_back(situation_of(p, none, 0.0));
  }
  std::size_t i = 0;
  for (auto _ : state) {
    kb.insert(pool[i]);
    i = (i + 1) % pool.size();
  }
}
BENCHMARK(BM_KbInsert);

}  // namespace
}  // namespace strata
