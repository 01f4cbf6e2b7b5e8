// `strata mdp`: learn on any finite MDP given as a YAML or JSON file.

#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "strata/cli/commands.h"
#include "strata/cli/json_number.h"
#include "strata/core/error.h"
#include "strata/core/rng.h"
#include "strata/planning/convergence.h"
#include "strata/planning/mdp_file.h"
#include "strata/planning/planner.h"
#include "strata/planning/value_iteration.h"

namespace strata::cli {
namespace {

struct MdpArgs {
  std::string file;
  std::string learner = "sarsa";
  int episodes = 500;
  double epsilon = 0.1;
  double epsilon_decay = 1.0;
  double alpha = 0.5;
  double gamma = 0.99;
  int max_steps = 1000;
  std::uint64_t seed = 1;
  bool json = false;
};

int run_mdp(const MdpArgs& args) {
  const TransitionSystem system = load_mdp_file(args.file);
  const LearnerOptions lo{.alpha = args.alpha,
                          .gamma = args.gamma,
                          .epsilon = args.epsilon,
                          .epsilon_decay = args.epsilon_decay,
                          .epsilon_min = 0.0};
  const std::unique_ptr<Planner> planner = make_planner(args.learner, lo);
  const PlanningProblem problem{.system = &system,
                                .start = system.start(),
                                .blocked = {},
                                .penalties = nullptr,
                                .blocked_reward = -10.0,
                                .max_steps = args.max_steps,
                                .initial_q = {},
                                .greedy_evaluator = {}};
  Rng rng(args.seed);
  const PlanResult result = planner->solve(problem, {.max_episodes = args.episodes}, rng);
  if (result.status == PlanStatus::kInvalidProblem) {
    throw std::runtime_error("MDP rejected: " + result.message);
  }
  const double optimal = optimal_expected_return(problem);

  nlohmann::json out;
  out["learner"] = std::string(planner->name());
  out["states"] = system.num_states();
  out["actions"] = system.num_actions();
  nlohmann::json returns = nlohmann::json::array();
  for (const EpisodeStats& e : result.episodes) returns.push_back(e.total_reward);
  out["returns"] = returns;
  out["episodes_to_converge"] = result.convergence_episode >= 0
                                    ? nlohmann::json(result.convergence_episode)
                                    : nlohmann::json();
  std::vector<std::string> path;
  for (StateId s : result.path) path.push_back(system.state_name(s));
  out["greedy_path"] = path;
  out["greedy_path_cycle"] = result.plan_cycles;
  out["greedy_reaches_goal"] = result.ok();
  out["greedy_return"] = number_or_null(result.greedy_return);
  out["greedy_path_return"] = number_or_null(result.plan_return);
  out["optimal_return"] = optimal;
  if (!planner->capabilities().learns_from_episodes) {
    const ValueIterationResult vi =
        value_iteration(problem, args.gamma, lo.vi_tolerance, lo.vi_max_iterations);
    nlohmann::json values = nlohmann::json::object();
    for (StateId s = 0; s < system.num_states(); ++s) values[system.state_name(s)] = vi.values[s];
    out["state_values"] = values;
    out["value_iterations"] = vi.iterations;
    out["converged"] = vi.converged;
  }
  if (args.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    for (auto it = out.begin(); it != out.end(); ++it)
      std::cout << it.key() << ": " << it.value().dump() << "\n";
  }
  return 0;
}

}  // namespace

void add_mdp_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<MdpArgs>();
  CLI::App* cmd = app.add_subcommand(
      "mdp",
      "Learn on a finite MDP file (YAML or JSON: states, actions, start, goals, transitions).\n"
      "Prints returns (total reward of every episode), greedy_path (most likely states under the\n"
      "greedy policy, to a goal or --max-steps; cut where it starts to repeat, with\n"
      "greedy_path_cycle true), greedy_return and optimal_return (expected total\n"
      "reward within --max-steps of the greedy and of the optimal policy; greedy_path_return is\n"
      "the total reward along greedy_path over --max-steps) and, for value-iteration,\n"
      "state_values (V* discounted by --gamma).");
  cmd->add_option("FILE", args->file, "MDP file")->required();
  cmd->add_option("--learner", args->learner,
                  "sarsa, q-learning, expected-sarsa or value-iteration")
      ->check(CLI::IsMember(planner_names()));
  cmd->add_option("--episodes", args->episodes, "learning episodes")
      ->check(CLI::Range(0, 100000000));
  cmd->add_option("--epsilon", args->epsilon, "exploration rate ε")->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--epsilon-decay", args->epsilon_decay,
                  "ε is multiplied by this after every episode (1: constant)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--alpha", args->alpha, "learning rate α")->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--gamma", args->gamma, "discount γ")->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--max-steps", args->max_steps, "steps per episode and return horizon")
      ->check(CLI::Range(1, 100000000));
  cmd->add_option("--seed", args->seed, "random seed")->check(kSeedValidator);
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->callback([args, &exit_code] { exit_code = run_mdp(*args); });
}

}  // namespace strata::cli
