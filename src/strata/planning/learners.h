#pragma once
/// @file
/// The planners of the registry (planner.h).
///
/// Temporal-difference learners (Sutton & Barto ch. 6), ε-greedy behaviour
/// with random tie-breaking, after each step from s with a to s' with reward r:
///   sarsa           Q(s,a) += α [r + γ Q(s',a') − Q(s,a)]   (a' the next ε-greedy action; the
///   paper) q-learning      Q(s,a) += α [r + γ max_b Q(s',b) − Q(s,a)] expected-sarsa  Q(s,a) += α
///   [r + γ E_ε-greedy Q(s',·) − Q(s,a)]
/// and Q(s,a) += α [r − Q(s,a)] when s' is a goal. With λ > 0 the same TD
/// error δ updates every pair on the eligibility trace, Q += α·δ·e, with
/// replacing traces e(s,a) = 1 on a visit and e ← γλ·e per step (Sutton &
/// Barto ch. 12); Q-learning cuts the trace after an exploratory action
/// (Watkins). Traces below 1e-3 are dropped, so a step touches a bounded number of pairs.
/// value-iteration returns Q* of the static problem (persons' penalties are not part of its model).
/// The episode loops do not allocate.

#include <memory>

#include "strata/planning/planner.h"

namespace strata {

std::unique_ptr<Planner> make_sarsa(const LearnerOptions& options);
std::unique_ptr<Planner> make_q_learning(const LearnerOptions& options);
std::unique_ptr<Planner> make_expected_sarsa(const LearnerOptions& options);
std::unique_ptr<Planner> make_value_iteration_planner(const LearnerOptions& options);
/// time_expanded_dp.cc, dyna_q.cc, prioritized_sweeping.cc (see their heads).
std::unique_ptr<Planner> make_time_expanded_dp(const LearnerOptions& options);
std::unique_ptr<Planner> make_dyna_q(const LearnerOptions& options);
std::unique_ptr<Planner> make_prioritized_sweeping(const LearnerOptions& options);

}  // namespace strata
