#include "strata/planning/planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "strata/core/error.h"
#include "strata/planning/convergence.h"
#include "strata/planning/learners.h"
#include "strata/planning/planning_config.h"
#include "strata/planning/table_memory.h"
#include "strata/planning/value_iteration.h"

namespace strata {

StepPenalties::StepPenalties(int steps, int num_states)
    : steps_(std::max(steps, 0)), num_states_(num_states) {
  const std::size_t n = static_cast<std::size_t>(steps_) * std::max(num_states, 0);
  reserve_table(values_, n);
  values_.assign(n, 0.0f);
}

int q_layers(const StepPenalties* penalties) {
  return penalties && !penalties->empty() ? penalties->steps() + 1 : 1;
}

int q_layers(const PlanningProblem& problem) {
  const int layers = q_layers(problem.penalties);
  return problem.max_q_layers > 0 ? std::min(layers, problem.max_q_layers) : layers;
}

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kNoPlan:
      return "no_plan";
    case PlanStatus::kInvalidProblem:
      return "invalid_problem";
  }
  return "invalid_problem";
}

namespace {

// The reason a problem cannot be solved, or empty.
std::string check_problem(const PlanningProblem& p, std::size_t q_size) {
  if (!p.system) return "no transition system";
  const TransitionSystem& ts = *p.system;
  const StateId start = p.start_state();
  if (start < 0 || start >= ts.num_states()) return "start state out of range";
  for (StateId b : p.blocked) {
    if (b < 0 || b >= ts.num_states()) return "blocked state out of range";
  }
  if (p.max_steps <= 0) return "max_steps must be positive";
  if (!std::isfinite(p.blocked_reward)) return "blocked reward must be finite";
  if (p.penalties && p.penalties->num_states() != ts.num_states() && !p.penalties->empty()) {
    return "penalty table does not match the number of states";
  }
  const std::size_t layer = static_cast<std::size_t>(ts.num_states()) * ts.num_actions();
  if (q_size != 0 && q_size != layer && q_size != layer * q_layers(p)) {
    return "initial Q-table has the wrong size";
  }
  return {};
}

// `layers` copies of one layer, written once (no zero fill first: these
// tables reach tens of megabytes).
std::vector<double> replicate_layer(const std::vector<double>& one, int layers) {
  std::vector<double> out;
  reserve_table(out, one.size() * static_cast<std::size_t>(layers));
  for (int l = 0; l < layers; ++l) out.insert(out.end(), one.begin(), one.end());
  return out;
}

}  // namespace

PlanResult Planner::solve(const PlanningProblem& problem, const PlanningBudget& budget,
                          Rng& rng) const {
  return solve_from(problem, problem.initial_q, budget, rng);
}

