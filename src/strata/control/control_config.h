#pragma once
/// @file
/// The scenario's `control:` block. The control layer owns these fields.

#include <string>

#include "strata/core/params.h"

namespace strata {

struct ControlConfig {
  double dt_s = 0.1;  ///< Δt, the paper's control step
  int horizon = 10;   ///< H, the paper's prediction horizon
  std::string solver = "native";

  void visit_params(ParamVisitor& v) {
    v.field("dt_s", dt_s, "control time step Δt, s", {.min = 1e-4, .max = 10.0});
    v.field("horizon", horizon, "prediction horizon H, steps", {.min = 1, .max = 500});
    v.field("solver", solver, "MPC solver name");
  }
};

}  // namespace strata
