#pragma once
/// @file
/// A transition predicate of a mode switch diagram (SPEC §1.1): a boolean
/// expression over named numeric variables, evaluated with muparser.
///
/// Syntax: muparser's (C-like) expressions — numbers, variables, `+ - * /
/// ^`, comparisons `< <= > >= == !=`, `&&`, `||`, `? :`, parentheses, the
/// built-in functions (`abs`, `min`, `max`, `sqrt`, ...), the constants
/// `true` (1) and `false` (0), and the prefix logical not `!` (added here;
/// it binds tighter than comparisons, as in C: `!a < 1` is `(!a) < 1`;
/// write `!(!a)` rather than `!!a`). A value is true when it is non-zero;
/// NaN is false. Examples: `goal_reached`, `!plan_feasible`,
/// `min_person_distance < 1.0 && !goal_reached`.

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "strata/adaptation/message.h"

namespace strata {

/// A syntax error in an expression: `column` is the 0-based character offset
/// into the text (muparser's position).
struct PredicateSyntaxError {
  std::string message;
  int column = 0;
};

class Predicate {
 public:
  /// Parses `text`.
  /// @throws PredicateError on a syntax error.
  explicit Predicate(std::string text);
  Predicate(Predicate&&) noexcept;
  Predicate& operator=(Predicate&&) noexcept;
  ~Predicate();

  /// Checks `text` without keeping it: the syntax error, or nullopt.
  static std::optional<PredicateSyntaxError> check_syntax(const std::string& text);

  const std::string& text() const { return text_; }
  /// The variables the expression reads, sorted.
  const std::vector<std::string>& variables() const { return variables_; }

  /// The predicate's truth value for `values`; nullopt when a variable it
  /// reads is missing from `values` (not yet known), which callers treat as
  /// "not enabled". Not safe to call concurrently on one Predicate (muparser
  /// reads the variables through bound storage).
  std::optional<bool> evaluate(const VariableMap& values) const;

 private:
  struct Impl;
  std::string text_;
  std::vector<std::string> variables_;
  std::unique_ptr<Impl> impl_;
};

/// Thrown by Predicate's constructor.
class PredicateError : public std::runtime_error {
 public:
  explicit PredicateError(PredicateSyntaxError error)
      : std::runtime_error(error.message), error_(std::move(error)) {}
  const PredicateSyntaxError& error() const { return error_; }

 private:
  PredicateSyntaxError error_;
};

}  // namespace strata
