#pragma once
/// @file
/// What `strata validate` checks beyond loading a scenario file, shared with
/// the Python module's `Scenario.validate()`.

#include <string>
#include <vector>

#include "strata/scenario/scenario.h"

namespace strata {

struct ScenarioCheck {
  std::string summary;              ///< scenario_summary() and the mission's time limit
  std::vector<std::string> unused;  ///< keys `run` would ignore
};

/// Builds Σ from the map, robot and planning block and checks that every
/// task's places are reachable in it from the robot's start; then builds the
/// executive's components and modes and runs one control tick (the same code
/// and messages as `run`). Throws InputError naming `path` for the first problem.
ScenarioCheck check_scenario(const Scenario& scenario, const std::string& path);

}  // namespace strata
