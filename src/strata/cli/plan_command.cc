// `strata plan`: one leg of a scenario planned on the abstraction Σ, with the
// learner's convergence, the plan and the optimal references.

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "strata/cli/commands.h"
#include "strata/cli/json_number.h"
#include "strata/cli/mission_output.h"
#include "strata/cli/plan_figure.h"
#include "strata/control/person_prediction.h"
#include "strata/core/error.h"
#include "strata/core/rng.h"
#include "strata/hybrid/person.h"
#include "strata/knowledge/experience_store.h"
#include "strata/planning/abstraction.h"
#include "strata/planning/convergence.h"
#include "strata/planning/learners.h"
#include "strata/planning/person_penalty.h"
#include "strata/planning/planner.h"
#include "strata/planning/q_experience.h"
#include "strata/planning/value_iteration.h"
#include "strata/scenario/scenario.h"

namespace strata::cli {
namespace {

struct PlanArgs {
  std::string scenario;
  std::string from;
  std::string to;
  std::string learner;
  std::string init;
  std::optional<std::uint64_t> seed;
  std::optional<int> episodes;
  bool json = false;
  std::string persons = "tracked";
  bool no_experience = false;
  bool experience_read_only = false;
  std::string experience_path;
  std::string curve_path;
  std::string figure_path;
  std::string trajectory_path;
  std::vector<std::string> settings;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

const Place& place_or_throw(const Scenario& sc, const std::string& name, const char* flag) {
  if (const Place* p = sc.find_place(name)) return *p;
  std::string known;
  for (const Place& p : sc.places) known += (known.empty() ? "" : ", ") + p.name;
  throw InputError({}, flag,
                   "unknown place '" + name + "' in " + sc.source + " (known: " + known + ")");
}

// The persons' forecasts a leg starting now is planned with. oracle: the
// scenario's routes at their mean speeds and dwells, from t = 0. tracked:
// what the robot knows when it starts the leg: the persons walk as the
// scenario says for planning.observe_s, sensed every control step with the
// scenario's measurement noise and fitted by the executive's tracker, then
// extrapolated at constant velocity (step 0 = the leg's start).
std::vector<RouteForecast> person_forecasts(const Scenario& sc, const PlanningConfig& cfg,
                                            const std::string& mode, std::uint64_t seed) {
  std::vector<RouteForecast> out;
  const double step = cfg.primitive_time_s;
  const int steps = static_cast<int>(std::ceil(cfg.person_forecast_s / step));
  if (mode == "oracle") {
    for (const PersonSpec& p : sc.persons) {
      out.push_back(forecast_route(p.route, p.loop, 0.5 * (p.speed_min_m_s + p.speed_max_m_s),
                                   0.5 * (p.dwell_min_s + p.dwell_max_s), p.radius_m, step, steps));
    }
  } else if (mode == "tracked") {
    const Rng base(seed);
    const double dt = sc.control.dt_s;
    const int observe = static_cast<int>(std::lround(cfg.observe_s / dt));
    for (std::size_t i = 0; i < sc.persons.size(); ++i) {
      const PersonSpec& spec = sc.persons[i];
      PersonAutomaton person(spec, base.derive(2 * i + 1));
      Rng noise = base.derive(2 * i + 2);
      PersonTracker tracker(sc.control.prediction, sc.measurement_noise_m, spec.radius_m);
      tracker.update(person.position() + Vec2(noise.normal(0.0, sc.measurement_noise_m),
                                              noise.normal(0.0, sc.measurement_noise_m)),
                     dt);
      for (int k = 0; k < observe; ++k) {
        person.step(dt);
        tracker.update(person.position() + Vec2(noise.normal(0.0, sc.measurement_noise_m),
                                                noise.normal(0.0, sc.measurement_noise_m)),
                       dt);
      }
      RouteForecast f{.positions = {}, .step_s = step, .radius_m = spec.radius_m};
      for (int k = 0; k <= steps; ++k) {
        f.positions.push_back(tracker.position() + tracker.velocity() * (k * step));
      }
      out.push_back(std::move(f));
    }
  }
  return out;
}

// The leg's Σ: the state nearest the start place's approach pose, and as
// goals the states within the goal radius of the goal place (or, with none
// that near, those of the goal pose's cell).
TransitionSystem leg_system(const Abstraction& abstraction, const Place& from, const Place& to,
                            double goal_radius_m) {
  const StateId start = abstraction.nearest_state(from.approach);
  std::vector<StateId> goals = abstraction.states_near(to.approach.position(), goal_radius_m);
  if (goals.empty())
    goals = abstraction.states_of_cell(
        abstraction.cell_of_state(abstraction.nearest_state(to.approach)));
  return abstraction.system().with_start(start).with_goals(goals);
}

// --figure: the paper's Fig. 4 as the mean of ten seeded runs, SARSA (or the chosen
// learner) from zero and from the static solution, on one leg.
int run_figure(const PlanArgs& args, const Scenario& sc, const Place& from, const Place& to,
               PlanningConfig cfg, const std::string& persons) {
  if (!args.episodes) cfg.episodes = 150;
  const AbstractionParams ap = AbstractionParams::from(cfg);
  const std::vector<Pose2> seeds = lattice_seeds(sc.robot_start, sc.places);
  const Abstraction abstraction(sc.distance_field, sc.robot, ap, seeds);
  const TransitionSystem system = leg_system(abstraction, from, to, cfg.goal_radius_m);
  const LearnerOptions lo = learner_options(cfg);
  const std::unique_ptr<Planner> planner = make_planner(cfg.learner, lo);
  std::vector<SeedCurves> curves = {{std::string(planner->name()) + " from zero", {}},
                                    {std::string(planner->name()) + " from static", {}}};
  nlohmann::json summary = nlohmann::json::array();
  double optimal_sum = 0.0;
  constexpr int kSeeds = 10;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    StepPenalties penalties;
    if (persons != "none" && !sc.persons.empty()) {
      penalties = person_penalties(abstraction, person_forecasts(sc, cfg, persons, seed),
                                   cfg.person_penalty, cfg.person_margin_m);
    }
    PlanningProblem problem{.system = &system,
                            .start = system.start(),
                            .penalties = penalties.empty() ? nullptr : &penalties,
                            .blocked_reward = ap.obstacle_reward,
                            .max_steps = cfg.max_steps,
                            .episode_max_steps = cfg.episode_max_steps,
                            .max_q_layers = cfg.q_time_layers};
    PlanningProblem static_problem = problem;
    static_problem.penalties = nullptr;
    const double optimal = optimal_expected_return(problem);
    optimal_sum += optimal;
    const std::vector<double> static_q =
        value_iteration(static_problem, cfg.gamma, lo.vi_tolerance, lo.vi_max_iterations).q;
    for (int init = 0; init < 2; ++init) {
      problem.initial_q = init == 0 ? std::vector<double>{} : static_q;
      Rng rng(seed);
      const PlanResult r = planner->solve(problem, {.max_episodes = cfg.episodes}, rng);
      std::vector<double> returns;
      for (const EpisodeStats& e : r.episodes) returns.push_back(e.total_reward);
      curves[init].returns.push_back(returns);
      const int explore = explore_converge_episode(r.episodes, optimal, 10, 1.5);
      summary.push_back({{"seed", seed},
                         {"init", init == 0 ? "zero" : "static"},
                         {"optimal_return", optimal},
                         {"explore_converge_episode",
                          explore >= 0 ? nlohmann::json(explore) : nlohmann::json()}});
    }
  }
  const double optimal = optimal_sum / kSeeds;
  write_fig4_png(
      curves, optimal,
      fmt::format("{}: {} -> {}, persons {}, mean of {} seeds from 1",
                  sc.name.empty() ? sc.source : sc.name, from.name, to.name, persons, kSeeds),
      args.figure_path);
  nlohmann::json out{{"figure", args.figure_path}, {"runs", summary}};
  if (args.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << "figure: " << args.figure_path << "\n";
  }
  return 0;
}

int run_plan(const PlanArgs& args) {
  const auto t0 = std::chrono::steady_clock::now();
  ExecutiveConfig unused_executive;
  const Scenario sc = load_with_settings(args.scenario, args.settings, unused_executive);
  const Place& from = place_or_throw(sc, args.from, "--from");
  const Place& to = place_or_throw(sc, args.to, "--to");
  PlanningConfig cfg = sc.planning;
  if (!args.learner.empty()) cfg.learner = args.learner;
  if (!args.init.empty()) cfg.init = args.init;
  if (args.episodes) cfg.episodes = *args.episodes;
  const std::uint64_t seed = args.seed.value_or(sc.seed);
  std::string persons = args.persons;
  if (persons == "predicted") {
    // stderr: stdout may be the JSON.
    std::cerr << "warning: --persons predicted is the old name of --persons oracle (the "
                 "scenario's routes)\n";
    persons = "oracle";
  }
  if (!args.figure_path.empty()) return run_figure(args, sc, from, to, cfg, persons);

  const AbstractionParams ap = AbstractionParams::from(cfg);
  const std::vector<Pose2> seeds = lattice_seeds(sc.robot_start, sc.places);
  const auto t_build = std::chrono::steady_clock::now();
  const Abstraction abstraction(sc.distance_field, sc.robot, ap, seeds);
  const double build_s = seconds_since(t_build);
  const TransitionSystem system = leg_system(abstraction, from, to, cfg.goal_radius_m);

  StepPenalties penalties;
  if (persons != "none" && !sc.persons.empty()) {
    const std::vector<RouteForecast> forecasts = person_forecasts(sc, cfg, persons, seed);
    penalties = person_penalties(abstraction, forecasts, cfg.person_penalty, cfg.person_margin_m);
  }
  PlanningProblem problem{.system = &system,
                          .start = system.start(),
                          .blocked = {},
                          .penalties = penalties.empty() ? nullptr : &penalties,
                          .blocked_reward = ap.obstacle_reward,
                          .max_steps = cfg.max_steps,
                          .initial_q = {},
                          .greedy_evaluator = {},
                          .episode_max_steps = cfg.episode_max_steps,
                          .max_q_layers = cfg.q_time_layers};
  PlanningProblem static_problem = problem;
  static_problem.penalties = nullptr;

  const LearnerOptions lo = learner_options(cfg);
  const std::unique_ptr<Planner> planner = make_planner(cfg.learner, lo);

  // Initialisation (--init static): stored experience for this (map, robot,
  // goal) or the static solution (the paper); --init zero: zero.
  std::string init_source = cfg.init;
  std::unique_ptr<ExperienceStore> store;
  const std::string key = q_table_key(sc.grid, sc.robot, ap, system.goals(), seeds);
  const auto t_init = std::chrono::steady_clock::now();
  if (!args.no_experience) {
    const std::string path =
        args.experience_path.empty() ? default_experience_path() : args.experience_path;
    if (args.experience_read_only && !std::filesystem::exists(path)) {
      std::cerr << "experience: " << path << " (absent; read-only, nothing read)\n";
    } else {
      if (const auto dir = std::filesystem::path(path).parent_path(); !dir.empty()) {
        std::filesystem::create_directories(dir);
      }
      store = std::make_unique<ExperienceStore>(path);
      std::cerr << "experience: " << store->path()
                << (args.experience_read_only ? " (read-only)" : "") << "\n";
    }
  }
  if (cfg.init == "static") {
    std::optional<std::vector<double>> stored;
    if (store) stored = load_q_table(*store, key, system.num_states(), system.num_actions());
    problem.initial_q =
        cfg.static_init_policy == "epsilon-greedy"
            ? soft_value_iteration(static_problem, cfg.gamma, cfg.epsilon).q
            : value_iteration(static_problem, cfg.gamma, lo.vi_tolerance, lo.vi_max_iterations).q;
    // Stored experience replaces the static solution unless its greedy policy
    // is worse on this problem (a table stored by an unconverged run).
    if (stored && greedy_expected_return(problem, *stored) >=
                      greedy_expected_return(problem, problem.initial_q)) {
      problem.initial_q = std::move(*stored);
      init_source = "experience";
    }
  } else if (cfg.init != "zero") {
    throw InputError({}, "--init", "unknown initialisation '" + cfg.init + "' (static or zero)");
  }
  const double init_s = seconds_since(t_init);

  Rng rng(seed);
  const PlanningBudget budget{.max_episodes = cfg.episodes};
  const PlanResult result = planner->solve(problem, budget, rng);
  if (result.status == PlanStatus::kInvalidProblem) {
    throw std::runtime_error("planning problem rejected: " + result.message);
  }
  // The plan grounded in the continuous dynamics from the place's pose.
  const GroundedPlan grounded = ground_greedy_plan(abstraction, problem, result.q, from.approach);
  const double wall_s = seconds_since(t0);
  // The stationary (last) time layer is the part that does not depend on
  // this run's person prediction.
  const std::size_t layer_size =
      static_cast<std::size_t>(system.num_states()) * system.num_actions();
  if (store && !args.experience_read_only) {
    store_q_table(*store, key, system.num_states(), system.num_actions(),
                  std::span<const double>(result.q).last(layer_size));
  }

  const auto t_ref = std::chrono::steady_clock::now();
  const double optimal = optimal_expected_return(problem);
  const double static_optimal = optimal_expected_return(static_problem);
  const double reference_s = seconds_since(t_ref);

  if (!args.curve_path.empty()) {
    std::ofstream csv(args.curve_path);
    if (!csv)
      throw InputError({args.curve_path, 0, 0}, "--curve", "cannot write the learning curve");
    write_learning_curve_csv(csv, result.episodes);
    csv.close();  // a full disk shows only when the buffer is written
    if (!csv) throw InputError({args.curve_path, 0, 0}, "--curve", "write failed");
  }
  if (!args.trajectory_path.empty()) {
    std::ofstream csv(args.trajectory_path);
    if (!csv)
      throw InputError({args.trajectory_path, 0, 0}, "--trajectory", "cannot write the trajectory");
    csv << "t_s,x_m,y_m,phi_rad\n";
    const auto y = reference_trajectory(abstraction, from.approach, result.plan);
    for (std::size_t i = 0; i < y.size(); ++i) {
      csv << i * abstraction.substep_s() << ',' << y[i][0] << ',' << y[i][1] << ',' << y[i][2]
          << '\n';
    }
    csv.close();
    if (!csv) throw InputError({args.trajectory_path, 0, 0}, "--trajectory", "write failed");
  }

  bool deterministic = true;
  for (StateId s = 0; s < system.num_states() && deterministic; ++s) {
    for (ActionId a : system.available_actions(s)) {
      if (system.end(s, a) - system.begin(s, a) != 1) deterministic = false;
    }
  }
  std::vector<double> learning_curve, greedy_curve;
  for (const EpisodeStats& e : result.episodes) {
    learning_curve.push_back(e.total_reward);
    greedy_curve.push_back(e.greedy_return);
  }
  const int to_optimum =
      result.episodes.empty() && !planner->capabilities().learns_from_episodes
          ? 0
          : episodes_to_optimum(result.initial_greedy_return, result.episodes, optimal,
                                budget.convergence_window, cfg.converge_tolerance);
  const int explore = explore_converge_episode(result.episodes, optimal, 10, 1.5);

  nlohmann::json out;
  out["scenario"] = sc.source;
  out["from"] = from.name;
  out["to"] = to.name;
  out["learner"] = std::string(planner->name());
  out["init"] = init_source;
  out["persons"] = persons;
  out["abstraction"] = ap.kind;
  out["deterministic"] = deterministic;
  out["seed"] = seed;
  out["states"] = system.num_states();
  out["actions"] = system.num_actions();
  out["transitions"] = system.num_transitions();
  out["episodes"] = result.episodes.size();
  out["episodes_to_converge"] = to_optimum >= 0 ? nlohmann::json(to_optimum) : nlohmann::json();
  // The earlier measure (within 2 % of the run's own final greedy return).
  out["episodes_to_settle"] = result.convergence_episode >= 0
                                  ? nlohmann::json(result.convergence_episode)
                                  : nlohmann::json();
  out["explore_converge_episode"] = explore >= 0 ? nlohmann::json(explore) : nlohmann::json();
  out["plan_actions"] = result.plan.size();
  out["plan_reached_goal"] = result.ok();
  if (!result.ok()) out["plan_message"] = result.message;
  std::vector<std::string> names;
  for (ActionId a : result.plan) names.push_back(system.action_name(a));
  out["plan"] = names;
  out["grounded_plan_actions"] = grounded.actions.size();
  out["grounded_reached_goal"] = grounded.reached_goal;
  out["grounding_error_max_m"] = abstraction.grounding_error(grounded);
  out["greedy_return"] = number_or_null(result.greedy_return);
  out["initial_greedy_return"] = number_or_null(result.initial_greedy_return);
  // "initial": learning ended worse than it started, so the plan follows the
  // initial table (PlanningBudget::keep_better_initial); the curve shows both.
  out["policy"] = result.kept_initial ? "initial" : "learned";
  out["plan_return"] = number_or_null(result.plan_return);
  out["plan_cycles"] = result.plan_cycles;
  out["optimal_return"] = optimal;
  out["static_optimal_return"] = static_optimal;
  out["updates"] = result.updates;
  out["build_time_s"] = build_s;
  out["init_time_s"] = init_s;
  out["learn_time_s"] = result.wall_time_s;
  out["wall_time_s"] = wall_s;
  out["reference_time_s"] = reference_s;
  out["curve_csv"] = args.curve_path.empty() ? nlohmann::json() : nlohmann::json(args.curve_path);
  nlohmann::json lc = nlohmann::json::array(), gc = nlohmann::json::array();
  for (double v : learning_curve) lc.push_back(v);
  for (double v : greedy_curve) gc.push_back(number_or_null(v));
  out["learning_curve"] = lc;
  out["greedy_curve"] = gc;
  out["experience"] = store ? nlohmann::json(store->path()) : nlohmann::json();
  out["experience_key"] = key;

  if (args.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    for (const char* k : {"scenario",
                          "from",
                          "to",
                          "learner",
                          "init",
                          "persons",
                          "abstraction",
                          "states",
                          "actions",
                          "episodes",
                          "episodes_to_converge",
                          "explore_converge_episode",
                          "plan_actions",
                          "plan_reached_goal",
                          "greedy_return",
                          "optimal_return",
                          "static_optimal_return",
                          "plan_return",
                          "grounding_error_max_m",
                          "wall_time_s",
                          "curve_csv"}) {
      const nlohmann::json& v = out[k];
      std::cout << k << ": "
                << (v.is_string() ? v.get<std::string>()
                    : v.is_null() ? "none"
                                  : v.dump())
                << "\n";
    }
    std::cout << "plan: ";
    for (std::size_t i = 0; i < names.size(); ++i) std::cout << (i ? " " : "") << names[i];
    std::cout << "\n";
  }
  return result.ok() ? 0 : 1;
}

}  // namespace

void add_plan_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plan",
      "Plan one leg of a scenario with reinforcement learning on the abstraction Σ.\n"
      "SCENARIO is a scenario file or the word `kitchen` (the built-in kitchen). Prints states,\n"
      "actions, episodes_to_converge (the first episode from which the greedy policy's expected\n"
      "return stays within planning.converge_tolerance of optimal_return for 10 episodes; 0: the\n"
      "initial Q already is), explore_converge_episode (the first run at which the mean\n"
      "exploring return of the last 10 runs is within 1.5x optimal_return), plan_actions,\n"
      "greedy_return, "
      "optimal_return (optimum by value\n"
      "iteration over the time-expanded Σ, persons' penalties included), static_optimal_return\n"
      "(persons absent) and wall_time_s; returns are expected total rewards within max_steps.\n"
      "Writes the learning curve as CSV with --curve. Learned Q-tables are stored in the "
      "experience store\n"
      "and initialise the next `--init static` run for the same map, robot and goal.");
  cmd->add_option("SCENARIO", args->scenario, "scenario file, or `kitchen`")->required();
  cmd->add_option("--from", args->from, "start place")->required();
  cmd->add_option("--to", args->to, "goal place")->required();
  cmd->add_option("--learner", args->learner, "planner (default: the scenario's planning.learner)")
      ->check(CLI::IsMember(planner_names()));
  cmd->add_option("--init", args->init,
                  "Q initialisation: static (value iteration without persons) or zero")
      ->check(CLI::IsMember({"static", "zero"}));
  cmd->add_option("--seed", args->seed, "random seed (default: the scenario's seed)")
      ->check(kSeedValidator);
  cmd->add_option("--episodes", args->episodes, "learning episodes (default: planning.episodes)")
      ->check(CLI::Range(0, 10000000));
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->add_option("--persons", args->persons,
                  "tracked: penalties on the persons' cells as the tracker forecasts them after\n"
                  "watching them for planning.observe_s; oracle: as the scenario's routes say;\n"
                  "none: leave them out; predicted: old name of oracle")
      ->check(CLI::IsMember({"tracked", "oracle", "none", "predicted"}));
  cmd->add_flag("--no-experience", args->no_experience,
                "neither read nor write the experience store");
  cmd->add_flag("--experience-read-only", args->experience_read_only,
                "read the experience store, write nothing into it");
  cmd->add_option("--experience", args->experience_path,
                  "experience store path (default: $STRATA_EXPERIENCE, else "
                  "$XDG_DATA_HOME/strata/experience.sqlite, ~/.local/share/strata/ when unset)");
  cmd->add_option("--curve", args->curve_path, "learning-curve CSV to write (default: none)");
  cmd->add_option("--figure", args->figure_path,
                  "draw the paper's Fig. 4 for this leg into FILE (PNG): total reward per run,\n"
                  "mean of the ten seeds from 1 with their spread, from zero and from the static\n"
                  "solution (150 runs unless --episodes)");
  cmd->add_option("--trajectory", args->trajectory_path,
                  "write the plan's reference trajectory y(t) as CSV");
  cmd->add_option("--set", args->settings,
                  "key=value for any scenario parameter, e.g. planning.alpha=0.5 (see `run`);\n"
                  "one per --set, repeat it for more")
      ->allow_extra_args(false);
  cmd->callback([args, &exit_code] { exit_code = run_plan(*args); });
}

}  // namespace strata::cli
