#pragma once

#include <cmath>
#include <nlohmann/json.hpp>

namespace strata {

// JSON has no NaN or infinity: a figure that does not exist (a return never
// measured, an optimum of an unreachable goal) is printed as null.
inline nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

}  // namespace strata
