#include "strata/control/mpc_problem.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "strata/control/mpc_derivatives.h"
#include "test_problems.h"

namespace strata {
namespace {

TEST(MpcProblem, EvaluateIsTheAutomatonsSimulation) {
  MpcProblem p = test::straight_problem();
  p.robot.slow_radius_m = 1.2;  // the robot, 2 m from the person, enters the circle at step 10
  p.persons.push_back(test::standing_person(Vec2(0.0, 2.0), p.horizon()));
  std::vector<RobotInput> u(10, RobotInput(1.0, 0.2));
  std::vector<RobotState> x(11);
  std::vector<RobotLocation> z(11);
  const MpcEvaluation ev = evaluate(p, u, x, z);
  RobotState xs = p.x0;
  RobotLocation zs = p.z0;
  double cost = 0.0;
  for (int j = 0; j < 10; ++j) {
    xs = robot_flow(zs, xs, u[static_cast<std::size_t>(j)], 0.1);
    const Vec2 q(0.0, 2.0);
    zs =
        (xs.head<2>() - q).norm() < p.robot.slow_radius_m ? RobotLocation::kZ2 : RobotLocation::kZ1;
    cost += (xs - p.reference[static_cast<std::size_t>(j)]).squaredNorm();
    EXPECT_EQ(z[static_cast<std::size_t>(j + 1)], zs);
  }
  EXPECT_NEAR((x[10] - xs).norm(), 0.0, 1e-12);
  EXPECT_NEAR(ev.cost, cost, 1e-9);
  // The robot enters the slow circle inside the horizon: z2 appears in the prediction.
  EXPECT_EQ(z[10], RobotLocation::kZ2);
  EXPECT_EQ(z[1], RobotLocation::kZ1);
}

TEST(MpcProblem, WorstViolationNamesKindPersonAndStep) {
  MpcProblem p = test::straight_problem();
  p.persons.push_back(test::standing_person(Vec2(5.0, 5.0), p.horizon()));
  p.persons.push_back(test::standing_person(Vec2(0.0, 0.9), p.horizon()));
  p.previous_input = RobotInput(1.0, 0.0);  // already driving: no rate violation
  std::vector<RobotInput> u(10, RobotInput(1.0, 0.0));
  const MpcEvaluation ev = evaluate(p, u, {}, {});
  EXPECT_EQ(ev.worst.kind, ConstraintKind::kPerson);
  EXPECT_EQ(ev.worst.person, 1);
  // Position after j steps: 0.1·j (z1) until within r_slow; the closest step violates most.
  EXPECT_GT(ev.worst.step, 0);
  EXPECT_GT(ev.max_violation, 0.2);
}

TEST(MpcProblem, NaNInStateOrPredictionIsInvalid) {
  MpcProblem p = test::straight_problem();
  EXPECT_EQ(validate_problem(p), "");
  MpcProblem bad = p;
  bad.x0[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(validate_problem(bad), "non-finite robot state");
  bad = p;
  bad.persons.push_back(test::standing_person(Vec2(1.0, 1.0), p.horizon()));
  bad.persons[0].positions[3][0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(validate_problem(bad), "non-finite person prediction");
  bad = p;
  bad.reference.pop_back();
  EXPECT_EQ(validate_problem(bad), "reference must have H entries");
}

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(LimitInputRate, MovesEachComponentByAtMostADtThenClampsToTheBounds) {
  RobotParams r;
  r.accel_limit_m_s2 = 1.0;
  r.turn_accel_limit_rad_s2 = 2.0;
  // 0.1 s: at most 0.1 m/s and 0.2 rad/s per step.
  RobotInput u = limit_input_rate(r, RobotInput(0.5, 0.0), RobotInput(1.0, -1.0), 0.1);
  EXPECT_DOUBLE_EQ(u[0], 0.6);
  EXPECT_DOUBLE_EQ(u[1], -0.2);
  u = limit_input_rate(r, RobotInput(0.5, 0.0), RobotInput(0.55, 0.1), 0.1);
  EXPECT_DOUBLE_EQ(u[0], 0.55);  // within the step: as wanted
  EXPECT_DOUBLE_EQ(u[1], 0.1);
  // The bounds win over the rate: from 0.95 towards 3 stops at speed_max.
  u = limit_input_rate(r, RobotInput(0.95, 0.0), RobotInput(3.0, 0.0), 0.1);
  EXPECT_DOUBLE_EQ(u[0], r.speed_max_m_s);
  // Infinite limits: the paper's model, the wanted input clamped to the bounds.
  r.accel_limit_m_s2 = r.turn_accel_limit_rad_s2 = kInf;
  EXPECT_FALSE(r.has_rate_limit());
  u = limit_input_rate(r, RobotInput(1.0, 1.0), RobotInput(-5.0, 0.3), 0.1);
  EXPECT_DOUBLE_EQ(u[0], r.speed_min_m_s);
  EXPECT_DOUBLE_EQ(u[1], 0.3);
}

TEST(MpcProblem, EvaluateCountsAnInputRateViolation) {
  MpcProblem p = test::straight_problem();
  p.previous_input = RobotInput(0.5, 0.0);
  std::vector<RobotInput> u(10, RobotInput(0.5, 0.0));
  EXPECT_LE(evaluate(p, u, {}, {}).max_violation, 1e-6);
  EXPECT_TRUE(inputs_within_bounds(p, u));
  u[4] = RobotInput(0.5, 0.7);  // a jump of 0.7 rad/s in 0.1 s, then back: 2π/3·0.1 allowed
  const MpcEvaluation ev = evaluate(p, u, {}, {});
  EXPECT_EQ(ev.worst.kind, ConstraintKind::kInputRate);
  EXPECT_EQ(ev.worst.step, 4);
  EXPECT_NEAR(ev.max_violation, 0.7 - p.robot.turn_accel_limit_rad_s2 * 0.1, 1e-12);
  EXPECT_FALSE(inputs_within_bounds(p, u));
  EXPECT_STREQ(to_string(ConstraintKind::kInputRate), "input_rate");
  // The first input is bound by the applied one.
  u.assign(10, RobotInput(0.0, 0.0));
  EXPECT_EQ(evaluate(p, u, {}, {}).worst.kind, ConstraintKind::kInputRate);
  EXPECT_EQ(evaluate(p, u, {}, {}).worst.step, 0);
  // Without limits none of this is a violation.
  p.robot.accel_limit_m_s2 = p.robot.turn_accel_limit_rad_s2 = kInf;
  EXPECT_EQ(evaluate(p, u, {}, {}).max_violation, 0.0);
  EXPECT_TRUE(inputs_within_bounds(p, u));
}

TEST(MpcProblem, BrakingFallbackDeceleratesAtTheLimits) {
  MpcProblem p = test::straight_problem();
  p.previous_input = RobotInput(0.85, -0.5);
  const auto u = braking_fallback(p);
  ASSERT_EQ(u.size(), 10u);
  EXPECT_TRUE(inputs_within_bounds(p, u));
  const double dv = p.robot.accel_limit_m_s2 * 0.1, dw = p.robot.turn_accel_limit_rad_s2 * 0.1;
  for (std::size_t j = 0; j < u.size(); ++j) {
    const double jj = static_cast<double>(j + 1);
    EXPECT_NEAR(u[j][0], std::max(0.85 - jj * dv, 0.0), 1e-12) << j;
    EXPECT_NEAR(u[j][1], std::min(-0.5 + jj * dw, 0.0), 1e-12) << j;
  }
  EXPECT_EQ(u.back(), RobotInput(0.0, 0.0));  // 0.85 m/s stops within 9 steps
  p.robot.accel_limit_m_s2 = p.robot.turn_accel_limit_rad_s2 = kInf;
  for (const RobotInput& v : braking_fallback(p)) EXPECT_EQ(v, RobotInput(0.0, 0.0));
}

TEST(MpcProblem, GuessesAreRateFeasible) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    MpcProblem p = test::random_problem(seed);
    Rng rng(seed + 100);
    p.previous_input = RobotInput(rng.uniform(-0.2, 1.0), rng.uniform(-1.0, 1.0));
    std::vector<RobotInput> guess(10), shifted(10), previous;
    reference_guess(p, guess);
    EXPECT_TRUE(inputs_within_bounds(p, guess)) << seed;
    for (int j = 0; j < 10; ++j) {
      previous.emplace_back(rng.uniform(-0.2, 1.0), rng.uniform(-1.0, 1.0));  // anything
    }
    shift_inputs(p, previous, shifted);
    EXPECT_TRUE(inputs_within_bounds(p, shifted)) << seed;
    // A rate-feasible sequence is left as it is.
    std::vector<RobotInput> again = guess;
    make_rate_feasible(p, again);
    EXPECT_EQ(again, guess);
  }
}

// With infinite limits the helpers are the paper's: the bound-clamped
// feed-forward, the clamped shift, standing still, and evaluate() without a
// rate term — checked against those definitions bit for bit.
TEST(MpcProblem, InfiniteLimitsAreThePapersModelBitForBit) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    MpcProblem p = test::random_problem(seed);
    p.robot.accel_limit_m_s2 = p.robot.turn_accel_limit_rad_s2 = kInf;
    Rng rng(seed + 200);
    p.previous_input = RobotInput(rng.uniform(-0.2, 1.0), rng.uniform(-1.0, 1.0));
    const RobotInput lo = p.robot.input_min(), hi = p.robot.input_max();
    std::vector<RobotInput> guess(10), previous, shifted(10);
    reference_guess(p, guess);
    RobotState prev = p.x0;
    for (int j = 0; j < 10; ++j) {
      const RobotState& y = p.reference[static_cast<std::size_t>(j)];
      const Vec2 d = y.head<2>() - prev.head<2>();
      const RobotInput ff((std::sin(prev[2]) * d[0] + std::cos(prev[2]) * d[1]) / 0.1,
                          wrap_angle(y[2] - prev[2]) / 0.1);
      EXPECT_EQ(guess[static_cast<std::size_t>(j)], RobotInput(ff.cwiseMax(lo).cwiseMin(hi)));
      prev = y;
    }
    for (int j = 0; j < 10; ++j) previous.emplace_back(rng.uniform(-1, 2), rng.uniform(-2, 2));
    shift_inputs(p, previous, shifted);
    for (std::size_t j = 0; j < 10; ++j) {
      EXPECT_EQ(shifted[j],
                RobotInput(previous[std::min<std::size_t>(j + 1, 9)].cwiseMax(lo).cwiseMin(hi)));
    }
    for (const RobotInput& v : braking_fallback(p)) EXPECT_EQ(v, RobotInput(0.0, 0.0));
    // evaluate(): the same numbers whatever the applied input (ρ = 0).
    std::vector<RobotInput> u(10);
    for (RobotInput& v : u) v = RobotInput(rng.uniform(-0.2, 1.0), rng.uniform(-1.0, 1.0));
    const MpcEvaluation a = evaluate(p, u, {}, {});
    MpcProblem q = p;
    q.previous_input = RobotInput(-0.2, 1.0);
    const MpcEvaluation b = evaluate(q, u, {}, {});
    EXPECT_EQ(a.cost, b.cost);
    EXPECT_EQ(a.max_violation, b.max_violation);
    EXPECT_EQ(a.worst.kind, b.worst.kind);
    EXPECT_NE(a.worst.kind, ConstraintKind::kInputRate);
  }
}

