#include "strata/planning/planner.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "strata/core/error.h"
#include "strata/core/rng.h"
#include "strata/planning/value_iteration.h"
#include "test_systems.h"

namespace strata {
namespace {

TEST(Planner, RegistryIsSortedAndRejectsUnknownNames) {
  const auto names = planner_names();
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  EXPECT_EQ(names.size(), 7u);
  EXPECT_THROW(make_planner("monte-carlo"), InputError);
}

TEST(Planner, InvalidProblemsAreReportedNotThrown) {
  const TransitionSystem ts = testing::grid_world(3);
  Rng rng(1);
  const auto sarsa = make_planner("sarsa");
  EXPECT_EQ(sarsa->solve({}, {}, rng).status, PlanStatus::kInvalidProblem);
  PlanningProblem bad{.system = &ts, .start = 42};
  EXPECT_EQ(sarsa->solve(bad, {}, rng).status, PlanStatus::kInvalidProblem);
  PlanningProblem wrong_q{.system = &ts, .initial_q = {1.0, 2.0}};
  const PlanResult r = sarsa->solve(wrong_q, {}, rng);
  EXPECT_EQ(r.status, PlanStatus::kInvalidProblem);
  EXPECT_EQ(r.message, "initial Q-table has the wrong size");
}

TEST(Planner, StepPenaltiesAndTimeLayers) {
  StepPenalties pen(3, 4);
  pen.add(1, 2, 5.0);
  pen.add(1, 2, 1.5);
  EXPECT_DOUBLE_EQ(pen.at(1, 2), 6.5);
  EXPECT_DOUBLE_EQ(pen.at(0, 2), 0.0);
  EXPECT_DOUBLE_EQ(pen.at(7, 2), 0.0);  // beyond the table: free
  EXPECT_EQ(q_layers(nullptr), 1);
  EXPECT_EQ(q_layers(&pen), 4);
  EXPECT_EQ(q_layer_offset(0, 4, 10, 2), 0u);
  EXPECT_EQ(q_layer_offset(2, 4, 10, 2), 40u);
  EXPECT_EQ(q_layer_offset(9, 4, 10, 2), 60u);  // the stationary last layer
  EXPECT_STREQ(to_string(PlanStatus::kNoPlan), "no_plan");
}

TEST(Planner, KeepsTheInitialTableWhenLearningEndsWorse) {
  const TransitionSystem ts = testing::grid_world(4);
  PlanningProblem problem{.system = &ts, .max_steps = 50};
  problem.initial_q = value_iteration(problem, 1.0).q;  // optimal: learning cannot improve it
  // α = 1 on the targets of a uniformly random policy: the table ends as
  // the last noisy samples, and its greedy policy is worse than Q*'s.
  const auto sarsa = make_planner("sarsa", {.alpha = 1.0, .gamma = 1.0, .epsilon = 1.0});
  PlanningBudget raw{.max_episodes = 30, .keep_better_initial = false};
  Rng rng_raw(3);
  const PlanResult learned = sarsa->solve(problem, raw, rng_raw);
  ASSERT_LT(learned.greedy_return, learned.initial_greedy_return);
  EXPECT_FALSE(learned.kept_initial);

  PlanningBudget keep = raw;
  keep.keep_better_initial = true;
  Rng rng_keep(3);
  const PlanResult kept = sarsa->solve(problem, keep, rng_keep);
  EXPECT_TRUE(kept.kept_initial);
  EXPECT_EQ(kept.q, problem.initial_q);
  EXPECT_DOUBLE_EQ(kept.greedy_return, kept.initial_greedy_return);
  EXPECT_DOUBLE_EQ(kept.greedy_return, -6.0);  // 3 + 3 moves on the 4 x 4 grid
  EXPECT_EQ(kept.plan.size(), 6u);
  // The curve is the learner's, the same as without the option.
  ASSERT_EQ(kept.episodes.size(), learned.episodes.size());
  for (std::size_t e = 0; e < kept.episodes.size(); ++e) {
    EXPECT_EQ(kept.episodes[e].total_reward, learned.episodes[e].total_reward);
  }
}

}  // namespace
}  // namespace strata
