#pragma once
/// @file
/// The scenario's `planning:` block. The planning layer owns these fields.

#include <string>

#include "strata/core/params.h"

namespace strata {

struct PlanningConfig {
  double cell_size_m = 0.25;    ///< abstraction grid cell edge
  int heading_bins = 8;         ///< headings per cell
  double primitive_time_s = 1.0;  ///< T, how long each primitive is applied
  std::string learner = "sarsa";

  void visit_params(ParamVisitor& v) {
    v.field("cell_size_m", cell_size_m, "edge of an abstraction cell, m", {.min = 0.01, .max = 10.0});
    v.field("heading_bins", heading_bins, "heading bins per cell", {.min = 1, .max = 64});
    v.field("primitive_time_s", primitive_time_s, "duration T of one action primitive, s",
            {.min = 0.01, .max = 60.0});
    v.field("learner", learner, "planner algorithm name");
  }
};

}  // namespace strata
