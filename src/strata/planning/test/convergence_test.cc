#include "strata/planning/convergence.h"

#include <gtest/gtest.h>

#include <sstream>

namespace strata {
namespace {

std::vector<EpisodeStats> curve(std::initializer_list<double> greedy) {
  std::vector<EpisodeStats> out;
  for (double g : greedy) out.push_back({.total_reward = g - 1, .steps = 3, .greedy_return = g});
  return out;
}

TEST(Convergence, FirstEpisodeFromWhichTheGreedyReturnStaysInTheBand) {
  const auto c = curve({-90, -40, -21, -20, -20, -20.3, -20, -20, -20, -20, -20, -20, -20, -20});
  // Band: 2 % of 20 = 0.4; from episode 3 on (−21 is outside, −20.3 inside).
  EXPECT_EQ(convergence_episode(-100, c, 10, 0.02), 4);
  // With a 12-episode window the 11 remaining episodes are not enough.
  EXPECT_EQ(convergence_episode(-100, c, 12, 0.02), -1);
  // Already converged before learning.
  EXPECT_EQ(convergence_episode(-20, curve({-20, -20}), 10, 0.02), 0);
  EXPECT_EQ(convergence_episode(-20, {}, 10, 0.02), 0);
}

TEST(Convergence, LearningCurveCsv) {
  std::ostringstream out;
  write_learning_curve_csv(out, curve({-5, -4}));
  EXPECT_EQ(
      out.str(),
      "episode,return,steps,reached_goal,epsilon,greedy_return\n1,-6,3,0,0,-5\n2,-5,3,0,0,-4\n");
}

}  // namespace
}  // namespace strata
