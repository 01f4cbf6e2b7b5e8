#include "strata/control/mpc_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "alloc_counter.h"
#include "test_problems.h"

namespace strata {
namespace {

double min_person_distance(const MpcProblem& p, const std::vector<RobotState>& x) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& f : p.persons) {
    for (std::size_t j = 0; j < x.size(); ++j) {
      d = std::min(d, (x[j].head<2>() - f.positions[j]).norm());
    }
  }
  return d;
}

class EverySolver : public ::testing::TestWithParam<std::string> {};

// The registry's conformance suite: every solver satisfies the constraints
// and lands near IPOPT on the same problems.
TEST_P(EverySolver, SatisfiesConstraintsAndLandsNearIpopt) {
  ControlConfig cfg;
  auto solver = make_mpc_solver(GetParam(), cfg);
  auto ipopt = make_mpc_solver("ipopt", cfg);
  std::unique_ptr<MpcWorkspace> ws, ws_ref;
  const double tolerance = GetParam() == "mppi" ? 0.5 : 0.01;
  int both = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const MpcProblem p = test::random_problem(seed);
    const MpcResult r = solver->solve(p, {}, ws);
    const MpcResult ref = ipopt->solve(p, {}, ws_ref);
    EXPECT_FALSE(r.claim_rejected) << "seed " << seed;
    ASSERT_EQ(r.inputs.size(), 10u);
    EXPECT_TRUE(inputs_within_bounds(p, r.inputs));
    if (!r.ok()) continue;
    const MpcEvaluation ev = evaluate(p, r.inputs, {}, {});
    EXPECT_LE(ev.max_violation, 1e-6) << "seed " << seed;
    EXPECT_NEAR(ev.cost, r.cost, 1e-9);
    if (ref.ok()) {
      ++both;
      EXPECT_LE(r.cost, ref.cost + tolerance * std::max(ref.cost, 1e-3) + 1e-6) << "seed " << seed;
    }
  }
  EXPECT_GE(both, 6);
}

// A person standing on the reference: go around or stop, never through.
TEST_P(EverySolver, PersonOnTheReferenceIsNeverRunThrough) {
  ControlConfig cfg;
  auto solver = make_mpc_solver(GetParam(), cfg);
  std::unique_ptr<MpcWorkspace> ws;
  MpcProblem p = test::straight_problem(1.0);
  p.persons.push_back(test::standing_person(Vec2(0.0, 1.0), p.horizon()));
  const double need = p.robot.radius_m + 0.25 + p.config.person_margin_m;
  std::vector<RobotInput> previous;
  // Closed loop over 3 s: apply the first input, shift the reference.
  for (int tick = 0; tick < 30; ++tick) {
    const MpcResult r = solver->solve(p, previous, ws);
    ASSERT_TRUE(inputs_within_bounds(p, r.inputs));
    EXPECT_GE(min_person_distance(p, r.states), need - 1e-6) << "tick " << tick;
    p.x0 = r.states[1];
    p.z0 = location_at_step(p, p.x0.head<2>(), 1);
    for (auto& y : p.reference) y[1] += 0.1;
    previous = r.inputs;
  }
  // It did not pass the person along the reference line without clearance.
  EXPECT_TRUE(p.x0[1] < 1.0 - need + 1e-6 || std::abs(p.x0[0]) >= need - 1e-6 ||
              (p.x0.head<2>() - Vec2(0.0, 1.0)).norm() >= need - 1e-6);
}

TEST_P(EverySolver, UnavoidablePersonIsInfeasibleWithItsCause) {
  ControlConfig cfg;
  auto solver = make_mpc_solver(GetParam(), cfg);
  std::unique_ptr<MpcWorkspace> ws;
  MpcProblem p = test::straight_problem();
  p.persons.push_back(test::standing_person(Vec2(9.0, 9.0), p.horizon()));
  PredictedDisc runner = test::standing_person(Vec2(20.0, 20.0), p.horizon());
  runner.positions[0] = Vec2(0.0, -0.8);  // clear now, on the robot at step 1
  runner.positions[1] = Vec2(0.0, 0.0);
  p.persons.push_back(runner);
  const MpcResult r = solver->solve(p, {}, ws);
  EXPECT_EQ(r.status, MpcStatus::kInfeasible);
  EXPECT_EQ(r.cause.kind, ConstraintKind::kPerson);
  EXPECT_EQ(r.cause.person, 1);
  EXPECT_EQ(r.cause.step, 1);
  EXPECT_TRUE(r.used_fallback);
  EXPECT_TRUE(inputs_within_bounds(p, r.inputs));
}

