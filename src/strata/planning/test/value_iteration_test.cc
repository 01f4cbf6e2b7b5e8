#include "strata/planning/value_iteration.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "strata/core/rng.h"
#include "test_systems.h"

namespace strata {
namespace {

// V^π for a deterministic stationary policy: (I − γ P_π) V = r_π on the
// non-goal states, V = 0 in goals.
Eigen::VectorXd policy_values(const TransitionSystem& ts, const std::vector<ActionId>& policy,
                              double gamma) {
  const int n = ts.num_states();
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd r = Eigen::VectorXd::Zero(n);
  for (StateId s = 0; s < n; ++s) {
    if (ts.is_goal(s) || policy[s] < 0) continue;
    for (const Successor& x : ts.successors(s, policy[s])) {
      r[s] += x.probability * x.reward;
      if (!ts.is_goal(x.to)) a(s, x.to) -= gamma * x.probability;
    }
  }
  return a.partialPivLu().solve(r);
}

TEST(ValueIteration, EqualsBruteForceOverAllPoliciesOnRandomMdps) {
  Rng rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const TransitionSystem ts = testing::random_mdp(5, 3, rng);
    const double gamma = 0.9;
    const PlanningProblem problem{.system = &ts};
    const ValueIterationResult vi = value_iteration(problem, gamma, 1e-13);
    ASSERT_TRUE(vi.converged);
    // Enumerate every deterministic stationary policy.
    std::vector<ActionId> policy(ts.num_states(), -1);
    Eigen::VectorXd best = Eigen::VectorXd::Constant(ts.num_states(), -1e300);
    std::function<void(StateId)> enumerate = [&](StateId s) {
      if (s == ts.num_states()) {
        best = best.cwiseMax(policy_values(ts, policy, gamma));
        return;
      }
      if (ts.available_actions(s).empty()) {
        policy[s] = -1;
        enumerate(s + 1);
        return;
      }
      for (ActionId a : ts.available_actions(s)) {
        policy[s] = a;
        enumerate(s + 1);
      }
    };
    enumerate(0);
    for (StateId s = 0; s < ts.num_states(); ++s) {
      EXPECT_NEAR(vi.values[s], best[s], 1e-8) << "trial " << trial << " state " << s;
    }
  }
}

TEST(ValueIteration, QIsConsistentWithValues) {
  Rng rng(3);
  const TransitionSystem ts = testing::random_mdp(6, 2, rng);
  const PlanningProblem problem{.system = &ts};
  const ValueIterationResult vi = value_iteration(problem, 0.95, 1e-13);
  for (StateId s = 0; s < ts.num_states(); ++s) {
    if (ts.is_goal(s)) continue;
    double best = -1e300;
    for (ActionId a : ts.available_actions(s)) best = std::max(best, vi.q[s * 2 + a]);
    EXPECT_NEAR(best, vi.values[s], 1e-9);
    for (ActionId a = 0; a < 2; ++a) {
      if (!ts.available(s, a)) {
        EXPECT_EQ(vi.q[s * 2 + a], kUnavailableQ);
      }
    }
  }
}

TEST(ValueIteration, GridShortestPath) {
  const TransitionSystem ts = testing::grid_world(4);
  const PlanningProblem problem{.system = &ts, .max_steps = 50};
  const ValueIterationResult vi = value_iteration(problem, 1.0);
  EXPECT_TRUE(vi.converged);
  EXPECT_DOUBLE_EQ(vi.values[0], -6.0);
  EXPECT_DOUBLE_EQ(optimal_expected_return(problem), -6.0);
  EXPECT_DOUBLE_EQ(greedy_expected_return(problem, vi.q), -6.0);
  std::vector<ActionId> plan;
  std::vector<StateId> path;
  double ret = 0;
  ASSERT_TRUE(greedy_path(problem, vi.q, &plan, &path, &ret));
  EXPECT_EQ(plan.size(), 6u);
  EXPECT_EQ(path.back(), 15);
  EXPECT_DOUBLE_EQ(ret, -6.0);
}

// A greedy walk that loops stops where it repeats, and its return still
// counts every step of the horizon.
TEST(GreedyPath, StopsWhereALoopRepeats) {
  TransitionSystemBuilder b(3, 1);
  b.add(0, 0, 1, 1.0, -1.0);
  b.add(1, 0, 0, 1.0, -1.0);
  b.set_start(0);
  b.add_goal(2);  // never reached
  const TransitionSystem ts = std::move(b).build();
  const PlanningProblem problem{.system = &ts, .max_steps = 1000000};
  const std::vector<double> q(3, 0.0);
  std::vector<ActionId> plan;
  std::vector<StateId> path;
  double ret = 0;
  bool cycles = false;
  EXPECT_FALSE(greedy_path(problem, q, &plan, &path, &ret, &cycles));
  EXPECT_TRUE(cycles);
  EXPECT_EQ(path, (std::vector<StateId>{0, 1, 0}));
  EXPECT_EQ(plan.size(), 2u);
  EXPECT_DOUBLE_EQ(ret, -1000000.0);

  // The grid's optimal walk never repeats a state.
  const TransitionSystem grid = testing::grid_world(4);
  const PlanningProblem gp{.system = &grid, .max_steps = 50};
  EXPECT_TRUE(greedy_path(gp, value_iteration(gp, 1.0).q, &plan, &path, &ret, &cycles));
  EXPECT_FALSE(cycles);
}

TEST(ValueIteration, BlockedStatesAreRefused) {
  // 3 x 3 grid, block the middle column except the top: the path goes around.
  const TransitionSystem ts = testing::grid_world(3);
  const PlanningProblem problem{.system = &ts, .blocked = {1, 4}, .max_steps = 50};
  const ValueIterationResult vi = value_iteration(problem, 1.0);
  EXPECT_DOUBLE_EQ(vi.values[0], -4.0);  // up, up, right, right
  const PlanningProblem walled{.system = &ts, .blocked = {1, 4, 7}, .max_steps = 20};
  EXPECT_LT(optimal_expected_return(walled), -19.0);  // never arrives
}

TEST(ValueIteration, TimeExpandedOptimumAvoidsPenalties) {
  // 1 x 4 corridor would be 3 steps; a 2-row grid lets the robot dodge a
  // penalty on cell (1, 0) at step 1 by going up first.
  const TransitionSystem ts = testing::grid_world(2);  // start 0, goal 3
  StepPenalties pen(5, ts.num_states());
  pen.add(1, 1, 100.0);  // (x=1, y=0) is occupied at step 1
  pen.add(1, 2, 100.0);  // and (x=0, y=1) too: one step has to be waited out
  const PlanningProblem problem{.system = &ts, .penalties = &pen, .max_steps = 10};
  const PlanningProblem free_problem{.system = &ts, .max_steps = 10};
  EXPECT_DOUBLE_EQ(optimal_expected_return(free_problem), -2.0);
  // Best: bump into the wall once (stay, −10), then two moves: −12.
  EXPECT_DOUBLE_EQ(optimal_expected_return(problem), -12.0);
}

// Stochastic Σ: no shortest-path start, the same sweeps; the induction over
// the states within reach equals the one over all states.
TEST(ValueIteration, ShortcutsEqualThePlainMethodsOnRandomMdps) {
  Rng rng(21);
  for (int trial = 0; trial < 20; ++trial) {
    const TransitionSystem ts = testing::random_mdp(12, 3, rng);
    StepPenalties pen(6, ts.num_states());
    for (int k = 0; k < 6; ++k) pen.add(k, static_cast<StateId>(rng.uniform_index(12)), 3.0);
    PlanningProblem problem{.system = &ts, .max_steps = 15};
    const ValueIterationResult a = value_iteration(problem, 0.9),
                               b = value_iteration_by_sweeps(problem, 0.9);
    EXPECT_EQ(a.q, b.q);
    EXPECT_EQ(optimal_expected_return(problem), optimal_expected_return_by_induction(problem));
    problem.penalties = &pen;
    EXPECT_EQ(optimal_expected_return(problem), optimal_expected_return_by_induction(problem));
  }
  // A deterministic grid: the shortest-path start and the shortcut apply.
  const TransitionSystem grid = testing::grid_world(6);
  const PlanningProblem gp{.system = &grid, .max_steps = 50};
  const ValueIterationResult fast = value_iteration(gp, 0.95),
                             plain = value_iteration_by_sweeps(gp, 0.95);
  EXPECT_EQ(fast.q, plain.q);
  EXPECT_EQ(fast.iterations, 1);
  EXPECT_EQ(optimal_expected_return(gp), -10.0);
  EXPECT_EQ(optimal_expected_return_by_induction(gp), -10.0);
}

// The soft fixed point is the value of the ε-greedy policy it defines: V_ε
// solves (I − γ P_π) V = r_π for π(a|s) = (1−ε)·[a greedy] + ε/|A(s)|, and it
// lies below V*.
TEST(SoftValueIteration, IsTheValueOfItsEpsilonGreedyPolicy) {
  Rng rng(13);
  for (int trial = 0; trial < 20; ++trial) {
    const TransitionSystem ts = testing::random_mdp(6, 3, rng);
    const double gamma = 0.9, epsilon = 0.2;
    const PlanningProblem problem{.system = &ts};
    const ValueIterationResult soft = soft_value_iteration(problem, gamma, epsilon, 1e-13);
    const ValueIterationResult opt = value_iteration(problem, gamma, 1e-13);
    ASSERT_TRUE(soft.converged);
    const int n = ts.num_states();
    Eigen::MatrixXd a = Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd r = Eigen::VectorXd::Zero(n);
    for (StateId s = 0; s < n; ++s) {
      const auto actions = ts.available_actions(s);
      if (ts.is_goal(s) || actions.empty()) continue;
      const ActionId greedy = greedy_action(ts, soft.q, s);
      for (ActionId act : actions) {
        const double w =
            epsilon / static_cast<double>(actions.size()) + (act == greedy ? 1.0 - epsilon : 0.0);
        for (const Successor& x : ts.successors(s, act)) {
          r[s] += w * x.probability * x.reward;
          if (!ts.is_goal(x.to)) a(s, x.to) -= gamma * w * x.probability;
        }
      }
    }
    const Eigen::VectorXd v = a.partialPivLu().solve(r);
    for (StateId s = 0; s < n; ++s) {
      EXPECT_NEAR(soft.values[s], v[s], 1e-8) << "trial " << trial << " state " << s;
      EXPECT_LE(soft.values[s], opt.values[s] + 1e-9);
    }
  }
}

TEST(SoftValueIteration, EpsilonZeroIsValueIteration) {
  const TransitionSystem ts = testing::grid_world(4);
  const PlanningProblem problem{.system = &ts};
  EXPECT_EQ(soft_value_iteration(problem, 0.95, 0.0).q, value_iteration(problem, 0.95).q);
}

}  // namespace
}  // namespace strata
