#include "strata/adaptation/predicate.h"

#include <muParser.h>

#include <cmath>
#include <deque>
#include <utility>

namespace strata {
namespace {

double logical_not(double v) {
  return v == 0.0 ? 1.0 : 0.0;
}

void define_language(mu::Parser& parser) {
  parser.DefineInfixOprt("!", logical_not);
  parser.DefineConst("true", 1.0);
  parser.DefineConst("false", 0.0);
}

// Collects the names an expression reads: muparser asks the factory for
// storage of every undefined variable while parsing.
double* collect_variable(const char* name, void* user_data) {
  auto* slots = static_cast<std::deque<std::pair<std::string, double>>*>(user_data);
  slots->emplace_back(name, 0.0);
  return &slots->back().second;
}

std::vector<std::string> used_variables(const std::string& text) {
  std::deque<std::pair<std::string, double>> slots;
  mu::Parser parser;
  define_language(parser);
  parser.SetVarFactory(collect_variable, &slots);
  parser.SetExpr(text);
  std::vector<std::string> names;
  for (const auto& [name, ptr] : parser.GetUsedVar()) names.push_back(name);
  return names;  // GetUsedVar is a std::map: already sorted
}

// muparser ends its messages with " at position N"; the caller reports the
// column itself, so the suffix is dropped.
PredicateSyntaxError to_syntax_error(const mu::Parser::exception_type& e) {
  std::string message = e.GetMsg();
  const auto at = message.rfind(" at position ");
  if (at != std::string::npos) message.erase(at);
  while (!message.empty() && (message.back() == '.' || message.back() == ' ')) message.pop_back();
  return {.message = message, .column = static_cast<int>(e.GetPos())};
}

// A predicate reads the active components' inputs and must not change
// them: muparser's assignments (`=`, `+=`, ...) bind to the same storage,
// and `tasks_left = 0` (a typo of `==`) would silently be false. Returns the
// 0-based column of the first assignment, or -1.
int assignment_column(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '=') continue;
    const char before = i > 0 ? text[i - 1] : ' ';
    const char after = i + 1 < text.size() ? text[i + 1] : ' ';
    if (after == '=') {  // `==`: skip both
      ++i;
      continue;
    }
    if (before == '<' || before == '>' || before == '!') continue;
    const bool compound = before == '+' || before == '-' || before == '*' || before == '/';
    return static_cast<int>(compound ? i - 1 : i);
  }
  return -1;
}

}  // namespace

struct Predicate::Impl {
  mu::Parser parser;
  std::vector<double> values;  // bound to the parser; sized once, never reallocated
};

Predicate::Predicate(std::string text) : text_(std::move(text)), impl_(std::make_unique<Impl>()) {
  if (text_.find_first_not_of(" \t") == std::string::npos) {
    throw PredicateError({.message = "empty expression", .column = 0});
  }
  if (const int at = assignment_column(text_); at >= 0) {
    throw PredicateError({.message = "assignment in a predicate (compare with ==)", .column = at});
  }
  try {
    variables_ = used_variables(text_);
    impl_->values.assign(variables_.size(), 0.0);
    define_language(impl_->parser);
    for (std::size_t i = 0; i < variables_.size(); ++i) {
      impl_->parser.DefineVar(variables_[i], &impl_->values[i]);
    }
    impl_->parser.SetExpr(text_);
    // Compiles to bytecode now, so evaluate() cannot fail on syntax.
    const double constant = impl_->parser.Eval();
    if (impl_->parser.GetNumResults() != 1) {
      throw PredicateError(
          {.message = "expected one expression, not a comma-separated list", .column = 0});
    }
    if (variables_.empty() && !std::isfinite(constant)) {
      throw PredicateError({.message = "the expression is not a finite number", .column = 0});
    }
  } catch (const mu::Parser::exception_type& e) {
    throw PredicateError(to_syntax_error(e));
  }
}

Predicate::Predicate(Predicate&&) noexcept = default;
Predicate& Predicate::operator=(Predicate&&) noexcept = default;
Predicate::~Predicate() = default;

std::optional<PredicateSyntaxError> Predicate::check_syntax(const std::string& text) {
  try {
    Predicate p(text);
  } catch (const PredicateError& e) {
    return e.error();
  }
  return std::nullopt;
}

std::optional<bool> Predicate::evaluate(const VariableMap& values) const {
  for (std::size_t i = 0; i < variables_.size(); ++i) {
    auto it = values.find(variables_[i]);
    if (it == values.end()) return std::nullopt;
    impl_->values[i] = it->second;
  }
  double result = 0.0;
  try {
    result = impl_->parser.Eval();
  } catch (const mu::Parser::exception_type&) {
    return false;  // a run-time evaluation error (none known after compiling) counts as false
  }
  // NaN and ±inf (a division by zero of the inputs) count as false: a
  // transition must not fire on an undefined value.
  return std::isfinite(result) && result != 0.0;
}

}  // namespace strata
