// `strata bench mpc`: every MPC solver on the same random kitchen problems,
// and the knowledge base's lookup times and mission replay.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "strata/cli/commands.h"
#include "strata/control/mpc_bench.h"
#include "strata/control/mpc_solver.h"
#include "strata/core/error.h"
#include "strata/executive/mission.h"
#include "strata/knowledge/experience_store.h"
#include "strata/knowledge/knowledge_store.h"
#include "strata/planning/abstraction.h"
#include "strata/planning/value_iteration.h"
#include "strata/scenario/scenario.h"
#include "strata/world/pedestrian_tracks.h"

namespace strata::cli {
namespace {

// The defaults of --tracks and --suite, relative to the source tree's root.
constexpr std::string_view kBenchDefaultTracks[] = {"data/pedestrians/eth_hotel.csv",
                                                    "data/pedestrians/ucy_zara01.csv"};
constexpr std::string_view kBenchDefaultSuite = "scenarios";

struct BenchMpcArgs {
  int problems = 200;
  std::uint64_t seed = 1;
  bool json = false;
  std::string scenario = "kitchen";
  std::vector<std::string> solvers;
  std::string kb_store;
  double hypothesis_min_weight = CrowdBenchSetup{}.hypothesis_min_weight;
  std::vector<int> persons;  ///< crowd sizes of the recorded-crowd problems (none: not run)
  std::vector<std::string> tracks{std::string(kBenchDefaultTracks[0]),
                                  std::string(kBenchDefaultTracks[1])};
  /// Folder of the suite's scenario files (the KB missions), or one file.
  std::string suite{kBenchDefaultSuite};
  int missions = 3;  ///< the first `missions` seeds of every suite scenario
};

// Where the shipped data lives, in this order: the installed tree (the
// install rules put data/ and scenarios/ under <prefix>/share/strata, found
// from the executable's own path, so an installed binary works from any
// folder), then the source tree this binary was built from (a build tree's
// binary has no share/ next to it).
std::vector<std::filesystem::path> bench_data_roots() {
  std::vector<std::filesystem::path> roots;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) roots.push_back((exe.parent_path() / STRATA_DATA_FROM_BINDIR).lexically_normal());
  roots.emplace_back(STRATA_BUILD_SOURCE_DIR);
  return roots;
}

// A default data path (relative to the source tree's root) as the working
// folder has it, else from the installed or the source tree; fails naming
// the file, where it looked, and the flag that passes another.
std::string resolve_bench_data(const std::string& path, std::string_view default_path,
                               const std::string& flag, bool folder) {
  std::error_code ec;
  const auto usable = [&](const std::filesystem::path& p) {
    return folder ? std::filesystem::exists(p, ec) : std::filesystem::is_regular_file(p, ec);
  };
  // A path the user gave is theirs: its loader says what is wrong with it.
  if (path != default_path || usable(path)) return path;
  std::string tried = path;
  for (const std::filesystem::path& root : bench_data_roots()) {
    const std::filesystem::path p = root / path;
    if (usable(p)) return p.string();
    tried += ", " + p.string();
  }
  throw InputError({path, 0, 0}, flag,
                   "not found (looked for " + tried + "): pass the " +
                       (folder ? "folder of scenario files (or one file)"
                               : "recorded tracks (CSV frame,id,x_m,y_m)") +
                       " with " + flag);
}

// The knowledge base in closed loop: every scenario of the suite, seeds
// 1..n, run as missions with the knowledge base and without it.
struct SuiteKbStats {
  std::string scenario;
  int missions = 0;
  std::int64_t solves_kb = 0, solves_plain = 0;
  std::int64_t hits = 0;
  double iterations_kb = 0.0, iterations_plain = 0.0;  // sums, then means
  double control_us_kb = 0.0, control_us_plain = 0.0;  // sums of the MPC solve times
  int success_kb = 0, success_plain = 0;
};

std::vector<SuiteKbStats> run_suite_kb(const std::string& folder, int missions) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  if (std::filesystem::is_regular_file(folder, ec)) {
    files.emplace_back(folder);  // one scenario file
  } else {
    for (const auto& e : std::filesystem::directory_iterator(folder, ec)) {
      if (e.path().extension() == ".yaml") files.push_back(e.path());
    }
  }
  if (ec || files.empty()) {
    throw InputError({}, "--suite", "no scenario files (*.yaml) in '" + folder + "'");
  }
  std::sort(files.begin(), files.end());
  std::vector<SuiteKbStats> out;
  for (const auto& f : files) {
    Scenario sc = load_scenario_file(f.string());
    SuiteKbStats st;
    st.scenario = sc.name;
    for (int seed = 1; seed <= missions; ++seed) {
      for (const bool kb : {true, false}) {
        sc.knowledge_base.enabled = kb;
        MissionOptions opt;
        opt.seed = static_cast<std::uint64_t>(seed);
        opt.record_samples = false;
        const MissionResult r = run_mission(sc, opt);
        for (const MpcSolveRecord& m : r.trace.mpc) {
          (kb ? st.iterations_kb : st.iterations_plain) += m.iterations;
          (kb ? st.control_us_kb : st.control_us_plain) += m.solve_time_us;
          (kb ? st.solves_kb : st.solves_plain) += 1;
          if (kb && m.kb == "hit") ++st.hits;
        }
        (kb ? st.success_kb : st.success_plain) += r.summary.success;
      }
      ++st.missions;
    }
    out.push_back(st);
  }
  return out;
}