TEST_P(EverySolver, NaNIsRejectedWithTheFallback) {
  ControlConfig cfg;
  auto solver = make_mpc_solver(GetParam(), cfg);
  std::unique_ptr<MpcWorkspace> ws;
  MpcProblem p = test::straight_problem();
  p.x0[0] = std::numeric_limits<double>::quiet_NaN();
  MpcResult r = solver->solve(p, {}, ws);
  EXPECT_EQ(r.status, MpcStatus::kInvalidProblem);
  EXPECT_TRUE(r.used_fallback);
  EXPECT_TRUE(inputs_within_bounds(p, r.inputs));
  p = test::straight_problem();
  p.persons.push_back(test::standing_person(Vec2(1.0, 1.0), p.horizon()));
  p.persons[0].positions[4][1] = std::numeric_limits<double>::quiet_NaN();
  r = solver->solve(p, {}, ws);
  EXPECT_EQ(r.status, MpcStatus::kInvalidProblem);
  EXPECT_TRUE(inputs_within_bounds(p, r.inputs));
  // A NaN warm start is not used as it is.
  p = test::straight_problem();
  std::vector<RobotInput> warm(10, RobotInput(std::nan(""), 0.0));
  r = solver->solve(p, warm, ws);
  EXPECT_TRUE(inputs_within_bounds(p, r.inputs));
}

// A robot that is already moving (previous_input: the applied input) with
// finite acceleration limits: every answer keeps |u_j − u_{j−1}| ≤ a·Δt from
// u_{−1} = previous_input on, fallback or not.
TEST_P(EverySolver, AnswersSatisfyTheInputRateBounds) {
  ControlConfig cfg;
  auto solver = make_mpc_solver(GetParam(), cfg);
  std::unique_ptr<MpcWorkspace> ws;
  int ok = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    MpcProblem p = test::random_problem(seed);
    ASSERT_TRUE(p.robot.has_rate_limit());  // the test robot (a PMB2 base)
    Rng rng(seed + 50);
    p.previous_input = RobotInput(rng.uniform(-0.2, 1.0), rng.uniform(-1.0, 1.0));
    const MpcResult r = solver->solve(p, {}, ws);
    ASSERT_EQ(r.inputs.size(), 10u);
    EXPECT_TRUE(inputs_within_bounds(p, r.inputs, 1e-9)) << "seed " << seed;
    const RobotInput step = p.robot.input_step_limit(p.config.dt_s);
    RobotInput prev = p.previous_input;
    for (const RobotInput& u : r.inputs) {
      EXPECT_LE(std::abs(u[0] - prev[0]), step[0] + 1e-9) << "seed " << seed;
      EXPECT_LE(std::abs(u[1] - prev[1]), step[1] + 1e-9) << "seed " << seed;
      prev = u;
    }
    ok += r.ok();
    if (r.ok()) {
      EXPECT_LE(evaluate(p, r.inputs, {}, {}).max_violation, 1e-6);
    }
  }
  EXPECT_GE(ok, 8);
}

