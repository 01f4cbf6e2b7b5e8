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

TEST(Convergence, FirstEpisodeFromWhichTheMovingMeanStaysInTheBand) {
  const auto c = curve({-90, -40, -21, -20, -20, -20, -20, -20, -20, -20, -20, -20, -20, -20, -20,
                        -20, -20, -20, -20});
  // Window 3, band 2 % of 20 = 0.4: the mean of (−21, −20, −20) is −20.33,
  // inside; of (−40, −21, −20) it is outside: converged at episode 5.
  EXPECT_EQ(convergence_episode(-100, c, 3, 0.02), 5);
  // A one-episode spike late in the run does not undo it.
  auto spiky = c;
  spiky[15].greedy_return = -20.9;
  EXPECT_EQ(convergence_episode(-100, spiky, 3, 0.02), 5);
  // Too few episodes after the convergence point for the window.
  EXPECT_EQ(convergence_episode(-100, c, 16, 0.02), -1);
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
