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
#include "strata/cli/plan_figure.h"
#include "strata/control/person_prediction.h"
#include "strata/core/error.h"
#include "strata/core/rng.h"
#include "strata/experiment/json_number.h"
#include "strata/experiment/mission_output.h"
#include "strata/experiment/plan_leg.h"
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
  std::string persons = args.persons;
  if (persons == "predicted") {
    // stderr: stdout may be the JSON.
    std::cerr << "warning: --persons predicted is the old name of --persons oracle (the "
                 "scenario's routes)\n";
    persons = "oracle";
  }
  if (!args.figure_path.empty()) {
    PlanningConfig cfg = sc.planning;
    if (!args.learner.empty()) cfg.learner = args.learner;
    if (!args.init.empty()) cfg.init = args.init;
    if (args.episodes) cfg.episodes = *args.episodes;
    return run_figure(args, sc, place_or_throw(sc, args.from, "--from"),
                      place_or_throw(sc, args.to, "--to"), cfg, persons);
  }
  const LegPlan leg = plan_leg(sc, {.from = args.from,
                                    .to = args.to,
                                    .learner = args.learner,
                                    .init = args.init,
                                    .seed = args.seed,
                                    .episodes = args.episodes,
                                    .persons = persons,
                                    .use_experience = !args.no_experience,
                                    .experience_read_only = args.experience_read_only,
                                    .experience_path = args.experience_path,
                                    .started = t0});
  for (const std::string& note : leg.notes) std::cerr << note << "\n";
  if (!args.curve_path.empty()) {
    std::ofstream csv(args.curve_path);
    if (!csv)
      throw InputError({args.curve_path, 0, 0}, "--curve", "cannot write the learning curve");
    write_learning_curve_csv(csv, leg.episodes);
    csv.close();  // a full disk shows only when the buffer is written
    if (!csv) throw InputError({args.curve_path, 0, 0}, "--curve", "write failed");
  }
  if (!args.trajectory_path.empty()) {
    std::ofstream csv(args.trajectory_path);
    if (!csv)
      throw InputError({args.trajectory_path, 0, 0}, "--trajectory", "cannot write the trajectory");
    csv << "t_s,x_m,y_m,phi_rad\n";
    for (const auto& [t, x, y, phi] : leg.reference) {
      csv << t << ',' << x << ',' << y << ',' << phi << '\n';
    }
    csv.close();
    if (!csv) throw InputError({args.trajectory_path, 0, 0}, "--trajectory", "write failed");
  }
  nlohmann::json out = leg.summary;
  out["curve_csv"] = args.curve_path.empty() ? nlohmann::json() : nlohmann::json(args.curve_path);
  const std::vector<std::string> names = out["plan"].get<std::vector<std::string>>();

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
  return leg.reached_goal ? 0 : 1;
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
