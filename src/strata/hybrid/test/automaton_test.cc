#include "strata/hybrid/automaton.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace strata {
namespace {

// A one-dimensional counter: location "up" adds u·dt, "down" subtracts it.
HybridAutomaton make_counter() {
  HybridAutomaton ha("counter", 1, 1);
  auto add = [](double sign) {
    return [sign](const Eigen::VectorXd& x, const Eigen::VectorXd& u, const SharedVariables&,
                  double dt) -> Eigen::VectorXd { return x + sign * u * dt; };
  };
  ha.add_location({.name = "up", .flow = add(1.0)});
  ha.add_location({.name = "down", .flow = add(-1.0)});
  return ha;
}

Eigen::VectorXd vec(double v) {
  return Eigen::VectorXd::Constant(1, v);
}

bool above(const Eigen::VectorXd& x, double level) {
  return x[0] >= level;
}

TEST(HybridAutomaton, FlowOfTheNewLocationIsAppliedOnTheStepTheGuardFires) {
  HybridAutomaton ha = make_counter();
  ha.add_transition(
      {.name = "turn",
       .from = 0,
       .to = 1,
       .guard = [](const Eigen::VectorXd& x, const SharedVariables&) { return above(x, 1.0); }});
  SharedVariables shared;
  HybridState s{.location = 0, .x = vec(0.0)};
  // up: 0 → 0.5 → 1.0; at x = 1.0 the guard holds, so that step already counts down.
  EXPECT_FALSE(ha.step(s, vec(5.0), shared, 0.1).fired);
  EXPECT_DOUBLE_EQ(s.x[0], 0.5);
  EXPECT_FALSE(ha.step(s, vec(5.0), shared, 0.1).fired);
  EXPECT_DOUBLE_EQ(s.x[0], 1.0);
  const StepResult r = ha.step(s, vec(5.0), shared, 0.1);
  ASSERT_TRUE(r.fired);
  EXPECT_EQ(*r.fired, 0);
  EXPECT_EQ(s.location, 1);
  EXPECT_DOUBLE_EQ(s.x[0], 0.5);
}

TEST(HybridAutomaton, HighestPriorityWinsAndTiesGoToDeclarationOrder) {
  HybridAutomaton ha = make_counter();
  ha.add_location({.name = "third",
                   .flow = [](const Eigen::VectorXd& x, const Eigen::VectorXd&,
                              const SharedVariables&, double) -> Eigen::VectorXd { return x; }});
  auto always = [](const Eigen::VectorXd&, const SharedVariables&) { return true; };
  const TransitionId low = ha.add_transition({.name = "low", .from = 0, .to = 1, .guard = always});
  const TransitionId tie_first =
      ha.add_transition({.name = "a", .from = 0, .to = 2, .guard = always, .priority = 5});
  ha.add_transition({.name = "b", .from = 0, .to = 1, .guard = always, .priority = 5});
  SharedVariables shared;
  HybridState s{.location = 0, .x = vec(0.0)};
  EXPECT_EQ(ha.enabled_transition(s, shared), tie_first);
  const StepResult r = ha.step(s, vec(1.0), shared, 0.1);
  EXPECT_EQ(r.fired, tie_first);
  EXPECT_EQ(s.location, 2);
  EXPECT_NE(low, tie_first);
}

TEST(HybridAutomaton, ResetIsAppliedBeforeTheFlow) {
  HybridAutomaton ha = make_counter();
  ha.add_transition(
      {.name = "jump",
       .from = 0,
       .to = 0,
       .guard = [](const Eigen::VectorXd& x, const SharedVariables&) { return above(x, 2.0); },
       .reset = [](const Eigen::VectorXd&, const SharedVariables&) -> Eigen::VectorXd {
         return vec(-10.0);
       }});
  SharedVariables shared;
  HybridState s{.location = 0, .x = vec(2.0)};
  ha.step(s, vec(1.0), shared, 0.5);
  EXPECT_DOUBLE_EQ(s.x[0], -9.5);
}

TEST(HybridAutomaton, GuardsReadSharedVariables) {
  HybridAutomaton ha = make_counter();
  ha.add_transition({.name = "signal",
                     .from = 0,
                     .to = 1,
                     .guard = [](const Eigen::VectorXd&, const SharedVariables& sh) {
                       const Eigen::VectorXd* flag = sh.find("flag");
                       return flag && (*flag)[0] > 0.0;
                     }});
  SharedVariables shared;
  HybridState s{.location = 0, .x = vec(0.0)};
  ha.step(s, vec(1.0), shared, 0.1);
  EXPECT_EQ(s.location, 0);
  shared.set("flag", vec(1.0));
  ha.step(s, vec(1.0), shared, 0.1);
  EXPECT_EQ(s.location, 1);
  EXPECT_THROW(shared.get("missing"), std::out_of_range);
}

TEST(HybridAutomaton, InputIsSaturatedToU) {
  HybridAutomaton ha = make_counter();
  ha.set_input_bounds(vec(-1.0), vec(1.0));
  SharedVariables shared;
  HybridState s{.location = 0, .x = vec(0.0)};
  const StepResult r = ha.step(s, vec(4.0), shared, 0.5);
  EXPECT_TRUE(r.input_saturated);
  EXPECT_DOUBLE_EQ(s.x[0], 0.5);
}

TEST(HybridAutomaton, InvariantViolationIsReported) {
  HybridAutomaton ha("bounded", 1, 1);
  ha.add_location(
      {.name = "low",
       .flow = [](const Eigen::VectorXd& x, const Eigen::VectorXd& u, const SharedVariables&,
                  double dt) -> Eigen::VectorXd { return x + u * dt; },
       .invariant = [](const Eigen::VectorXd& x, const SharedVariables&) { return x[0] < 1.0; }});
  SharedVariables shared;
  HybridState s{.location = 0, .x = vec(0.0)};
  EXPECT_TRUE(ha.step(s, vec(1.0), shared, 0.5).invariant_holds);
  EXPECT_FALSE(ha.step(s, vec(1.0), shared, 0.5).invariant_holds);
  EXPECT_EQ(ha.initial_location(vec(0.2), shared), 0);
  EXPECT_FALSE(ha.initial_location(vec(3.0), shared));
}

TEST(HybridAutomaton, RejectsMalformedUse) {
  HybridAutomaton ha = make_counter();
  EXPECT_THROW(ha.add_transition(
                   {.name = "bad",
                    .from = 0,
                    .to = 7,
                    .guard = [](const Eigen::VectorXd&, const SharedVariables&) { return true; }}),
               std::invalid_argument);
  EXPECT_THROW(ha.add_location({.name = "up", .flow = ha.location(0).flow}), std::invalid_argument);
  SharedVariables shared;
  HybridState s{.location = 0, .x = Eigen::VectorXd::Zero(2)};
  EXPECT_THROW(ha.step(s, vec(1.0), shared, 0.1), std::invalid_argument);
  s.x = vec(0.0);
  EXPECT_THROW(ha.step(s, vec(1.0), shared, 0.0), std::invalid_argument);
  EXPECT_THROW(HybridAutomaton("empty", 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace strata
