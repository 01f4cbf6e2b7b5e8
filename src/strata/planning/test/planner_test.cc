#include "strata/planning/planner.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "strata/core/error.h"
#include "strata/core/rng.h"
#include "test_systems.h"

namespace strata {
namespace {

TEST(Planner, RegistryIsSortedAndRejectsUnknownNames) {
  const auto names = planner_names();
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  EXPECT_EQ(names.size(), 4u);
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

}  // namespace
}  // namespace strata
