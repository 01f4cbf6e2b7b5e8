// `strata mdp`'s learning run (mdp_learn.h).

#include "strata/experiment/mdp_learn.h"

#include <fmt/format.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "strata/core/error.h"
#include "strata/core/rng.h"
#include "strata/experiment/json_number.h"
#include "strata/planning/convergence.h"
#include "strata/planning/value_iteration.h"

namespace strata {

nlohmann::json learn_mdp(const TransitionSystem& system, const MdpLearnOptions& args) {
  // The CLI's option ranges, for callers that are not the CLI.
  const auto in = [](double v, double lo, double hi, const char* field) {
    if (!(v >= lo && v <= hi)) {
      throw InputError({}, field, fmt::format("must be in [{}, {}], got {}", lo, hi, v));
    }
  };
  in(args.epsilon, 0.0, 1.0, "--epsilon");
  in(args.epsilon_decay, 0.0, 1.0, "--epsilon-decay");
  in(args.alpha, 0.0, 1.0, "--alpha");
  in(args.gamma, 0.0, 1.0, "--gamma");
  in(args.episodes, 0, 1e8, "--episodes");
  in(args.max_steps, 1, 1e8, "--max-steps");
  const LearnerOptions lo{.alpha = args.alpha,
                          .gamma = args.gamma,
                          .epsilon = args.epsilon,
                          .epsilon_decay = args.epsilon_decay,
                          .epsilon_min = 0.0};
  const std::unique_ptr<Planner> planner = make_planner(args.learner, lo);
  const PlanningProblem problem{.system = &system,
                                .start = system.start(),
                                .blocked = {},
                                .penalties = args.penalties,
                                .blocked_reward = args.blocked_reward,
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
  return out;
}

}  // namespace strata