TEST(MpcProblem, BrakingFallbackIsWithinBounds) {
  MpcProblem p = test::straight_problem();
  p.robot.speed_min_m_s = 0.1;  // zero outside the bounds: nearest bound
  p.previous_input = RobotInput(0.1, 0.0);
  const auto u = braking_fallback(p);
  ASSERT_EQ(u.size(), 10u);
  EXPECT_TRUE(inputs_within_bounds(p, u));
  EXPECT_DOUBLE_EQ(u[0][0], 0.1);
  EXPECT_DOUBLE_EQ(u[0][1], 0.0);
}

// Analytic derivatives against central finite differences, with the
// location sequence held fixed as the solvers do.
TEST(MpcDerivatives, MatchFiniteDifferences) {
  OccupancyGrid grid(120, 120, 0.05, GridOrigin{-3.0, -3.0, 0.0});
  for (int ix = 70; ix < 90; ++ix) {
    for (int iy = 60; iy < 75; ++iy) grid.set(ix, iy, CellState::kOccupied);
  }
  const DistanceField map(grid);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    MpcProblem p = test::random_problem(seed);
    p.config.input_rate_weight = 0.3;
    p.config.heading_weight = 0.7;
    p.has_goal = true;
    p.goal.center = Vec2(0.5, 1.0);
    p.map = &map;
    const int h = p.horizon(), n = 2 * h;
    Rng rng(seed + 100);
    std::vector<RobotInput> u(static_cast<std::size_t>(h));
    for (auto& ui : u) ui = RobotInput(rng.uniform(0.0, 1.0), rng.uniform(-1.0, 1.0));
    std::vector<RobotState> x(static_cast<std::size_t>(h) + 1);
    std::vector<RobotLocation> z(static_cast<std::size_t>(h) + 1);
    evaluate(p, u, x, z);
    Eigen::MatrixXd s(3 * h, n);
    input_sensitivities(p, x, z, u, s);
    Eigen::VectorXd grad(n), cgrad(n);
    cost_gradient(p, x, u, s, grad);

    // Simulate with the fixed locations z.
    auto sim = [&](const std::vector<RobotInput>& uu, std::vector<RobotState>& xx) {
      xx[0] = p.x0;
      for (int j = 0; j < h; ++j) {
        xx[static_cast<std::size_t>(j + 1)] =
            robot_flow(z[static_cast<std::size_t>(j)], xx[static_cast<std::size_t>(j)],
                       uu[static_cast<std::size_t>(j)], p.config.dt_s);
      }
    };
    Eigen::VectorXd dummy(n);
    const double eps = 1e-6;
    std::vector<RobotState> xp(x.size()), xm(x.size());
    for (int i = 0; i < n; ++i) {
      auto up = u, um = u;
      up[static_cast<std::size_t>(i / 2)][i % 2] += eps;
      um[static_cast<std::size_t>(i / 2)][i % 2] -= eps;
      sim(up, xp);
      sim(um, xm);
      for (int j = 0; j < h; ++j) {
        const RobotState fd =
            (xp[static_cast<std::size_t>(j + 1)] - xm[static_cast<std::size_t>(j + 1)]) / (2 * eps);
        for (int r = 0; r < 3; ++r) EXPECT_NEAR(s(3 * j + r, i), fd[r], 1e-6);
      }
      const double jp = cost_gradient(p, xp, up, s, dummy);
      const double jm = cost_gradient(p, xm, um, s, dummy);
      EXPECT_NEAR(grad[i], (jp - jm) / (2 * eps), 1e-5 * (1.0 + std::abs(grad[i])));
      for (int l = 0; l < p.num_constraints(); ++l) {
        constraint_gradient(p, x, s, l, cgrad);
        const double cp = constraint_value(p, xp, l, nullptr, nullptr, nullptr, nullptr);
        const double cm = constraint_value(p, xm, l, nullptr, nullptr, nullptr, nullptr);
        EXPECT_NEAR(cgrad[i], (cp - cm) / (2 * eps), 1e-5) << "constraint " << l << " input " << i;
      }
    }
  }
}

