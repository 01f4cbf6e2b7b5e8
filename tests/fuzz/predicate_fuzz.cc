// Mode switch predicates: parse, and evaluate against a few variables.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include "strata/adaptation/message.h"
#include "strata/adaptation/predicate.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto syntax = strata::Predicate::check_syntax(text);
  try {
    strata::Predicate predicate(text);
    // check_syntax and the constructor must agree.
    if (syntax.has_value()) __builtin_trap();
    strata::VariableMap values;
    for (const std::string& v : predicate.variables()) values[v] = 1.0;
    (void)predicate.evaluate(values);
    values.clear();
    for (const std::string& v : predicate.variables()) {
      values[v] = std::numeric_limits<double>::quiet_NaN();
    }
    (void)predicate.evaluate(values);
  } catch (const strata::PredicateError&) {
    if (!syntax.has_value()) __builtin_trap();
  }
  return 0;
}
