#pragma once
/// @file
/// Replanning for the executive (SPEC §3: a new plan after control
/// infeasibility, a blocked reference or a large deviation): from the current
/// state, with the cells the control layer reports blocked and updated person
/// penalties, continue learning from the current Q-table and return a plan
/// quickly, or `no_plan` with the reason.

#include <memory>
#include <span>
#include <vector>

#include "strata/planning/planner.h"

namespace strata {

class Rng;

struct ReplanRequest {
  StateId current = kNoState;
  /// Newly blocked states (added to the ones blocked before).
  std::vector<StateId> newly_blocked{};
  /// Person penalties indexed from now (step 0 = the current state); borrowed, optional.
  const StepPenalties* penalties = nullptr;
};

class Replanner {
 public:
  /// `system` is borrowed and must outlive the replanner; q is the table to
  /// continue from (empty: zero). Throws std::invalid_argument on a null
  /// learner or a Q-table of the wrong size.
  Replanner(const TransitionSystem& system, std::unique_ptr<Planner> learner,
            std::vector<double>&& q, int max_steps, double blocked_reward = -10.0);
  /// The same from a copy of q.
  Replanner(const TransitionSystem& system, std::unique_ptr<Planner> learner,
            const std::vector<double>& q, int max_steps, double blocked_reward = -10.0);

  /// Learns within `budget` (by default at most 100 episodes or 50 ms) from
  /// the current Q and returns the greedy plan. no_plan reasons: the current
  /// state is blocked or forbidden; no goal is reachable from it (the blocked
  /// states cut it off); the learned greedy policy does not reach a goal.
  /// The Q-table is kept for the next call.
  PlanResult replan(const ReplanRequest& request, Rng& rng,
                    const PlanningBudget& budget = {.max_episodes = 100,
                                                    .max_wall_time_s = 0.05,
                                                    .track_greedy_return = false,
                                                    .evaluate_final_return = false});

  const std::vector<double>& q() const { return q_; }
  const std::vector<StateId>& blocked() const { return blocked_; }
  void clear_blocked() { blocked_.clear(); }

 private:
  const TransitionSystem* system_;
  std::unique_ptr<Planner> learner_;
  std::vector<double> q_;
  std::vector<StateId> blocked_;
  int max_steps_;
  double blocked_reward_;
};

/// Is some goal reachable from `from` through transitions of positive
/// probability, avoiding forbidden and `blocked` states?
bool goal_reachable(const TransitionSystem& system, StateId from, std::span<const StateId> blocked);

}  // namespace strata
