// `strata mdp`: learn on any finite MDP given as a YAML or JSON file.

#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "strata/cli/commands.h"
#include "strata/core/error.h"
#include "strata/core/rng.h"
#include "strata/experiment/mdp_learn.h"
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
  const nlohmann::json out = learn_mdp(system, {.learner = args.learner,
                                                .episodes = args.episodes,
                                                .epsilon = args.epsilon,
                                                .epsilon_decay = args.epsilon_decay,
                                                .alpha = args.alpha,
                                                .gamma = args.gamma,
                                                .max_steps = args.max_steps,
                                                .seed = args.seed});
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
