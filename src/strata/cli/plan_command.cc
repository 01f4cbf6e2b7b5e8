// `strata plan`: one leg of a scenario planned on the abstraction Σ, with the
// learner's convergence, the plan and the optimal references.

#include <spdlog/spdlog.h>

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
#include "strata/core/error.h"
#include "strata/core/rng.h"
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
  std::string persons = "predicted";
  bool no_experience = false;
  std::string experience_path;
  std::string curve_path = "learning_curve.csv";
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

  const AbstractionParams ap = AbstractionParams::from(cfg);
  const auto t_build = std::chrono::steady_clock::now();
  const Abstraction abstraction(sc.distance_field, sc.robot, ap);
  const double build_s = seconds_since(t_build);
  const StateId start = abstraction.nearest_state(from.approach);
  std::vector<StateId> goals = abstraction.states_near(to.approach.position(), cfg.goal_radius_m);
  if (goals.empty())
    goals = abstraction.states_of_cell(
        abstraction.cell_of_state(abstraction.nearest_state(to.approach)));
  const TransitionSystem system = abstraction.system().with_start(start).with_goals(goals);

  StepPenalties penalties;
  if (args.persons == "predicted" && !sc.persons.empty()) {
    std::vector<RouteForecast> forecasts;
    const int steps = static_cast<int>(std::ceil(cfg.person_forecast_s / ap.primitive_time_s));
    for (const PersonSpec& p : sc.persons) {
      forecasts.push_back(forecast_route(p.route, p.loop, 0.5 * (p.speed_min_m_s + p.speed_max_m_s),
                                         0.5 * (p.dwell_min_s + p.dwell_max_s), p.radius_m,
                                         ap.primitive_time_s, steps));
    }
    penalties = person_penalties(abstraction, forecasts, cfg.person_penalty, cfg.person_margin_m);
  }
  PlanningProblem problem{.system = &system,
                          .start = start,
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
  const std::string key = q_table_key(sc.grid, sc.robot, ap, goals);
  const auto t_init = std::chrono::steady_clock::now();
  if (!args.no_experience) {
    const std::string path =
        args.experience_path.empty() ? default_experience_path() : args.experience_path;
    if (const auto dir = std::filesystem::path(path).parent_path(); !dir.empty()) {
      std::filesystem::create_directories(dir);
    }
    store = std::make_unique<ExperienceStore>(path);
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
  const double wall_s = seconds_since(t0);
  // The stationary (last) time layer is the part that does not depend on
  // this run's person prediction.
  const std::size_t layer_size =
      static_cast<std::size_t>(system.num_states()) * system.num_actions();
  if (store) {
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

  nlohmann::json out;
  out["scenario"] = sc.source;
  out["from"] = from.name;
  out["to"] = to.name;
  out["learner"] = std::string(planner->name());
  out["init"] = init_source;
  out["persons"] = problem.penalties ? "predicted" : "none";
  out["seed"] = seed;
  out["states"] = system.num_states();
  out["actions"] = system.num_actions();
  out["transitions"] = system.num_transitions();
  out["episodes"] = result.episodes.size();
  out["episodes_to_converge"] = result.convergence_episode >= 0
                                    ? nlohmann::json(result.convergence_episode)
                                    : nlohmann::json();
  out["plan_actions"] = result.plan.size();
  out["plan_reached_goal"] = result.ok();
  if (!result.ok()) out["plan_message"] = result.message;
  std::vector<std::string> names;
  for (ActionId a : result.plan) names.push_back(system.action_name(a));
  out["plan"] = names;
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
  out["curve_csv"] = args.curve_path;
  out["experience"] = store ? nlohmann::json(store->path()) : nlohmann::json();
  out["experience_key"] = key;

  if (args.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    for (const char* k :
         {"scenario", "from", "to", "learner", "init", "persons", "states", "actions", "episodes",
          "episodes_to_converge", "plan_actions", "plan_reached_goal", "greedy_return",
          "optimal_return", "static_optimal_return", "plan_return", "wall_time_s", "curve_csv"}) {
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
      "actions, episodes_to_converge (the first episode from which the 10-episode moving mean of\n"
      "the greedy policy's expected return stays within 2 % of the final one, for at least 10\n"
      "episodes; 0: the initial Q is already converged), plan_actions, greedy_return, "
      "optimal_return (optimum by value\n"
      "iteration over the time-expanded Σ, persons' penalties included), static_optimal_return\n"
      "(persons absent) and wall_time_s; returns are expected total rewards within max_steps.\n"
      "Writes the learning curve as CSV. Learned Q-tables are stored in the experience store\n"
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
                  "predicted: penalties on the persons' predicted cells; none: leave them out")
      ->check(CLI::IsMember({"predicted", "none"}));
  cmd->add_flag("--no-experience", args->no_experience,
                "neither read nor write the experience store");
  cmd->add_option(
      "--experience", args->experience_path,
      "experience store path (default: $STRATA_EXPERIENCE or .strata/experience.sqlite)");
  cmd->add_option("--curve", args->curve_path, "learning-curve CSV to write ('' for none)");
  cmd->add_option("--trajectory", args->trajectory_path,
                  "write the plan's reference trajectory y(t) as CSV");
  cmd->add_option("--set", args->settings,
                  "key=value for any scenario parameter, e.g. planning.alpha=0.5 (see `run`);\n"
                  "one per --set, repeat it for more")
      ->allow_extra_args(false);
  cmd->callback([args, &exit_code] { exit_code = run_plan(*args); });
}

}  // namespace strata::cli
