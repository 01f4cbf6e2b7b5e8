#include "strata/planning/transition_system.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "test_systems.h"

namespace strata {
namespace {

TEST(TransitionSystem, StoresSuccessorsPerPairInCsrOrder) {
  TransitionSystemBuilder b(3, 2);
  b.add(0, 1, 2, 0.25, -1.0);
  b.add(0, 1, 1, 0.75, -2.0);
  b.add(1, 0, 2, 1.0, -1.0);
  b.set_start(0);
  b.add_goal(2);
  b.add_forbidden(1);
  const TransitionSystem ts = std::move(b).build();
  EXPECT_EQ(ts.num_states(), 3);
  EXPECT_EQ(ts.num_actions(), 2);
  EXPECT_EQ(ts.num_transitions(), 3u);
  EXPECT_FALSE(ts.available(0, 0));
  ASSERT_TRUE(ts.available(0, 1));
  const auto succ = ts.successors(0, 1);
  ASSERT_EQ(succ.size(), 2u);
  EXPECT_EQ(succ[0].to, 2);
  EXPECT_DOUBLE_EQ(succ[0].probability, 0.25);
  EXPECT_DOUBLE_EQ(succ[1].reward, -2.0);
  EXPECT_DOUBLE_EQ(ts.successor_cumulative()[ts.end(0, 1) - 1], 1.0);
  ASSERT_EQ(ts.available_actions(0).size(), 1u);
  EXPECT_EQ(ts.available_actions(0)[0], 1);
  EXPECT_TRUE(ts.available_actions(2).empty());
  EXPECT_TRUE(ts.is_goal(2));
  EXPECT_TRUE(ts.is_forbidden(1));
  EXPECT_EQ(ts.state_name(1), "s1");
  EXPECT_EQ(ts.find_state("s2"), 2);
  EXPECT_EQ(ts.find_state("nope"), kNoState);
}

TEST(TransitionSystem, RejectsProbabilitiesThatDoNotSumToOne) {
  TransitionSystemBuilder b(2, 1);
  b.add(0, 0, 1, 0.5, -1.0);
  b.add(0, 0, 0, 0.4, -1.0);
  EXPECT_THROW(std::move(b).build(), std::invalid_argument);
}

TEST(TransitionSystem, RejectsOutOfRangeEntries) {
  TransitionSystemBuilder b(2, 1);
  EXPECT_THROW(b.add(0, 0, 2, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(b.add(0, 1, 1, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(b.add(0, 0, 1, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(b.set_start(5), std::invalid_argument);
}

TEST(TransitionSystem, WithStartAndGoalsCopiesTheRest) {
  const TransitionSystem grid = testing::grid_world(3);
  const StateId goals[] = {4};
  const TransitionSystem other = grid.with_start(2).with_goals(goals);
  EXPECT_EQ(other.start(), 2);
  EXPECT_TRUE(other.is_goal(4));
  EXPECT_FALSE(other.is_goal(8));
  EXPECT_EQ(other.num_transitions(), grid.num_transitions());
}

}  // namespace
}  // namespace strata
