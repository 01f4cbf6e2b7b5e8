#include "strata/planning/learners.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "strata/core/error.h"
#include "strata/core/rng.h"
#include "strata/planning/value_iteration.h"
#include "test_systems.h"

namespace strata {
namespace {

class EveryPlanner : public ::testing::TestWithParam<std::string> {};

// Conformance: every registered planner finds an optimal greedy policy on a
// small deterministic grid.
TEST_P(EveryPlanner, ReachesTheOptimalGreedyPolicyOnASmallGrid) {
  const TransitionSystem ts = testing::grid_world(5);
  const PlanningProblem problem{.system = &ts, .max_steps = 200};
  const auto planner = make_planner(
      GetParam(), {.alpha = 0.5, .gamma = 0.95, .epsilon = 0.2, .epsilon_decay = 0.99});
  EXPECT_EQ(planner->name(), GetParam());
  Rng rng(11);
  const PlanResult r = planner->solve(problem, {.max_episodes = 400}, rng);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.plan.size(), 8u);
  EXPECT_DOUBLE_EQ(r.greedy_return, -8.0);
  EXPECT_DOUBLE_EQ(r.plan_return, -8.0);
  EXPECT_DOUBLE_EQ(r.greedy_return, optimal_expected_return(problem));
  EXPECT_EQ(r.path.front(), 0);
  EXPECT_EQ(r.path.back(), 24);
  if (planner->capabilities().learns_from_episodes) {
    EXPECT_EQ(r.episodes.size(), 400u);
    EXPECT_GE(r.convergence_episode, 0);
    EXPECT_GT(r.updates, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryPlanner, ::testing::ValuesIn(planner_names()));

// The time-expanded DP without penalties is value iteration (γ = 1): the
// same optimum from every start, and a greedy policy that attains it.
TEST(TimeExpandedDp, EqualsValueIterationWithoutPenalties) {
  Rng gen(5);
  const TransitionSystem ts = testing::random_mdp(40, 4, gen);
  for (StateId start : {0, 7, 19}) {
    const PlanningProblem problem{.system = &ts, .start = start, .max_steps = 400};
    const ValueIterationResult vi = value_iteration(problem, 1.0);
    Rng rng(1);
    const PlanResult dp = make_planner("time-expanded-dp")->solve(problem, {}, rng);
    EXPECT_NEAR(optimal_expected_return(problem), vi.values[start], 1e-6) << start;
    EXPECT_NEAR(dp.greedy_return, vi.values[start], 1e-6) << start;
    EXPECT_TRUE(dp.episodes.empty());
    EXPECT_EQ(dp.convergence_episode, 0);
  }
}

// With penalties its greedy policy attains the time-expanded optimum, which
// waits for a penalised state to clear where value iteration walks through it.
TEST(TimeExpandedDp, AttainsTheOptimumWithPenalties) {
  const TransitionSystem ts = testing::grid_world(4);
  StepPenalties pen(8, ts.num_states());
  for (int k = 1; k < 8; ++k) {
    for (StateId s = 0; s < ts.num_states(); ++s) {
      if (s % 4 == 1 || s / 4 == 1) pen.add(k, s, 3.0);
    }
  }
  const PlanningProblem problem{.system = &ts, .penalties = &pen, .max_steps = 60};
  Rng rng(2);
  const PlanResult dp = make_planner("time-expanded-dp")->solve(problem, {}, rng);
  ASSERT_TRUE(dp.ok()) << dp.message;
  const double optimum = optimal_expected_return(problem);
  EXPECT_NEAR(dp.greedy_return, optimum, 1e-9);
  const PlanningProblem no_persons{.system = &ts, .max_steps = 60};
  const double static_greedy = greedy_expected_return(problem, value_iteration(no_persons, 1.0).q);
  EXPECT_LT(static_greedy, optimum - 1.0);
}

// The model-based learners on a deterministic grid from zero: a few episodes suffice.
TEST(ModelBased, ReachTheOptimumWithinAFewEpisodes) {
  const TransitionSystem ts = testing::grid_world(8);
  const PlanningProblem problem{.system = &ts, .max_steps = 200, .episode_max_steps = 5000};
  for (const char* name : {"dyna-q", "prioritized-sweeping"}) {
    Rng rng(3);
    const auto planner =
        make_planner(name, {.alpha = 1.0, .gamma = 1.0, .epsilon = 0.1, .planning_steps = 50});
    const PlanResult r = planner->solve(problem, {.max_episodes = 10}, rng);
    ASSERT_TRUE(r.ok()) << name << ": " << r.message;
    EXPECT_DOUBLE_EQ(r.greedy_return, optimal_expected_return(problem)) << name;
    // The planning steps do the work: Q-learning alone is not there yet.
    Rng rng2(3);
    const PlanResult plain =
        make_planner("q-learning", {.alpha = 1.0, .gamma = 1.0, .epsilon = 0.1})
            ->solve(problem, {.max_episodes = 10}, rng2);
    EXPECT_LT(plain.greedy_return, r.greedy_return) << name;
  }
}

// episode_max_steps caps learning episodes independently of the max_steps
// horizon of the reported returns: with ε = 1 on a 6x6 grid (10 steps at
// best) the random walk needs more than 12 steps in some episode, and the
// greedy plan is still cut at max_steps.
TEST(Learners, EpisodeCapIsSeparateFromTheReturnHorizon) {
  const TransitionSystem ts = testing::grid_world(6);
  PlanningProblem problem{.system = &ts, .max_steps = 12};
  const auto planner = make_planner("sarsa", {.epsilon = 1.0});
  Rng a(3), b(3);
  const PlanResult capped = planner->solve(problem, {.max_episodes = 20}, a);
  int longest = 0;
  for (const EpisodeStats& st : capped.episodes) longest = std::max(longest, st.steps);
  EXPECT_EQ(longest, 12);
  problem.episode_max_steps = 400;
  const PlanResult longer = planner->solve(problem, {.max_episodes = 20}, b);
  longest = 0;
  for (const EpisodeStats& st : longer.episodes) longest = std::max(longest, st.steps);
  EXPECT_GT(longest, 12);
  EXPECT_LE(longest, 400);
  EXPECT_LE(longer.plan.size(), 12u);
}

// max_q_layers = 1 learns one stationary table even with person penalties.
TEST(Learners, MaxQLayersCapsTheTimeLayers) {
  const TransitionSystem ts = testing::grid_world(4);
  StepPenalties pen(4, ts.num_states());
  pen.add(2, 1, 5.0);
  PlanningProblem problem{.system = &ts, .penalties = &pen, .max_steps = 50};
  Rng rng(1);
  EXPECT_EQ(q_layers(problem), 5);
  problem.max_q_layers = 1;
  EXPECT_EQ(q_layers(problem), 1);
  const PlanResult r = make_planner("sarsa")->solve(problem, {.max_episodes = 30}, rng);
  EXPECT_EQ(r.q_layers, 1);
  EXPECT_EQ(r.q.size(), static_cast<std::size_t>(ts.num_states()) * ts.num_actions());
}

TEST(Learners, SameSeedGivesTheSameCurve) {
  const TransitionSystem ts = testing::grid_world(6);
  const PlanningProblem problem{.system = &ts, .max_steps = 300};
  for (const char* name : {"sarsa", "q-learning", "expected-sarsa"}) {
    const auto planner = make_planner(name, {.epsilon = 0.2, .lambda = 0.5});
    Rng a(5), b(5), c(6);
    const PlanResult ra = planner->solve(problem, {.max_episodes = 50}, a);
    const PlanResult rb = planner->solve(problem, {.max_episodes = 50}, b);
    const PlanResult rc = planner->solve(problem, {.max_episodes = 50}, c);
    ASSERT_EQ(ra.episodes.size(), rb.episodes.size());
    bool differs = false;
    for (std::size_t i = 0; i < ra.episodes.size(); ++i) {
      EXPECT_EQ(ra.episodes[i].total_reward, rb.episodes[i].total_reward) << name;
      EXPECT_EQ(ra.episodes[i].steps, rb.episodes[i].steps) << name;
      differs = differs || ra.episodes[i].steps != rc.episodes[i].steps;
    }
    EXPECT_EQ(ra.q, rb.q) << name;
    EXPECT_TRUE(differs) << name << ": another seed should give another curve";
  }
}

// Σ with one more action that no state has: the learners then take their
// general loop instead of the one for the paper's five primitives.
TransitionSystem with_unavailable_action(const TransitionSystem& ts) {
  TransitionSystemBuilder b(ts.num_states(), ts.num_actions() + 1);
  for (StateId s = 0; s < ts.num_states(); ++s) {
    for (ActionId a : ts.available_actions(s)) {
      for (const Successor& e : ts.successors(s, a)) b.add(s, a, e.to, e.probability, e.reward);
    }
    if (ts.is_goal(s)) b.add_goal(s);
  }
  b.set_start(ts.start());
  return std::move(b).build(1e-9);
}

// The five-primitive loop keeps the argmax of every row as it updates Q; the
// general loop takes it from the row each step. Both must make the same
// choices and draws, ties included (a zero table is all ties).
TEST(Learners, FivePrimitiveLoopMatchesTheGeneralLoop) {
  Rng build(11);
  const TransitionSystem five = testing::random_mdp(40, 5, build);
  const TransitionSystem six = with_unavailable_action(five);
  for (const char* name : {"sarsa", "q-learning", "expected-sarsa"}) {
    const auto planner = make_planner(name, {.alpha = 0.3, .epsilon = 0.2, .epsilon_decay = 0.97});
    Rng a(3), b(3);
    const PlanResult r5 =
        planner->solve({.system = &five, .max_steps = 200}, {.max_episodes = 40}, a);
    const PlanResult r6 =
        planner->solve({.system = &six, .max_steps = 200}, {.max_episodes = 40}, b);
    ASSERT_EQ(r5.episodes.size(), r6.episodes.size()) << name;
    for (std::size_t i = 0; i < r5.episodes.size(); ++i) {
      EXPECT_EQ(r5.episodes[i].steps, r6.episodes[i].steps) << name << " episode " << i;
      EXPECT_EQ(r5.episodes[i].total_reward, r6.episodes[i].total_reward) << name;
    }
    for (StateId s = 0; s < five.num_states(); ++s) {
      for (ActionId act = 0; act < 5; ++act) {
        EXPECT_EQ(r5.q[static_cast<std::size_t>(s) * 5 + act],
                  r6.q[static_cast<std::size_t>(s) * 6 + act])
            << name << " Q(" << s << ", " << act << ")";
      }
    }
    EXPECT_EQ(a.next_u64(), b.next_u64()) << name << ": the loops drew differently";
  }
}

TEST(Learners, StaticInitialisationConvergesAtOnce) {
  const TransitionSystem ts = testing::grid_world(6);
  PlanningProblem problem{.system = &ts, .max_steps = 300};
  problem.initial_q = value_iteration(problem, 0.99).q;
  Rng rng(2);
  const PlanResult r = make_planner("sarsa", {.alpha = 0.1, .epsilon = 0.05})
                           ->solve(problem, {.max_episodes = 30}, rng);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.convergence_episode, 0);
  EXPECT_DOUBLE_EQ(r.initial_greedy_return, -10.0);
  EXPECT_DOUBLE_EQ(r.greedy_return, -10.0);
}

// A corridor 0 … n−1 (goal n−1), actions right and left, −1 per move and
// −1 for bumping into the left end.
TransitionSystem corridor(int n) {
  TransitionSystemBuilder b(n, 2);
  b.set_action_name(0, "right");
  b.set_action_name(1, "left");
  for (StateId s = 0; s + 1 < n; ++s) {
    b.add(s, 0, s + 1, 1.0, -1.0);
    b.add(s, 1, s > 0 ? s - 1 : 0, 1.0, -1.0);
  }
  b.set_start(0);
  b.add_goal(n - 1);
  return std::move(b).build();
}

// Zero is optimistic when every reward is negative: SARSA from a zero table
// explores every pair once and still converges on a corridor within a
// bounded number of episodes; the static solution converges at once.
TEST(Learners, ZeroAndStaticInitialisationConvergeOnACorridor) {
  const TransitionSystem ts = corridor(12);
  PlanningProblem problem{.system = &ts, .max_steps = 100, .episode_max_steps = 5000};
  const LearnerOptions options{.alpha = 0.3, .gamma = 0.99, .epsilon = 0.1};
  const PlanningBudget budget{.max_episodes = 150};
  Rng a(21), b(21);
  const PlanResult zero = make_planner("sarsa", options)->solve(problem, budget, a);
  problem.initial_q = value_iteration(problem, options.gamma).q;
  const PlanResult warm = make_planner("sarsa", options)->solve(problem, budget, b);
  ASSERT_TRUE(zero.ok()) << zero.message;
  EXPECT_DOUBLE_EQ(zero.greedy_return, -11.0);
  EXPECT_GE(zero.convergence_episode, 1);
  EXPECT_LE(zero.convergence_episode, 100);
  EXPECT_EQ(warm.convergence_episode, 0);
  EXPECT_DOUBLE_EQ(warm.greedy_return, -11.0);
}

// With a time-indexed penalty the static solution is no longer optimal, but
// learning from it still pays off: over a set of seeds it converges sooner
// and its greedy return is better at equal episodes than learning from zero.
// The initialisation is the ε-greedy fixed point of the static problem:
// SARSA's targets agree with it where no penalty intervenes, whereas from Q*
// every visited pair first sinks to its ε-greedy value below the unvisited
// ones and the greedy policy wanders meanwhile.
TEST(Learners, StaticInitialisationPaysOffWithAPenalty) {
  const TransitionSystem ts = testing::grid_world(5);
  StepPenalties pen(8, ts.num_states());
  for (int k = 1; k < 8; ++k) pen.add(k, 2, 20.0);  // a person stands on (2, 0)
  pen.add(3, 7, 20.0);                              // and passes (2, 1) at step 3
  PlanningProblem problem{
      .system = &ts, .penalties = &pen, .max_steps = 100, .episode_max_steps = 2000};
  PlanningProblem without = problem;
  without.penalties = nullptr;
  const double optimum = optimal_expected_return(problem);
  EXPECT_DOUBLE_EQ(optimum, -8.0);  // another route is as short as the static one
  const LearnerOptions options{.alpha = 0.2, .gamma = 0.99, .epsilon = 0.1};
  const auto sarsa = make_planner("sarsa", options);
  const PlanningBudget budget{.max_episodes = 100};
  const std::vector<double> soft = soft_value_iteration(without, options.gamma, options.epsilon).q;
  const std::vector<double> optimal = value_iteration(without, options.gamma).q;
  // Per initialisation: seeds converged, sum of convergence episodes (the
  // budget for a run that did not), sum of greedy returns after 10 and 20 episodes.
  struct Tally {
    int converged = 0, episodes = 0;
    double after10 = 0.0, after20 = 0.0;
  };
  auto run = [&](const std::vector<double>& init) {
    Tally t;
    problem.initial_q = init;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      Rng rng(seed);
      const PlanResult r = sarsa->solve(problem, budget, rng);
      t.converged += r.convergence_episode >= 0;
      t.episodes += r.convergence_episode >= 0 ? r.convergence_episode : budget.max_episodes;
      t.after10 += r.episodes[9].greedy_return;
      t.after20 += r.episodes[19].greedy_return;
    }
    return t;
  };
  const Tally zero = run({}), warm = run(soft), from_q_star = run(optimal);
  EXPECT_EQ(warm.converged, 10);
  EXPECT_EQ(zero.converged, 0);
  EXPECT_LT(warm.episodes, zero.episodes);
  EXPECT_GT(warm.after10, zero.after10);
  EXPECT_GT(warm.after20, zero.after20);
  EXPECT_LE(warm.episodes, from_q_star.episodes);
}

TEST(Learners, TimeLayersLetTheLearnerWaitForAPerson) {
  // A corridor 0-1-2 (goal 2) where entering 1 at step 1 costs 50: the
  // optimum bumps into the wall once (−10) and then goes (−2): −12.
  TransitionSystemBuilder b(3, 2);  // 0 = right, 1 = left
  b.add(0, 0, 1, 1.0, -1.0);
  b.add(0, 1, 0, 1.0, -10.0);
  b.add(1, 0, 2, 1.0, -1.0);
  b.add(1, 1, 0, 1.0, -1.0);
  b.add_goal(2);
  const TransitionSystem ts = std::move(b).build();
  StepPenalties pen(4, 3);
  pen.add(1, 1, 50.0);
  const PlanningProblem problem{.system = &ts, .penalties = &pen, .max_steps = 20};
  EXPECT_DOUBLE_EQ(optimal_expected_return(problem), -12.0);
  Rng rng(4);
  const PlanResult r = make_planner("q-learning", {.alpha = 0.5, .gamma = 1.0, .epsilon = 0.3})
                           ->solve(problem, {.max_episodes = 300}, rng);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.q_layers, 5);
  EXPECT_EQ(r.q.size(), 5u * 3 * 2);
  EXPECT_DOUBLE_EQ(r.greedy_return, -12.0);
  ASSERT_EQ(r.plan.size(), 3u);
  EXPECT_EQ(r.plan[0], 1);
}

}  // namespace
}  // namespace strata