// The grid's answer is a superset of the brute-force one and misses nothing.
TEST(DiscGrid, QueryFindsEveryDiscWhosePathComesNear) {
  Rng rng(11);
  std::vector<PredictedDisc> discs;
  for (int i = 0; i < 200; ++i) {
    PredictedDisc d;
    Vec2 q(rng.uniform(-10.0, 10.0), rng.uniform(-8.0, 8.0));
    const Vec2 v(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5));
    for (int j = 0; j <= 10; ++j) d.positions.push_back(q + 0.1 * j * v);
    discs.push_back(d);
  }
  DiscGrid grid;
  grid.build(discs, 1.0);
  std::vector<int> found;
  for (int k = 0; k < 50; ++k) {
    const Vec2 c(rng.uniform(-12.0, 12.0), rng.uniform(-10.0, 10.0));
    const double r = rng.uniform(0.1, 4.0);
    found.clear();
    grid.query(c, r, found);
    EXPECT_TRUE(std::is_sorted(found.begin(), found.end()));
    for (int i = 0; i < 200; ++i) {
      bool near = false;
      for (const Vec2& q : discs[static_cast<std::size_t>(i)].positions) {
        near = near || (q - c).norm() <= r;
      }
      if (near) {
        EXPECT_TRUE(std::binary_search(found.begin(), found.end(), i)) << "disc " << i;
      }
    }
    EXPECT_LT(found.size(), 200u);  // a query reads its cells, not every disc
  }
}

