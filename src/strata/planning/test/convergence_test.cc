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

TEST(Convergence, EpisodesToOptimumNeedsTenEpisodesInTheBand) {
  // Optimum −20, 5 %: the band is [−21, −19].
  std::vector<double> g = {-90, -20, -20, -40, -20.5};
  for (int i = 0; i < 12; ++i) g.push_back(-20);
  std::vector<EpisodeStats> c;
  for (double v : g) c.push_back({.greedy_return = v});
  EXPECT_EQ(episodes_to_optimum(-100, c, -20, 10, 0.05), 5);
  EXPECT_EQ(episodes_to_optimum(-100, c, -20, 3, 0.05), 5);
  // g_0 is the initial policy, g_1 = −90, g_2 = g_3 = −20.
  EXPECT_EQ(episodes_to_optimum(-100, c, -20, 2, 0.05), 2);
  EXPECT_EQ(episodes_to_optimum(-20, c, -20, 2, 0.05), 2);
  EXPECT_EQ(episodes_to_optimum(-20, c, -20, 1, 0.05), 0);
  EXPECT_EQ(episodes_to_optimum(-100, c, -20, 30, 0.05), -1);
  EXPECT_EQ(episodes_to_optimum(-100, c, -10, 10, 0.05), -1);
}

TEST(Convergence, ExploreConvergeEpisodeIsTheFig4Measure) {
  // Optimum −10: the 10-run mean must reach −15.
  std::vector<EpisodeStats> c;
  for (int r = 1; r <= 30; ++r) c.push_back({.total_reward = r <= 5 ? -100.0 : -12.0});
  // Runs 6..15 average −12: run 15 is the first whose last ten are all −12;
  // run 14's mean is (−100 − 9·12)/10 = −20.8.
  EXPECT_EQ(explore_converge_episode(c, -10, 10, 1.5), 15);
  EXPECT_EQ(explore_converge_episode(c, -10, 10, 1.1), -1);
  EXPECT_EQ(explore_converge_episode(std::span(c).first(9), -100, 10, 1.5), -1);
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
