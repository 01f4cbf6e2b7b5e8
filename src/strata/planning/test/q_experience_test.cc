#include "strata/planning/q_experience.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace strata {
namespace {

TEST(QExperience, StoresAndReloadsAQTable) {
  ExperienceStore store(":memory:");
  const std::vector<double> q = {1.5, -2.0, -std::numeric_limits<double>::infinity(), 0.0};
  store_q_table(store, "k", 2, 2, q);
  const auto back = load_q_table(store, "k", 2, 2);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(*back, q);
  EXPECT_FALSE(load_q_table(store, "k", 4, 1).has_value());  // other dimensions
  EXPECT_FALSE(load_q_table(store, "other", 2, 2).has_value());
  EXPECT_EQ(store.count_blobs(kQTableKind), 1);
}

// Found by the store_record fuzz target: a stored NaN was handed to the learner.
TEST(QExperience, ATableWithNaNOrPlusInfinityIsRefused) {
  ExperienceStore store(":memory:");
  for (const double poison :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    store_q_table(store, "k", 2, 1, std::vector<double>{-1.0, poison});
    EXPECT_FALSE(load_q_table(store, "k", 2, 1).has_value()) << poison;
  }
}

TEST(QExperience, KeyDependsOnMapRobotGoalAndParameters) {
  OccupancyGrid g(10, 10, 0.1);
  RobotParams robot;
  AbstractionParams params;
  const StateId goals[] = {3, 1};
  const StateId same_goals[] = {1, 3};
  const StateId other_goals[] = {2};
  const std::string key = q_table_key(g, robot, params, goals);
  EXPECT_EQ(key.rfind("q1-", 0), 0u);
  EXPECT_EQ(key, q_table_key(g, robot, params, same_goals));
  EXPECT_NE(key, q_table_key(g, robot, params, other_goals));
  RobotParams wide = robot;
  wide.radius_m = 0.5;
  EXPECT_NE(key, q_table_key(g, wide, params, goals));
  AbstractionParams finer = params;
  finer.cell_size_m = 0.2;
  EXPECT_NE(key, q_table_key(g, robot, finer, goals));
  OccupancyGrid walled = g;
  walled.set(5, 5, CellState::kOccupied);
  EXPECT_NE(key, q_table_key(walled, robot, params, goals));
}

}  // namespace
}  // namespace strata
