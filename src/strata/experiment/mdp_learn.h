#pragma once
/// @file
/// A learner's run on a finite MDP (`strata mdp` and the Python module's
/// `Mdp.learn`): returns, greedy path and returns, the optimum.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "strata/planning/planner.h"
#include "strata/planning/transition_system.h"

namespace strata {

struct MdpLearnOptions {
  std::string learner = "sarsa";
  int episodes = 500;
  double epsilon = 0.1;
  double epsilon_decay = 1.0;
  double alpha = 0.5;
  double gamma = 0.99;
  int max_steps = 1000;
  std::uint64_t seed = 1;
  /// Person penalties of a scenario's leg (borrowed; nullptr: none).
  const StepPenalties* penalties = nullptr;
  double blocked_reward = -10.0;
};

/// The keys of `strata mdp --json`. Throws InputError for an unknown learner
/// or an option out of range.
nlohmann::json learn_mdp(const TransitionSystem& system, const MdpLearnOptions& options);

}  // namespace strata
