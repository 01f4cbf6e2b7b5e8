#include "strata/planning/replanner.h"

#include <gtest/gtest.h>

#include "strata/core/rng.h"
#include "strata/planning/learners.h"
#include "strata/planning/value_iteration.h"
#include "test_systems.h"

namespace strata {
namespace {

TEST(Replanner, ContinuesFromTheCurrentStateAroundBlockedCells) {
  const TransitionSystem ts = testing::grid_world(4);  // goal 15
  const PlanningProblem p{.system = &ts, .max_steps = 100};
  Replanner rp(ts, make_sarsa({.alpha = 0.5, .epsilon = 0.2}), value_iteration(p, 0.99).q, 100);
  Rng rng(3);
  // From state 5 (1, 1) with the direct route's cells 6 and 9 blocked.
  const PlanResult r = rp.replan({.current = 5, .newly_blocked = {6, 9}}, rng,
                                 {.max_episodes = 200, .track_greedy_return = false});
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.path.front(), 5);
  EXPECT_EQ(r.path.back(), 15);
  for (StateId s : r.path) {
    EXPECT_NE(s, 6);
    EXPECT_NE(s, 9);
  }
  EXPECT_EQ(rp.blocked().size(), 2u);
  EXPECT_EQ(rp.q(), r.q);
}

TEST(Replanner, ReportsNoPlanWithTheReason) {
  const TransitionSystem ts = testing::grid_world(3);  // goal 8
  Replanner rp(ts, make_q_learning({}), {}, 50);
  Rng rng(1);
  const PlanResult cut = rp.replan({.current = 0, .newly_blocked = {5, 7}}, rng);
  EXPECT_EQ(cut.status, PlanStatus::kNoPlan);
  EXPECT_EQ(cut.message, "no goal is reachable from the current state: blocked cells cut it off");
  EXPECT_FALSE(goal_reachable(ts, 0, rp.blocked()));
  rp.clear_blocked();
  EXPECT_TRUE(goal_reachable(ts, 0, rp.blocked()));
  EXPECT_EQ(rp.replan({.current = 99}, rng).status, PlanStatus::kInvalidProblem);
}

}  // namespace
}  // namespace strata