// Dropping the discs the robot cannot reach leaves the solution unchanged
// (issue 19: constraints only for persons that can come near the robot).
class KeepReachable : public ::testing::TestWithParam<bool> {};

TEST_P(KeepReachable, DropsOnlyDiscsThatCannotMatter) {
  Rng rng(3);
  MpcProblem p = test::straight_problem();
  const bool limited = GetParam();
  if (!limited) p.robot.accel_limit_m_s2 = p.robot.turn_accel_limit_rad_s2 = kInf;
  p.previous_input = RobotInput(0.3, 0.0);
  // How far the robot can get in j steps (the speed it can have by then).
  auto reach = [&](int j) {
    double r = 0.0;
    for (int k = 0; k < j; ++k) {
      r += 0.1 * (limited ? std::min(p.robot.speed_max_m_s,
                                     0.3 + (k + 1) * 0.1 * p.robot.accel_limit_m_s2)
                          : p.robot.speed_max_m_s);
    }
    return r;
  };
  for (int i = 0; i < 60; ++i) {
    PredictedDisc d;
    Vec2 q(rng.uniform(-8.0, 8.0), rng.uniform(-8.0, 8.0));
    if (q.norm() < 1.0) q *= 1.0 / q.norm();
    const Vec2 v(rng.uniform(-1.2, 1.2), rng.uniform(-1.2, 1.2));
    for (int j = 0; j <= p.horizon(); ++j) d.positions.push_back(q + 0.1 * j * v);
    p.persons.push_back(d);
  }
  MpcProblem kept = p;
  DiscGrid grid;
  std::vector<int> scratch;
  const int n = keep_reachable_discs(kept, grid, scratch);
  EXPECT_EQ(n, kept.num_persons());
  EXPECT_GT(n, 0);
  EXPECT_LT(n, 30);
  // Every dropped disc stays out of reach + the larger clearance at every step.
  const double clear =
      std::max(p.robot.slow_radius_m, p.robot.radius_m + 0.25 + p.config.person_margin_m);
  int dropped = 0;
  for (const PredictedDisc& d : p.persons) {
    bool in = false;
    for (const PredictedDisc& k : kept.persons) in = in || k.positions == d.positions;
    if (in) continue;
    ++dropped;
    for (int j = 0; j <= p.horizon(); ++j) {
      EXPECT_GT((d.positions[static_cast<std::size_t>(j)] - p.x0.head<2>()).norm(),
                reach(j) + clear - 1e-9);
    }
  }
  EXPECT_EQ(dropped + n, p.num_persons());
  // Same cost and locations for any inputs within the bounds.
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<RobotInput> u;
    for (int j = 0; j < p.horizon(); ++j) {
      u.emplace_back(rng.uniform(p.robot.speed_min_m_s, p.robot.speed_max_m_s),
                     rng.uniform(p.robot.turn_rate_min_rad_s, p.robot.turn_rate_max_rad_s));
    }
    make_rate_feasible(p, u);  // inputs the robot can apply
    std::vector<RobotState> xa(11), xb(11);
    std::vector<RobotLocation> za(11), zb(11);
    const MpcEvaluation a = evaluate(p, u, xa, za);
    const MpcEvaluation b = evaluate(kept, u, xb, zb);
    EXPECT_EQ(a.cost, b.cost);
    EXPECT_EQ(za, zb);
    EXPECT_EQ(a.max_violation, b.max_violation);
  }
}