nlohmann::json stats_json(const SolverBenchStats& s) {
  return {{"median_us", s.median_us},
          {"p99_us", s.p99_us},
          {"median_wall_us", s.median_wall_us},
          {"p99_wall_us", s.p99_wall_us},
          {"feasible_rate", s.feasible_rate},
          {"violations", s.violations},
          {"self_check_violations", s.self_check_violations},
          {"fallback_contacts", s.fallback_contacts},
          {"rate_violations", s.rate_violations},
          {"cost_gap_median", s.cost_gap_median},
          {"cost_gap_p95", s.cost_gap_p95},
          {"within_1pct_rate", s.within_1pct_rate},
          {"both_solved", s.both_solved},
          {"mean_iterations", s.mean_iterations}};
}

// Reference trajectories of the planning layer between the scenario's
// places: Σ abstracted from the robot flow, the static optimum by value
// iteration, its greedy plan grounded in the continuous dynamics, integrated
// every Δt. The legs follow the tasks (from → to, then on to the next task).
std::vector<std::vector<RobotState>> planned_paths(const Scenario& sc) {
  const PlanningConfig& cfg = sc.planning;
  const Abstraction abstraction(sc.distance_field, sc.robot, AbstractionParams::from(cfg),
                                lattice_seeds(sc.robot_start, sc.places));
  std::vector<std::pair<std::string, std::string>> legs;
  std::string at = sc.places.empty() ? "" : sc.places.front().name;
  for (const TaskSpec& t : sc.tasks) {
    if (!at.empty() && at != t.from) legs.emplace_back(at, t.from);
    legs.emplace_back(t.from, t.to);
    at = t.to;
  }
  if (legs.empty() && sc.places.size() >= 2) {
    for (std::size_t i = 0; i + 1 < sc.places.size(); ++i) {
      legs.emplace_back(sc.places[i].name, sc.places[i + 1].name);
    }
  }
  std::sort(legs.begin(), legs.end());
  legs.erase(std::unique(legs.begin(), legs.end()), legs.end());
  std::vector<std::vector<RobotState>> paths;
  for (const auto& [from_name, to_name] : legs) {
    const PlaceSpec* from = sc.find_place(from_name);
    const PlaceSpec* to = sc.find_place(to_name);
    if (!from || !to) continue;
    std::vector<StateId> goals =
        abstraction.states_near(to->approach.position(), cfg.goal_radius_m);
    if (goals.empty()) {
      goals = abstraction.states_of_cell(
          abstraction.cell_of_state(abstraction.nearest_state(to->approach)));
    }
    const TransitionSystem system = abstraction.system()
                                        .with_start(abstraction.nearest_state(from->approach))
                                        .with_goals(goals);
    PlanningProblem problem;
    problem.system = &system;
    problem.max_steps = cfg.max_steps;
    const ValueIterationResult vi = value_iteration(problem, cfg.gamma);
    const GroundedPlan plan = ground_greedy_plan(abstraction, problem, vi.q, from->approach);
    if (!plan.reached_goal || plan.actions.empty()) continue;
    std::vector<RobotState> y = reference_trajectory(abstraction, from->approach, plan.actions);
    if (y.size() >= 2) paths.push_back(std::move(y));
  }
  return paths;
}

