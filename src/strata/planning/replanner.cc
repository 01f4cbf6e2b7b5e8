#include "strata/planning/replanner.h"

#include <algorithm>
#include <stdexcept>

#include "strata/planning/table_memory.h"

namespace strata {

bool goal_reachable(const TransitionSystem& ts, StateId from, std::span<const StateId> blocked) {
  std::vector<std::uint8_t> refused(ts.forbidden_mask().begin(), ts.forbidden_mask().end());
  for (StateId b : blocked) refused[b] = 1;
  if (refused[from]) return false;
  std::vector<std::uint8_t> seen(ts.num_states(), 0);
  std::vector<StateId> queue{from};
  seen[from] = 1;
  const auto to = ts.successor_states();
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const StateId s = queue[head];
    if (ts.is_goal(s)) return true;
    for (ActionId a : ts.available_actions(s)) {
      for (std::int32_t i = ts.begin(s, a); i < ts.end(s, a); ++i) {
        const StateId n = to[i];
        if (!refused[n] && !seen[n]) {
          seen[n] = 1;
          queue.push_back(n);
        }
      }
    }
  }
  return false;
}

Replanner::Replanner(const TransitionSystem& system, std::unique_ptr<Planner> learner,
                     const std::vector<double>& q, int max_steps, double blocked_reward)
    : Replanner(system, std::move(learner), copy_table(q), max_steps, blocked_reward) {}

Replanner::Replanner(const TransitionSystem& system, std::unique_ptr<Planner> learner,
                     std::vector<double>&& q, int max_steps, double blocked_reward)
    : system_(&system),
      learner_(std::move(learner)),
      q_(std::move(q)),
      max_steps_(max_steps),
      blocked_reward_(blocked_reward) {
  if (!learner_) throw std::invalid_argument("Replanner needs a learner");
  const std::size_t want = static_cast<std::size_t>(system.num_states()) * system.num_actions();
  if (q_.empty()) q_.assign(want, 0.0);
  if (q_.size() % want != 0) throw std::invalid_argument("Replanner: Q-table has the wrong size");
}

PlanResult Replanner::replan(const ReplanRequest& request, Rng& rng, const PlanningBudget& budget) {
  PlanResult result;
  const TransitionSystem& ts = *system_;
  if (request.current < 0 || request.current >= ts.num_states()) {
    result.status = PlanStatus::kInvalidProblem;
    result.message = "the current state is out of range";
    return result;
  }
  for (StateId b : request.newly_blocked) {
    if (b < 0 || b >= ts.num_states()) {
      result.status = PlanStatus::kInvalidProblem;
      result.message = "a blocked state is out of range";
      return result;
    }
    if (std::find(blocked_.begin(), blocked_.end(), b) == blocked_.end()) blocked_.push_back(b);
  }
  // A blocked current state is where the robot is: it stays allowed so that
  // the robot can leave it.
  std::vector<StateId> effective;
  for (StateId b : blocked_) {
    if (b != request.current) effective.push_back(b);
  }
  if (ts.is_forbidden(request.current)) {
    result.status = PlanStatus::kNoPlan;
    result.message = "the current state is forbidden";
    return result;
  }
  if (!goal_reachable(ts, request.current, effective)) {
    result.status = PlanStatus::kNoPlan;
    result.message = "no goal is reachable from the current state: blocked cells cut it off";
    return result;
  }
  PlanningProblem problem{.system = system_,
                          .start = request.current,
                          .blocked = std::move(effective),
                          .penalties = request.penalties,
                          .blocked_reward = blocked_reward_,
                          .max_steps = max_steps_,
                          .initial_q = {},
                          .greedy_evaluator = {}};
  // A table with other time layers than this request restarts from its
  // stationary (last) layer.
  const std::size_t layer = static_cast<std::size_t>(ts.num_states()) * ts.num_actions();
  std::vector<double> start_q;
  if (q_.size() != layer && q_.size() != layer * q_layers(request.penalties)) {
    start_q.assign(q_.end() - static_cast<std::ptrdiff_t>(layer), q_.end());
  } else {
    start_q = copy_table(q_);
  }
  result = learner_->solve_from(problem, std::move(start_q), budget, rng);
  if (result.status != PlanStatus::kInvalidProblem) {
    if (q_.capacity() < result.q.size())
      q_ = copy_table(result.q);
    else
      q_.assign(result.q.begin(), result.q.end());
  }
  if (result.status == PlanStatus::kNoPlan) {
    result.message = "learning within the budget found no plan: " + result.message;
  }
  return result;
}

}  // namespace strata
