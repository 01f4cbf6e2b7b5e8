#include "strata/planning/abstraction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "strata/core/error.h"
#include "strata/planning/value_iteration.h"
#include "strata/scenario/scenario.h"

namespace strata {
namespace {

// A 3 m x 2 m room (0.05 m cells) with a 0.4 m box in the middle.
OccupancyGrid small_room() {
  OccupancyGrid g(60, 40, 0.05);
  for (int iy = 16; iy < 24; ++iy) {
    for (int ix = 26; ix < 34; ++ix) g.set(ix, iy, CellState::kOccupied);
  }
  return g;
}

AbstractionParams small_params() {
  return {.cell_size_m = 0.25,
          .heading_bins = 8,
          .primitive_time_s = 1.0,
          .speed_factor_m_s = 0.25,
          .turn_rate_factor_rad_s = std::numbers::pi,
          .integration_dt_s = 0.1,
          .position_samples = 3,
          .heading_samples = 2};
}

// The scenario's planning block with issue 3's grid Σ.
AbstractionParams grid_params(const PlanningConfig& c) {
  AbstractionParams p = AbstractionParams::from(c);
  p.kind = "grid";
  return p;
}

RobotParams small_robot() {
  RobotParams r;
  r.radius_m = 0.2;
  return r;
}

TEST(Abstraction, StatesAreDrivableCellsTimesHeadings) {
  const DistanceField df(small_room());
  const Abstraction ab(df, small_robot(), small_params());
  EXPECT_EQ(ab.columns(), 12);
  EXPECT_EQ(ab.rows(), 8);
  EXPECT_EQ(ab.system().num_states(), ab.num_drivable_cells() * 8);
  EXPECT_EQ(ab.system().num_actions(), 5);
  for (StateId s = 0; s < ab.system().num_states(); ++s) {
    EXPECT_TRUE(df.disc_is_free(ab.state_center(s), 0.2));
  }
  // A pose maps to its cell and heading bin; off-map poses to nothing.
  const StateId s = ab.state_of({1.1, 0.6, std::numbers::pi / 2 + 0.1});
  ASSERT_NE(s, kNoState);
  EXPECT_EQ(ab.heading_of_state(s), 2);
  EXPECT_NEAR(ab.state_center(s).x(), 1.125, 1e-12);
  EXPECT_NEAR(ab.state_center(s).y(), 0.625, 1e-12);
  EXPECT_EQ(ab.state_of({-1.0, 0.5, 0.0}), kNoState);
  EXPECT_EQ(ab.nearest_state({-1.0, 0.625, 0.0}), ab.state_of({0.375, 0.625, 0.0}));
}

TEST(Abstraction, SuccessorsAgreeWithDirectSimulationOfTheAutomaton) {
  const DistanceField df(small_room());
  const Abstraction ab(df, small_robot(), small_params());
  const TransitionSystem& ts = ab.system();
  int checked = 0;
  for (StateId s = 0; s < ts.num_states(); s += 7) {
    const std::vector<Pose2> samples = ab.sample_poses(s);
    for (ActionId a = 0; a < ts.num_actions(); ++a) {
      // Direct simulation: the z1 flow step by step from every sample pose.
      std::map<std::pair<StateId, double>, int> counts;
      for (const Pose2& p : samples) {
        RobotState x(p.x, p.y, p.phi);
        bool hit = false;
        for (int i = 0; i < ab.substeps(); ++i) {
          x = robot_flow(RobotLocation::kZ1, x, ab.input(a), ab.substep_s());
          hit = hit || df.clearance(Vec2(x[0], x[1]), 0.2) < 0;
        }
        const StateId end = ab.state_of({x[0], x[1], x[2]});
        if (hit || end == kNoState) {
          ++counts[{s, -10.0}];
        } else {
          ++counts[{end, -1.0}];
        }
      }
      std::map<std::pair<StateId, double>, double> expected;
      for (const auto& [key, n] : counts) {
        expected[key] = static_cast<double>(n) / samples.size();
      }
      std::map<std::pair<StateId, double>, double> actual;
      for (const Successor& x : ts.successors(s, a)) actual[{x.to, x.reward}] += x.probability;
      ASSERT_EQ(actual.size(), expected.size()) << "state " << s << " action " << a;
      for (const auto& [key, p] : expected) {
        EXPECT_NEAR(actual[key], p, 1e-12) << "state " << s << " action " << a;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(Abstraction, ObstacleHitsGiveMinusTenAndNoMovement) {
  const DistanceField df(small_room());
  const Abstraction ab(df, small_robot(), small_params());
  // Just below the top wall, facing it (φ = 0 is +y): every sample of
  // `forward` ends with the disc in the wall.
  const StateId s = ab.state_of({1.125, 1.625, 0.0});
  ASSERT_NE(s, kNoState);
  const auto succ = ab.system().successors(s, 0);
  ASSERT_EQ(succ.size(), 1u);
  EXPECT_EQ(succ[0].to, s);
  EXPECT_DOUBLE_EQ(succ[0].reward, -10.0);
  EXPECT_DOUBLE_EQ(succ[0].probability, 1.0);
  // Turning in place never hits and always costs −1.
  for (const Successor& x : ab.system().successors(s, 1)) {
    EXPECT_DOUBLE_EQ(x.reward, -1.0);
    EXPECT_EQ(ab.cell_of_state(x.to), ab.cell_of_state(s));
    EXPECT_EQ(ab.heading_of_state(x.to), 1);
  }
  // The continuous check agrees.
  EXPECT_TRUE(ab.simulate({1.125, 1.625, 0.0}, 0).hit);
}

TEST(Abstraction, ReferenceTrajectoryIntegratesThePrimitives) {
  const DistanceField df(small_room());
  const Abstraction ab(df, small_robot(), small_params());
  const ActionId plan[] = {0, 1, 0};
  const auto y = reference_trajectory(ab, {0.5, 0.5, 0.0}, plan);
  ASSERT_EQ(y.size(), 3u * ab.substeps() + 1);
  EXPECT_NEAR(y[10][1], 0.75, 1e-12);                  // one second forward at 0.25 m/s along +y
  EXPECT_NEAR(y[20][2], std::numbers::pi / 4, 1e-12);  // then π/4 clockwise
  EXPECT_NEAR(y[30][0], 0.5 + 0.25 * std::sin(std::numbers::pi / 4), 1e-12);
}

TEST(Abstraction, GroundedGreedyPlanReachesTheGoal) {
  const DistanceField df(small_room());
  const Abstraction ab(df, small_robot(), small_params());
  const Pose2 start{0.375, 0.375, 0.0};
  const auto goals = ab.states_near({2.6, 1.6}, 0.2);
  ASSERT_FALSE(goals.empty());
  const TransitionSystem ts = ab.system().with_start(ab.state_of(start)).with_goals(goals);
  const PlanningProblem problem{.system = &ts, .max_steps = 100};
  const auto vi = value_iteration(problem, 0.99);
  const GroundedPlan plan = ground_greedy_plan(ab, problem, vi.q, start);
  ASSERT_TRUE(plan.reached_goal) << plan.message;
  EXPECT_EQ(plan.poses.size(), plan.actions.size() + 1);
  EXPECT_TRUE(ts.is_goal(plan.states.back()));
  EXPECT_DOUBLE_EQ(plan.total_reward, -static_cast<double>(plan.actions.size()));
}

// From this pose (one a campaign met: the robot pushed against the
// kitchenette, grounded from its cell's centre with its heading 38° off the
// bin's centre), following the static policy cycles between two turns at
// (4.30, 3.69); the search behind ground_greedy_plan still finds a plan.
TEST(Abstraction, GroundedPlanSearchesWhenTheGreedyWalkCycles) {
  const Scenario sc = builtin_kitchen();
  const Abstraction ab(sc.distance_field, sc.robot, grid_params(sc.planning));
  const TransitionSystem ts = ab.system().with_goals(
      ab.states_near(sc.find_place("table")->approach.position(), sc.planning.goal_radius_m));
  const PlanningProblem problem{.system = &ts, .max_steps = 300};
  const Pose2 start{1.925, 4.725, 3.81204};
  const GroundedPlan plan =
      ground_greedy_plan(ab, problem, value_iteration(problem, 0.99).q, start);
  ASSERT_TRUE(plan.reached_goal) << plan.message;
  ASSERT_EQ(plan.poses.size(), plan.actions.size() + 1);
  ASSERT_EQ(plan.states.size(), plan.poses.size());
  EXPECT_TRUE(ts.is_goal(plan.states.back()));
  EXPECT_LE(plan.actions.size(), 30u);
  std::set<StateId> seen;
  for (std::size_t i = 0; i < plan.actions.size(); ++i) {
    const PrimitiveOutcome o = ab.simulate(plan.poses[i], plan.actions[i]);
    EXPECT_FALSE(o.hit) << "action " << i;
    EXPECT_EQ(o.state, plan.states[i + 1]);
    EXPECT_NEAR(o.end.x, plan.poses[i + 1].x, 1e-12);
    EXPECT_NEAR(o.end.y, plan.poses[i + 1].y, 1e-12);
    EXPECT_TRUE(seen.insert(plan.states[i]).second) << "state " << plan.states[i] << " twice";
  }
  EXPECT_DOUBLE_EQ(plan.total_reward, -static_cast<double>(plan.actions.size()));
}

TEST(Abstraction, KitchenGridGivesThePapersSizes) {
  const Scenario sc = builtin_kitchen();
  const Abstraction ab(sc.distance_field, sc.robot, grid_params(sc.planning));
  EXPECT_GE(ab.system().num_states(), 800);
  EXPECT_LE(ab.system().num_states(), 1500);
  const Place* from = sc.find_place("kitchenette");
  const Place* to = sc.find_place("table");
  ASSERT_TRUE(from && to);
  const TransitionSystem ts =
      ab.system()
          .with_start(ab.nearest_state(from->approach))
          .with_goals(ab.states_near(to->approach.position(), sc.planning.goal_radius_m));
  const PlanningProblem problem{.system = &ts, .max_steps = 300};
  std::vector<ActionId> plan;
  std::vector<StateId> path;
  ASSERT_TRUE(greedy_path(problem, value_iteration(problem, 0.99).q, &plan, &path));
  EXPECT_GE(plan.size(), 15u);
  EXPECT_LE(plan.size(), 30u);
}

TEST(Abstraction, RejectsBadParameters) {
  const DistanceField df(small_room());
  AbstractionParams p = small_params();
  p.heading_bins = 0;
  EXPECT_THROW(Abstraction(df, small_robot(), p), std::invalid_argument);
  RobotParams huge;
  huge.radius_m = 5.0;
  EXPECT_THROW(Abstraction(df, huge, small_params()), InputError);
  // More states than the cap (a 0.01 m cell on the kitchen): refused before
  // anything large is allocated.
  const Scenario kitchen = builtin_kitchen();
  AbstractionParams fine = grid_params(kitchen.planning);
  fine.cell_size_m = 0.01;
  try {
    Abstraction too_big(kitchen.distance_field, kitchen.robot, fine);
    FAIL() << "built " << too_big.system().num_states() << " states";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "planning.cell_size_m");
    EXPECT_NE(e.message().find("more than 1000000"), std::string::npos) << e.message();
  }
}

Abstraction kitchen_lattice(const Scenario& sc) {
  return Abstraction(sc.distance_field, sc.robot, AbstractionParams::from(sc.planning),
                     lattice_seeds(sc.robot_start, sc.places));
}

// The default Σ: the lattice grown by the primitives from the places.
TEST(Lattice, KitchenHasThePapersSizesAndOneSuccessorPerPair) {
  const Scenario sc = builtin_kitchen();
  ASSERT_EQ(sc.planning.abstraction, "lattice");
  const Abstraction ab = kitchen_lattice(sc);
  ASSERT_TRUE(ab.is_lattice());
  const TransitionSystem& sys = ab.system();
  EXPECT_GE(sys.num_states(), 800);
  EXPECT_LE(sys.num_states(), 1500);
  for (StateId s = 0; s < sys.num_states(); ++s) {
    ASSERT_EQ(sys.available_actions(s).size(), 5u);
    for (ActionId a = 0; a < 5; ++a) {
      const auto succ = sys.successors(s, a);
      ASSERT_EQ(succ.size(), 1u) << "state " << s << " action " << a;
      EXPECT_DOUBLE_EQ(succ[0].probability, 1.0);
      // A hit stays and costs −10; every other primitive moves and costs −1
      // (the merge tolerances lie below every primitive's displacement).
      if (succ[0].reward == -10.0) {
        EXPECT_EQ(succ[0].to, s);
        EXPECT_TRUE(ab.simulate(ab.representative(s), a).hit);
      } else {
        EXPECT_DOUBLE_EQ(succ[0].reward, -1.0);
        EXPECT_NE(succ[0].to, s);
        // The end pose lies within the merge tolerances of its state.
        const PrimitiveOutcome o = ab.simulate(ab.representative(s), a);
        EXPECT_FALSE(o.hit);
        const Pose2 r = ab.representative(succ[0].to);
        EXPECT_LE((o.end.position() - r.position()).norm(), sc.planning.merge_distance_m + 1e-9);
        EXPECT_LE(std::abs(wrap_angle(o.end.phi - r.phi)), sc.planning.merge_heading_rad + 1e-9);
      }
    }
    EXPECT_TRUE(sc.distance_field.disc_is_free(ab.state_center(s), sc.robot.radius_m));
  }
  // Every seed is a state (the robot's start is state 0).
  EXPECT_EQ(ab.state_of(sc.robot_start), 0);
  for (const Place& p : sc.places) {
    const StateId s = ab.state_of(p.approach);
    ASSERT_NE(s, kNoState) << p.name;
    EXPECT_LE((ab.state_center(s) - p.approach.position()).norm(), 0.25);
  }
  const Place* from = sc.find_place("kitchenette");
  const Place* to = sc.find_place("table");
  ASSERT_TRUE(from && to);
  const TransitionSystem ts =
      sys.with_start(ab.nearest_state(from->approach))
          .with_goals(ab.states_near(to->approach.position(), sc.planning.goal_radius_m));
  const PlanningProblem problem{.system = &ts, .max_steps = 300};
  std::vector<ActionId> plan;
  std::vector<StateId> path;
  const auto vi = value_iteration(problem, 1.0);
  ASSERT_TRUE(greedy_path(problem, vi.q, &plan, &path));
  EXPECT_GE(plan.size(), 10u);
  EXPECT_LE(plan.size(), 30u);
  EXPECT_DOUBLE_EQ(optimal_expected_return(problem), -static_cast<double>(plan.size()));
  // Grounded from the place's pose, the plan reaches the goal and stays near
  // the representatives.
  const GroundedPlan g = ground_greedy_plan(ab, problem, vi.q, from->approach);
  ASSERT_TRUE(g.reached_goal) << g.message;
  EXPECT_LE(ab.grounding_error(g), 2 * sc.planning.merge_distance_m);
}

TEST(Lattice, BuiltTwiceIsIdentical) {
  const Scenario sc = builtin_kitchen();
  const Abstraction a = kitchen_lattice(sc), b = kitchen_lattice(sc);
  ASSERT_EQ(a.system().num_states(), b.system().num_states());
  ASSERT_EQ(a.system().num_transitions(), b.system().num_transitions());
  for (StateId s = 0; s < a.system().num_states(); ++s) {
    EXPECT_EQ(a.representative(s).x, b.representative(s).x);
    EXPECT_EQ(a.representative(s).y, b.representative(s).y);
    EXPECT_EQ(a.representative(s).phi, b.representative(s).phi);
  }
  const auto ta = a.system().successor_states(), tb = b.system().successor_states();
  EXPECT_TRUE(std::equal(ta.begin(), ta.end(), tb.begin(), tb.end()));
  const auto ra = a.system().successor_rewards(), rb = b.system().successor_rewards();
  EXPECT_TRUE(std::equal(ra.begin(), ra.end(), rb.begin(), rb.end()));
}

// The kitchenette → table leg on the kitchen lattice.
TransitionSystem kitchen_leg(const Abstraction& ab, const Scenario& sc) {
  return ab.system()
      .with_start(ab.nearest_state(sc.find_place("kitchenette")->approach))
      .with_goals(
          ab.states_near(sc.find_place("table")->approach.position(), sc.planning.goal_radius_m));
}

// On the lattice the sweeps start from the breadth-first shortest paths:
// the same table to the last bit as plain sweeps from zero, in one sweep.
TEST(Lattice, ShortestPathStartEqualsPlainSweeps) {
  const Scenario sc = builtin_kitchen();
  const Abstraction ab = kitchen_lattice(sc);
  const TransitionSystem ts = kitchen_leg(ab, sc);
  const PlanningProblem problem{.system = &ts, .max_steps = 300};
  for (const double gamma : {1.0, 0.99, 0.9}) {
    const ValueIterationResult fast = value_iteration(problem, gamma);
    const ValueIterationResult plain = value_iteration_by_sweeps(problem, gamma);
    ASSERT_TRUE(fast.converged);
    ASSERT_TRUE(plain.converged);
    EXPECT_EQ(fast.iterations, 1) << "gamma " << gamma;
    EXPECT_GT(plain.iterations, 5) << "gamma " << gamma;
    ASSERT_EQ(fast.q.size(), plain.q.size());
    int differ = 0;
    for (std::size_t i = 0; i < fast.q.size(); ++i) differ += fast.q[i] != plain.q[i];
    EXPECT_EQ(differ, 0) << "gamma " << gamma;
    EXPECT_TRUE(std::equal(fast.values.begin(), fast.values.end(), plain.values.begin()));
  }
}

// The optimum's shortcuts (the shortest path without penalties, the
// induction over the states within reach) against the induction over all.
TEST(Lattice, OptimalReturnShortcutsEqualFullInduction) {
  const Scenario sc = builtin_kitchen();
  const Abstraction ab = kitchen_lattice(sc);
  const TransitionSystem ts = kitchen_leg(ab, sc);
  PlanningProblem problem{.system = &ts, .max_steps = 300};
  EXPECT_EQ(optimal_expected_return(problem), optimal_expected_return_by_induction(problem));
  // A horizon shorter than the shortest path: no shortcut applies.
  problem.max_steps = 5;
  EXPECT_EQ(optimal_expected_return(problem), optimal_expected_return_by_induction(problem));
  // Penalties on the states of the static plan at the steps it would be there.
  problem.max_steps = 300;
  std::vector<ActionId> plan;
  std::vector<StateId> path;
  ASSERT_TRUE(greedy_path(problem, value_iteration(problem, 1.0).q, &plan, &path));
  StepPenalties pen(40, ts.num_states());
  for (std::size_t k = 1; k < path.size(); ++k) pen.add(static_cast<int>(k), path[k], 10.0);
  problem.penalties = &pen;
  const double with_persons = optimal_expected_return(problem);
  EXPECT_EQ(with_persons, optimal_expected_return_by_induction(problem));
  EXPECT_LT(with_persons, -static_cast<double>(plan.size()));
  // A blocked state on the plan.
  problem.penalties = nullptr;
  problem.blocked = {path[path.size() / 2]};
  EXPECT_EQ(optimal_expected_return(problem), optimal_expected_return_by_induction(problem));
}

TEST(Lattice, NeedsAFreeSeed) {
  const DistanceField df(small_room());
  AbstractionParams p = small_params();
  p.kind = "lattice";
  EXPECT_THROW(Abstraction(df, small_robot(), p), InputError);
  const Pose2 in_box[] = {{1.5, 1.0, 0.0}};
  EXPECT_THROW(Abstraction(df, small_robot(), p, in_box), InputError);
  const Pose2 free[] = {{0.5, 0.5, 0.0}};
  const Abstraction ab(df, small_robot(), p, free);
  EXPECT_GT(ab.system().num_states(), 10);
  EXPECT_EQ(ab.state_of({0.5, 0.5, 0.0}), 0);
  p.kind = "hexagon";
  EXPECT_THROW(Abstraction(df, small_robot(), p, free), std::invalid_argument);
}

}  // namespace
}  // namespace strata