// Driving at full speed towards a person who stands 1.2 m ahead: the answer
// brakes no harder than the limit allows, and stops short of the person.
TEST_P(EverySolver, BrakesAtMostAtTheLimitBeforeAStandingPerson) {
  ControlConfig cfg;
  auto solver = make_mpc_solver(GetParam(), cfg);
  std::unique_ptr<MpcWorkspace> ws;
  MpcProblem p = test::straight_problem(1.0);
  p.previous_input = RobotInput(1.0, 0.0);
  p.persons.push_back(test::standing_person(Vec2(0.0, 1.35), p.horizon()));
  const MpcResult r = solver->solve(p, {}, ws);
  EXPECT_TRUE(inputs_within_bounds(p, r.inputs));
  EXPECT_GE(r.inputs[0][0], 1.0 - p.robot.accel_limit_m_s2 * 0.1 - 1e-9);
  if (r.ok()) {
    EXPECT_GE(min_person_distance(p, r.states),
              p.robot.radius_m + 0.25 + cfg.person_margin_m - 1e-6);
  }
}

// Infinite limits: the paper's problem. The applied input then only enters
// the ρ term (0 here), so every solver's answer is the same bit for bit
// whatever previous_input is — no rate logic leaks into the paper's model.
TEST_P(EverySolver, InfiniteLimitsGiveThePapersSolutionBitForBit) {
  ControlConfig cfg;
  auto solver = make_mpc_solver(GetParam(), cfg);
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    MpcProblem p = test::random_problem(seed);
    p.robot.accel_limit_m_s2 = std::numeric_limits<double>::infinity();
    p.robot.turn_accel_limit_rad_s2 = std::numeric_limits<double>::infinity();
    MpcProblem q = p;
    q.previous_input = RobotInput(0.9, -0.8);
    std::unique_ptr<MpcWorkspace> ws_p, ws_q;  // fresh: MPPI's stream starts equal
    const MpcResult a = solver->solve(p, {}, ws_p);
    const MpcResult b = solver->solve(q, {}, ws_q);
    EXPECT_EQ(a.status, b.status) << "seed " << seed;
    EXPECT_EQ(a.inputs, b.inputs) << "seed " << seed;
    EXPECT_EQ(a.cost, b.cost) << "seed " << seed;
    EXPECT_EQ(a.iterations, b.iterations) << "seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, EverySolver, ::testing::ValuesIn(mpc_solver_names()),
                         [](const auto& info) { return info.param; });

TEST(MpcSolverRegistry, UnknownNameThrowsNamingTheKnownOnes) {
  try {
    make_mpc_solver("nope", ControlConfig{});
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("ipopt, mppi, native"), std::string::npos);
  }
}

// The scenario's `control.solver` accepts exactly the registered names, so
// that a misspelt name is rejected where the file says it.
TEST(MpcSolverRegistry, ControlConfigAcceptsExactlyTheRegisteredNames) {
  struct SolverChoice final : ParamVisitor {
    std::vector<std::string> options;
    void field(const char*, double&, const char*, ParamRange) override {}
    void field(const char*, int&, const char*, ParamRange) override {}
    void field(const char*, bool&, const char*) override {}
    void field(const char*, std::string&, const char*) override {}
    void choice(const char* name, std::string&, const char*,
                const std::vector<std::string>& o) override {
      if (depth == 0 && std::string(name) == "solver") options = o;
    }
    void enter_block(const char*, const char*) override { ++depth; }
    void leave_block() override { --depth; }
    int depth = 0;
  } visitor;
  ControlConfig config;
  config.visit_params(visitor);
  std::vector<std::string> accepted = visitor.options;
  std::sort(accepted.begin(), accepted.end());
  EXPECT_EQ(accepted, mpc_solver_names());
}

TEST(NativeSolver, SolveDoesNotAllocate) {
  ControlConfig cfg;
  auto solver = make_mpc_solver("native", cfg);
  MpcProblem p = test::random_problem(3);
  std::unique_ptr<MpcWorkspace> ws = solver->make_workspace(dims_of(p));
  MpcResult r;
  solver->solve_into(p, {}, ws, r);  // sizes the result
  ASSERT_TRUE(r.ok());
  std::vector<RobotInput> warm = r.inputs;
  test::start_counting_allocations();
  for (int k = 0; k < 5; ++k) solver->solve_into(p, warm, ws, r);
  EXPECT_EQ(test::stop_counting_allocations(), 0);
  EXPECT_TRUE(r.ok());
}

}  // namespace
}  // namespace strata