int run_bench_mpc(const BenchMpcArgs& args) {
  if (args.problems < 1) throw InputError({}, "--problems", "must be at least 1");
  if (args.missions < 0 || args.missions > 1000) {
    throw InputError({}, "--missions", "must be in 0..1000");
  }
  for (int n : args.persons) {
    if (n < 1 || n > 1000) throw InputError({}, "--persons", "each must be in 1..1000");
  }
  if (!(args.hypothesis_min_weight >= 0.0 && args.hypothesis_min_weight <= 1.0)) {
    throw InputError({}, "--hypothesis-min-weight", "must be in 0..1");
  }
  // Recorded crowds first: a missing or bad track file fails before the long part.
  std::vector<PedestrianTracks> scenes;
  std::vector<std::string> tracks;
  if (!args.persons.empty()) {
    if (args.tracks.empty()) throw InputError({}, "--tracks", "no track file given");
    for (std::size_t i = 0; i < args.tracks.size(); ++i) {
      const std::string_view def = i < std::size(kBenchDefaultTracks) ? kBenchDefaultTracks[i] : "";
      tracks.push_back(resolve_bench_data(args.tracks[i], def, "--tracks", false));
      scenes.push_back(load_pedestrian_tracks(tracks.back()));
    }
  }
  const std::string suite_folder =
      args.missions > 0 ? resolve_bench_data(args.suite, kBenchDefaultSuite, "--suite", true) : "";
  const Scenario sc =
      args.scenario == "kitchen" ? builtin_kitchen() : load_scenario_file(args.scenario);
  std::vector<std::string> solvers = args.solvers.empty() ? mpc_solver_names() : args.solvers;
  for (const std::string& s : solvers) make_mpc_solver(s, sc.control);  // unknown name: InputError

  MpcBenchSetup setup;
  setup.map = &sc.distance_field;
  setup.robot = sc.robot;
  setup.control = sc.control;
  setup.knowledge = sc.knowledge_base;
  setup.measurement_noise_m = sc.measurement_noise_m;
  setup.persons = std::max<int>(2, static_cast<int>(sc.persons.size()));
  if (!sc.persons.empty()) setup.person_radius_m = sc.persons.front().radius_m;
  setup.paths = planned_paths(sc);
  if (setup.paths.empty()) {
    throw InputError({sc.source, 0, 0}, "places",
                     "no reference path between the scenario's places");
  }
  // With --kb-store the mission replay starts from the stored experience and
  // saves what it learned (one transaction), so a second run starts with it.
  std::unique_ptr<ExperienceStore> store;
  std::unique_ptr<KnowledgeBase> experience;
  std::size_t loaded = 0;
  if (!args.kb_store.empty()) {
    store = std::make_unique<ExperienceStore>(args.kb_store);
    KnowledgeConfig kcfg = setup.knowledge;
    kcfg.enabled = true;
    experience = std::make_unique<KnowledgeBase>(kcfg);
    loaded = KnowledgeStore(*store).load(*experience);
  }
  const MpcBenchReport rep =
      run_mpc_bench(setup, args.problems, args.seed, solvers, experience.get());
  if (store) KnowledgeStore(*store).save(*experience);

  const std::vector<SuiteKbStats> suite =
      args.missions > 0 ? run_suite_kb(suite_folder, args.missions) : std::vector<SuiteKbStats>{};

  std::vector<CrowdBenchStats> crowd;
  if (!args.persons.empty()) {
    CrowdBenchSetup cs;
    cs.robot = sc.robot;
    cs.control = sc.control;
    if (!sc.persons.empty()) cs.person_radius_m = sc.persons.front().radius_m;
    cs.hypothesis_min_weight = args.hypothesis_min_weight;
    for (const PedestrianTracks& t : scenes) cs.scenes.push_back(&t);
    for (int n : args.persons) {
      crowd.push_back(run_crowd_bench(cs, n, args.problems, args.seed));
    }
  }

  nlohmann::json out;
  out["problems"] = rep.problems;
  out["seed"] = args.seed;
  out["scenario"] = sc.name;
  out["reference_paths"] = setup.paths.size();
  out["horizon"] = sc.control.horizon;
  out["dt_s"] = sc.control.dt_s;
  // JSON has no infinity: an unlimited robot (the paper's) is "inf".
  const auto limit = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : "inf"; };
  out["accel_limit_m_s2"] = limit(sc.robot.accel_limit_m_s2);
  out["turn_accel_limit_rad_s2"] = limit(sc.robot.turn_accel_limit_rad_s2);
  for (const SolverBenchStats& s : rep.solvers) {
    out["solvers"][s.name] = stats_json(s);
    if (s.samples > 0) {
      out["solvers"][s.name]["samples"] = s.samples;
      out["solvers"][s.name]["iterations"] = s.iterations;
      out["solvers"][s.name]["ns_per_sample_step"] = s.ns_per_sample_step;
    }
  }
  out["native_over_ipopt_median_time"] = rep.native_over_ipopt_median;
  out["sequence_problems"] = rep.sequence_problems;
  for (const SolverBenchStats& s : rep.sequence) {
    out["sequence"][s.name] = stats_json(s);
    out["sequence"][s.name]["first_step_contacts"] = s.first_step_contacts;
  }
  out["native_over_ipopt_warm_median_time"] = rep.native_over_ipopt_warm_median;
  out["native_over_ipopt_cold_sequence_median_time"] = rep.native_over_ipopt_cold_sequence_median;
  out["violations_check"] =
      "violations: answers reported feasible whose motion, sampled at 10 points per step over "
      "the horizon, brings the robot's disc into a person's disc at the person's true position "
      "(random problems: their constant-velocity walk; sequences: the walkers' recorded "
      "motion) or into a wall; self_check_violations: claims refuted by the solver layer's exact "
      "simulation; fallback_contacts: the same independent check on braking fallbacks";
  out["sequence_timing"] =
      "sequence: the ticks of a closed-loop mission (native solver, tracked noisy forecasts), "
      "each solved by native and ipopt_warm from their own previous answer shifted one step "
      "(IPOPT with its multipliers, warm_start_init_point) and by ipopt_cold from the reference "
      "feed-forward; cost gaps relative to ipopt_warm";
  out["timing"] = "median_us/p99_us: thread CPU time of each solve; *_wall_us: wall clock";
  out["kb"] = {{"lookup_us",
                {{"1000", rep.kb.lookup_1000.revisit_us},
                 {"10000", rep.kb.lookup_10000.revisit_us},
                 {"100000", rep.kb.lookup_100000.revisit_us}}},
               {"lookup_found_rate",
                {{"1000", rep.kb.lookup_1000.revisit_found},
                 {"10000", rep.kb.lookup_10000.revisit_found},
                 {"100000", rep.kb.lookup_100000.revisit_found}}},
               {"lookup_novel_us",
                {{"1000", rep.kb.lookup_1000.novel_us},
                 {"10000", rep.kb.lookup_10000.novel_us},
                 {"100000", rep.kb.lookup_100000.novel_us}}},
               {"lookup_first_pass_us",
                {{"1000", rep.kb.lookup_1000.revisit_first_pass_us},
                 {"10000", rep.kb.lookup_10000.revisit_first_pass_us},
                 {"100000", rep.kb.lookup_100000.revisit_first_pass_us}}},
               {"lookup_novel_first_pass_us",
                {{"1000", rep.kb.lookup_1000.novel_first_pass_us},
                 {"10000", rep.kb.lookup_10000.novel_first_pass_us},
                 {"100000", rep.kb.lookup_100000.novel_first_pass_us}}},
               {"lookup_timing",
                "lookup_us: revisited situation (stored key + measurement noise), median over "
                "batches of the thread CPU time per query after a first pass; "
                "lookup_first_pass_us: mean of that first pass (cold caches); lookup_novel_us: "
                "a fresh random problem; every lookup searches the ball of radius lookup_radius "
                "(knowledge_base.max_distance, as the policy does)"},
               {"lookup_radius", setup.knowledge.max_distance},
               {"lookup_novel_found_rate",
                {{"1000", rep.kb.lookup_1000.novel_found},
                 {"10000", rep.kb.lookup_10000.novel_found},
                 {"100000", rep.kb.lookup_100000.novel_found}}},
               {"replay",
                {{"hit_rate", rep.kb.hit_rate},
                 {"warm_rate", rep.kb.warm_rate},
                 {"iterations_kb", rep.kb.iterations_kb},
                 {"iterations_shift", rep.kb.iterations_shift},
                 {"mission_problems", rep.kb.mission_problems},
                 {"feasible_rate_kb", rep.kb.feasible_rate_kb},
                 {"mean_cost_kb", rep.kb.cost_kb},
                 {"mean_cost_shift", rep.kb.cost_shift}}},
               {"warm_rate", rep.kb.warm_rate},
               {"mission_problems", rep.kb.mission_problems},
               {"feasible_rate_kb", rep.kb.feasible_rate_kb},
               {"mean_cost_kb", rep.kb.cost_kb},
               {"mean_cost_shift", rep.kb.cost_shift}};
  {
    std::int64_t solves_kb = 0, solves_plain = 0, hits = 0;
    double it_kb = 0.0, it_plain = 0.0, us_kb = 0.0, us_plain = 0.0;
    int missions = 0;
    nlohmann::json per = nlohmann::json::object();
    for (const SuiteKbStats& k : suite) {
      solves_kb += k.solves_kb;
      solves_plain += k.solves_plain;
      hits += k.hits;
      it_kb += k.iterations_kb;
      it_plain += k.iterations_plain;
      us_kb += k.control_us_kb;
      us_plain += k.control_us_plain;
      missions += k.missions;
      const double m = std::max(1, k.missions);
      per[k.scenario] = {
          {"missions", k.missions},
          {"hit_rate", k.solves_kb ? static_cast<double>(k.hits) / k.solves_kb : 0.0},
          {"iterations_kb", k.solves_kb ? k.iterations_kb / k.solves_kb : 0.0},
          {"iterations_shift", k.solves_plain ? k.iterations_plain / k.solves_plain : 0.0},
          {"control_ms_per_mission_kb", k.control_us_kb / 1000.0 / m},
          {"control_ms_per_mission_no_kb", k.control_us_plain / 1000.0 / m},
          {"success_kb", k.success_kb},
          {"success_no_kb", k.success_plain}};
    }
    const double m = std::max(1, missions);
    out["kb"]["hit_rate"] = solves_kb ? static_cast<double>(hits) / solves_kb : 0.0;
    out["kb"]["iterations_kb"] = solves_kb ? it_kb / solves_kb : 0.0;
    out["kb"]["iterations_shift"] = solves_plain ? it_plain / solves_plain : 0.0;
    out["kb"]["control_ms_per_mission_kb"] = us_kb / 1000.0 / m;
    out["kb"]["control_ms_per_mission_no_kb"] = us_plain / 1000.0 / m;
    out["kb"]["suite_missions"] = missions;
    out["kb"]["suite"] = per;
    out["kb"]["suite_note"] =
        "hit_rate, iterations_kb, iterations_shift, control_ms_per_mission_*: closed-loop "
        "missions (run_mission) of every scenario in the suite folder, the first `missions` seeds, "
        "each "
        "run with the knowledge base (a fresh one per mission) and without it (iterations_shift: "
        "the executive's own warm start); hit_rate: share of MPC solves answered by a stored "
        "situation; control time: the sum of the MPC solve times (wall clock); replay: the "
        "older figures of one recorded trajectory replayed twice";
  }
  if (!crowd.empty()) {
    out["crowd"] = nlohmann::json::array();
    for (const CrowdBenchStats& c : crowd) {
      out["crowd"].push_back({{"persons", c.persons},
                              {"problems", c.problems},
                              {"discs_mean", c.discs_mean},
                              {"discs_kept_mean", c.discs_kept_mean},
                              {"median_us", c.median_us},
                              {"p99_us", c.p99_us},
                              {"median_wall_us", c.median_wall_us},
                              {"p99_wall_us", c.p99_wall_us},
                              {"median_all_discs_us", c.median_all_discs_us},
                              {"p99_all_discs_us", c.p99_all_discs_us},
                              {"feasible_rate", c.feasible_rate},
                              {"mismatches", c.mismatches}});
    }
    out["crowd_tracks"] = tracks;
    out["crowd_hypothesis_min_weight"] = args.hypothesis_min_weight;
    out["crowd_timing"] =
        "native solver on recorded-crowd problems (persons from the tracks, one disc per forecast "
        "hypothesis of weight >= crowd_hypothesis_min_weight): median_us/p99_us: thread CPU time "
        "of the spatial query "
        "(keep_reachable_discs) plus the solve; *_all_discs_us: the same problems solved with "
        "every disc; mismatches: problems whose status or cost differ between the two";
  }
  if (experience) {
    out["kb"]["store"] = args.kb_store;
    out["kb"]["loaded"] = loaded;
    out["kb"]["saved"] = experience->size();
  }
  if (args.json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << "MPC benchmark: " << rep.problems << " problems from " << sc.name << " ("
            << setup.paths.size() << " planned reference paths), seed " << args.seed << "\n";
  std::printf("%-8s %10s %10s %9s %6s %10s %10s %8s\n", "solver", "median_us", "p99_us", "feasible",
              "viol", "gap_med", "gap_p95", "<=1%");
  for (const SolverBenchStats& s : rep.solvers) {
    std::printf("%-8s %10.1f %10.1f %9.3f %6d %10.2e %10.2e %8.3f\n", s.name.c_str(), s.median_us,
                s.p99_us, s.feasible_rate, s.violations, s.cost_gap_median, s.cost_gap_p95,
                s.within_1pct_rate);
  }
  for (const SolverBenchStats& s : rep.solvers) {
    if (s.samples > 0) {
      std::printf(
          "%s: %d samples x %d steps x %d iterations, %.1f ns per sample, step and "
          "iteration\n",
          s.name.c_str(), s.samples, sc.control.horizon, s.iterations, s.ns_per_sample_step);
    }
  }
  std::printf("native / ipopt median time: %.4f\n", rep.native_over_ipopt_median);
  std::printf("closed-loop sequence (%d ticks), cost gaps to ipopt_warm:\n", rep.sequence_problems);
  for (const SolverBenchStats& s : rep.sequence) {
    std::printf("%-10s %10.1f %10.1f %9.3f %6d %10.2e %10.2e %8.3f\n", s.name.c_str(), s.median_us,
                s.p99_us, s.feasible_rate, s.violations, s.cost_gap_median, s.cost_gap_p95,
                s.within_1pct_rate);
  }
  std::printf(
      "native / warm ipopt median time: %.5f (%.0fx faster)\n", rep.native_over_ipopt_warm_median,
      rep.native_over_ipopt_warm_median > 0 ? 1.0 / rep.native_over_ipopt_warm_median : 0.0);
  std::printf("kb lookup, revisited situation: %.2f us (1000), %.2f us (10000), %.2f us (100000)\n",
              rep.kb.lookup_1000.revisit_us, rep.kb.lookup_10000.revisit_us,
              rep.kb.lookup_100000.revisit_us);
  std::printf("kb lookup, novel situation:     %.2f us (1000), %.2f us (10000), %.2f us (100000)\n",
              rep.kb.lookup_1000.novel_us, rep.kb.lookup_10000.novel_us,
              rep.kb.lookup_100000.novel_us);
  std::printf(
      "kb lookup, revisited, first (cold) pass: %.2f us (1000), %.2f us (10000), %.2f us "
      "(100000)\n",
      rep.kb.lookup_1000.revisit_first_pass_us, rep.kb.lookup_10000.revisit_first_pass_us,
      rep.kb.lookup_100000.revisit_first_pass_us);
  std::printf(
      "kb mission replay (%d problems): hit rate %.3f, warm %.3f, iterations %.2f (kb) vs "
      "%.2f (shift)\n",
      rep.kb.mission_problems, rep.kb.hit_rate, rep.kb.warm_rate, rep.kb.iterations_kb,
      rep.kb.iterations_shift);
  if (!suite.empty()) {
    std::printf(
        "kb in closed-loop suite missions (the first %d seeds): hit rate %.3f, iterations %.2f "
        "(kb) vs %.2f (without), control time per mission %.1f ms (kb) vs %.1f ms\n",
        args.missions, out["kb"]["hit_rate"].get<double>(),
        out["kb"]["iterations_kb"].get<double>(), out["kb"]["iterations_shift"].get<double>(),
        out["kb"]["control_ms_per_mission_kb"].get<double>(),
        out["kb"]["control_ms_per_mission_no_kb"].get<double>());
  }
  if (!crowd.empty()) {
    std::printf("recorded crowds (native, spatial query + solve, thread CPU time):\n");
    std::printf("%8s %9s %8s %8s %10s %10s %12s %12s %9s %6s\n", "persons", "problems", "discs",
                "kept", "median_us", "p99_us", "all_med_us", "all_p99_us", "feasible", "diff");
    for (const CrowdBenchStats& c : crowd) {
      std::printf("%8d %9d %8.1f %8.1f %10.1f %10.1f %12.1f %12.1f %9.3f %6d\n", c.persons,
                  c.problems, c.discs_mean, c.discs_kept_mean, c.median_us, c.p99_us,
                  c.median_all_discs_us, c.p99_all_discs_us, c.feasible_rate, c.mismatches);
    }
  }
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, int& exit_code) {
  CLI::App* bench = app.add_subcommand("bench", "measure the algorithms on generated problems");
  bench->require_subcommand(1);
  auto args = std::make_shared<BenchMpcArgs>();
  CLI::App* mpc = bench->add_subcommand(
      "mpc",
      "every MPC solver on the same random kitchen problems (robot poses along planned\n"
      "reference paths, persons near them): median/p99 solve time, feasible rate, violations\n"
      "on exact simulation, cost gap to IPOPT; knowledge-base lookup time (revisited and\n"
      "novel situations, in the policy's similarity ball knowledge_base.max_distance) and\n"
      "mission replay");
  mpc->add_option("--problems", args->problems, "number of random problems")->capture_default_str();
  mpc->add_option("--seed", args->seed, "seed of the problem generator")
      ->check(kSeedValidator)
      ->capture_default_str();
  mpc->add_flag("--json", args->json, "print the results as JSON");
  mpc->add_option("--scenario", args->scenario, "scenario file, or 'kitchen' (built in)")
      ->capture_default_str();
  mpc->add_option("--kb-store", args->kb_store,
                  "experience store: the mission replay starts from its situations and saves them");
  mpc->add_option("--solvers", args->solvers, "solver names (default: all registered)")
      ->delimiter(',');
  mpc->add_option("--persons", args->persons,
                  "also solve --problems recorded-crowd problems with each of these numbers of "
                  "persons (e.g. 1,5,20,80): the native solver after the spatial query")
      ->delimiter(',');
  mpc->add_option("--hypothesis-min-weight", args->hypothesis_min_weight,
                  "crowd problems: the forecast hypotheses of at least this weight are discs")
      ->capture_default_str();
  mpc->add_option("--suite", args->suite,
                  "folder of the suite's scenario files (or one file): the knowledge-base "
                  "figures come from their closed-loop missions (its default is looked up where "
                  "the default tracks are)")
      ->capture_default_str();
  mpc->add_option(
         "--missions", args->missions,
         "the first N seeds of every suite scenario, each run with and without the knowledge "
         "base (0: no missions)")
      ->capture_default_str();
  mpc->add_option("--tracks", args->tracks,
                  "recorded pedestrian tracks of the crowd problems (the defaults are looked up in "
                  "the working folder, then in the installed share/strata and the source tree)")
      ->delimiter(',')
      ->capture_default_str();
  mpc->callback([args, &exit_code] { exit_code = run_bench_mpc(*args); });
}

}  // namespace strata::cli