INSTANTIATE_TEST_SUITE_P(AccelerationLimits, KeepReachable, ::testing::Bool(),
                         [](const auto& info) { return info.param ? "limited" : "unlimited"; });

// A non-finite forecast is never dropped by the query: validation must see it.
TEST(MpcProblem, KeepReachableDiscsKeepsANonFiniteDiscForValidation) {
  MpcProblem p = test::straight_problem();
  p.persons.push_back(test::standing_person(Vec2(50.0, 50.0), p.horizon()));
  p.persons.push_back(test::standing_person(Vec2(60.0, 60.0), p.horizon()));
  p.persons[1].positions[3] = Vec2(std::numeric_limits<double>::quiet_NaN(), 0.0);
  DiscGrid grid;
  std::vector<int> scratch;
  EXPECT_EQ(keep_reachable_discs(p, grid, scratch), 1);
  ASSERT_EQ(p.persons.size(), 1u);
  EXPECT_FALSE(validate_problem(p).empty());
  // A query far away or with a huge radius is answered without overflow
  // (the grid still holds both discs: the finite one and the non-finite one).
  scratch.clear();
  grid.query(Vec2(0.0, 0.0), 1e300, scratch);
  EXPECT_EQ(scratch, (std::vector<int>{0, 1}));
  scratch.clear();
  grid.query(Vec2(1e300, -1e300), 1.0, scratch);
  EXPECT_EQ(scratch, std::vector<int>{1});
}

}  // namespace
}  // namespace strata