PlanResult Planner::solve_from(const PlanningProblem& problem, std::vector<double> q,
                               const PlanningBudget& budget, Rng& rng) const {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult result;
  if (std::string why = check_problem(problem, q.size()); !why.empty()) {
    result.status = PlanStatus::kInvalidProblem;
    result.message = std::move(why);
    return result;
  }
  const TransitionSystem& ts = *problem.system;
  const std::size_t layer = static_cast<std::size_t>(ts.num_states()) * ts.num_actions();
  const int layers = q_layers(problem);
  if (q.empty()) q.assign(layer, 0.0);
  // Unavailable actions never win an argmax, whatever the initial table says.
  const std::size_t given_layers = layer == 0 ? 0 : q.size() / layer;
  for (std::size_t l = 0; l < given_layers; ++l) {
    for (StateId s = 0; s < ts.num_states(); ++s) {
      for (ActionId a = 0; a < ts.num_actions(); ++a) {
        double& v = q[l * layer + static_cast<std::size_t>(s) * ts.num_actions() + a];
        if (!ts.available(s, a)) {
          v = kUnavailableQ;
        } else if (std::isnan(v)) {
          v = 0.0;
        }
      }
    }
  }
  const bool keep = budget.keep_better_initial && capabilities().learns_from_episodes;
  // The initial table, to return if learning made it worse: of a table given
  // as one layer (copied into every time layer) that one layer is enough.
  std::vector<double> initial;
  const bool one_layer = q.size() == layer && layers > 1;
  if (one_layer) {
    result.q = replicate_layer(q, layers);
    if (keep) initial = std::move(q);
  } else {
    result.q = std::move(q);
    if (keep) initial = copy_table(result.q);
  }
  result.q_layers = layers;
  if (budget.track_greedy_return || keep) {
    result.initial_greedy_return = evaluate_greedy_return(problem, result.q);
  }
  do_solve(problem, budget, rng, result);
  double learned_return = std::numeric_limits<double>::quiet_NaN();
  if (keep) {
    // Tracking has evaluated the table after its last episode already.
    learned_return = budget.track_greedy_return && !result.episodes.empty()
                         ? result.episodes.back().greedy_return
                         : evaluate_greedy_return(problem, result.q);
    // NaN (an evaluator that failed) compares false: the learned table stays.
    if (learned_return < result.initial_greedy_return) {
      result.q = one_layer ? replicate_layer(initial, layers) : std::move(initial);
      result.kept_initial = true;
      learned_return = result.initial_greedy_return;
    }
  }
  if (result.q.size() == layer && layers > 1) {  // a stationary answer (value iteration)
    result.q = replicate_layer(result.q, layers);
  }
  if (keep) {
    result.greedy_return = learned_return;
  } else if (budget.evaluate_final_return) {
    result.greedy_return = evaluate_greedy_return(problem, result.q);
  }
  if (capabilities().learns_from_episodes) {
    if (budget.track_greedy_return) {
      result.convergence_episode =
          convergence_episode(result.initial_greedy_return, result.episodes,
                              budget.convergence_window, budget.convergence_tolerance);
    }
  } else {
    result.convergence_episode = 0;
  }
  const bool reached = greedy_path(problem, result.q, &result.plan, &result.path,
                                   &result.plan_return, &result.plan_cycles);
  if (reached) {
    result.status = PlanStatus::kOk;
  } else {
    result.status = PlanStatus::kNoPlan;
    result.message = "the greedy policy does not reach a goal within " +
                     std::to_string(problem.max_steps) + " steps";
  }
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

const std::vector<PlannerInfo>& planner_registry() {
  static const std::vector<PlannerInfo> registry = [] {
    std::vector<PlannerInfo> r = {
        {"dyna-q", "Dyna-Q: Q-learning plus planning_steps model backups per real step",
         make_dyna_q},
        {"prioritized-sweeping",
         "prioritized sweeping (Moore & Atkeson 1993): model backups by TD-error priority",
         make_prioritized_sweeping},
        {"time-expanded-dp",
         "exact backward DP over (step, state) with the person penalties (optimal reference)",
         make_time_expanded_dp},
        {"expected-sarsa", "expected SARSA: TD target is the ε-greedy expectation of Q(s',·)",
         make_expected_sarsa},
        {"q-learning", "Q-learning: off-policy TD with target max Q(s',·)", make_q_learning},
        {"sarsa", "SARSA (the paper): on-policy ε-greedy TD, target Q(s',a')", make_sarsa},
        {"value-iteration", "exact value iteration of the static problem (optimal reference)",
         make_value_iteration_planner},
    };
    std::sort(r.begin(), r.end(),
              [](const PlannerInfo& a, const PlannerInfo& b) { return a.name < b.name; });
    return r;
  }();
  return registry;
}

std::vector<std::string> planner_names() {
  std::vector<std::string> names;
  for (const PlannerInfo& info : planner_registry()) names.push_back(info.name);
  return names;
}

std::unique_ptr<Planner> make_planner(std::string_view name, const LearnerOptions& options) {
  for (const PlannerInfo& info : planner_registry()) {
    if (info.name == name) return info.factory(options);
  }
  std::string known;
  for (const PlannerInfo& info : planner_registry())
    known += (known.empty() ? "" : ", ") + info.name;
  throw InputError({}, "learner",
                   "unknown learner '" + std::string(name) + "' (known: " + known + ")");
}

LearnerOptions learner_options(const PlanningConfig& config) {
  return LearnerOptions{.alpha = config.alpha,
                        .gamma = config.gamma,
                        .epsilon = config.epsilon,
                        .epsilon_decay = config.epsilon_decay,
                        .epsilon_min = config.epsilon_min,
                        .lambda = config.lambda,
                        .planning_steps = config.planning_steps,
                        .goal_reward = config.goal_reward};
}

}  // namespace strata
