#pragma once
/// @file
/// `--set key=value` for any scenario parameter: the fields of the
/// planning, control and knowledge_base blocks and of the executive's
/// config, found through their ParamVisitor (core/params.h) by dotted path
/// (`control.horizon`, `control.native.max_iterations`,
/// `planning.learner`, `executive.goal_tolerance_m`), plus the scenario's
/// scalars `duration_s`, `seed`, `measurement_noise`, `robot.radius`,
/// `robot.slow_radius`. Values are checked like the scenario file's
/// (type, range, choices, finiteness).

#include <string>

#include "strata/executive/executive_config.h"
#include "strata/scenario/scenario.h"

namespace strata {

/// Applies the scenario file's `executive:` block (any ExecutiveConfig field,
/// e.g. `executive: {max_mission_s: 300}`) to `executive`, checked like the
/// file's other blocks. Callers apply it before the `--set` assignments.
/// @throws InputError `file:line:column: executive.<field>: ...` for an
///   unknown key or a value of the wrong type or out of range.
void apply_scenario_executive(const Scenario& scenario, ExecutiveConfig& executive);

/// Applies one `key=value` assignment.
/// @throws InputError (file `--set`, field = the key) for an unknown key, a
///   missing `=`, or a value of the wrong type or out of range.
void apply_setting(const std::string& assignment, Scenario& scenario, ExecutiveConfig& executive);

}  // namespace strata
