#include "strata/adaptation/predicate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace strata {
namespace {

using Strings = std::vector<std::string>;

TEST(Predicate, LogicalOperators) {
  const Predicate p("!plan_feasible || min_person_distance < 1.0 && !goal_reached");
  EXPECT_EQ(p.variables(), (Strings{"goal_reached", "min_person_distance", "plan_feasible"}));
  EXPECT_EQ(p.evaluate({{"plan_feasible", 0}, {"min_person_distance", 3}, {"goal_reached", 1}}),
            true);
  EXPECT_EQ(p.evaluate({{"plan_feasible", 1}, {"min_person_distance", 3}, {"goal_reached", 0}}),
            false);
  EXPECT_EQ(p.evaluate({{"plan_feasible", 1}, {"min_person_distance", 0.5}, {"goal_reached", 0}}),
            true);
  EXPECT_EQ(p.evaluate({{"plan_feasible", 1}, {"min_person_distance", 0.5}, {"goal_reached", 1}}),
            false);
}

TEST(Predicate, NotBindsTighterThanComparisons) {
  // As in C: (!a) < 1, so for a = 0.5 this is 0 < 1.
  EXPECT_EQ(Predicate("!a < 1").evaluate({{"a", 0.5}}), true);
  EXPECT_EQ(Predicate("!(a < 1)").evaluate({{"a", 0.5}}), false);
  EXPECT_EQ(Predicate("!(!a)").evaluate({{"a", 2.0}}), true);
}

TEST(Predicate, ConstantsAndFunctions) {
  EXPECT_EQ(Predicate("true").evaluate({}), true);
  EXPECT_EQ(Predicate("false || x").evaluate({{"x", 0.0}}), false);
  EXPECT_EQ(Predicate("abs(x) > 1 ? 1 : 0").evaluate({{"x", -2.0}}), true);
  EXPECT_TRUE(Predicate("true").variables().empty());
}

TEST(Predicate, MissingVariableIsUnknownAndNanIsFalse) {
  const Predicate p("goal_reached");
  EXPECT_EQ(p.evaluate({}), std::nullopt);
  EXPECT_EQ(p.evaluate({{"other", 1.0}}), std::nullopt);
  EXPECT_EQ(p.evaluate({{"goal_reached", std::numeric_limits<double>::quiet_NaN()}}), false);
  EXPECT_EQ(p.evaluate({{"goal_reached", 1.0}}), true);
}

TEST(Predicate, SyntaxErrorsGiveTheColumn) {
  const auto e = Predicate::check_syntax("a < < 1");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->column, 4);
  EXPECT_NE(e->message.find("<"), std::string::npos) << e->message;
  EXPECT_TRUE(Predicate::check_syntax("plan_feasible &&").has_value());
  EXPECT_TRUE(Predicate::check_syntax("foo(1)").has_value());
  EXPECT_TRUE(Predicate::check_syntax("a, b").has_value());
  EXPECT_TRUE(Predicate::check_syntax("   ").has_value());
  EXPECT_FALSE(Predicate::check_syntax("a != 1").has_value());
  EXPECT_THROW(Predicate("(a"), PredicateError);
}

TEST(Predicate, AssignmentsAreRejectedAndInfinityIsFalse) {
  const auto e = Predicate::check_syntax("tasks_left = 0");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->column, 11);
  EXPECT_EQ(e->message, "assignment in a predicate (compare with ==)");
  const auto compound = Predicate::check_syntax("a > 1 && b += 1");
  ASSERT_TRUE(compound.has_value());
  EXPECT_EQ(compound->column, 11);
  EXPECT_FALSE(Predicate::check_syntax("a == 0 && b <= 1 && c >= 2 && d != 3").has_value());
  EXPECT_TRUE(Predicate::check_syntax("1/0").has_value());
  const Predicate p("1 / x");
  EXPECT_EQ(p.evaluate({{"x", 0.0}}), false);
  EXPECT_EQ(p.evaluate({{"x", 2.0}}), true);
}

TEST(Predicate, SurvivesMoves) {
  Predicate p("x > 1");
  Predicate q = std::move(p);
  EXPECT_EQ(q.evaluate({{"x", 2.0}}), true);
  EXPECT_EQ(q.text(), "x > 1");
}

}  // namespace
}  // namespace strata
