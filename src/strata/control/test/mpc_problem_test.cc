#include "strata/control/mpc_problem.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

TEST(MpcProblem, BrakingFallbackIsWithinBounds) {
  MpcProblem p = test::straight_problem();
  p.robot.speed_min_m_s = 0.1;  // zero outside the bounds: nearest bound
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

}  // namespace
}  // namespace strata
