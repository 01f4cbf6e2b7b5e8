#pragma once
// Shared by `strata run` and `strata campaign`: loading a scenario with
// `--set` overrides, and writing a mission's run folder (run.json, figures).

#include <string>
#include <vector>

#include "strata/executive/executive_config.h"
#include "strata/executive/mission.h"
#include "strata/scenario/scenario.h"

namespace strata {

/// `scenario` with its `executive:` block read into `executive` and then
/// every `key=value` of `settings` applied in order (throws InputError).
Scenario with_settings(Scenario scenario, const std::vector<std::string>& settings,
                       ExecutiveConfig& executive);

/// The built-in kitchen when `path` is empty or "kitchen", else the file;
/// then every `key=value` of `settings` applied in order (throws InputError).
Scenario load_with_settings(const std::string& path, const std::vector<std::string>& settings,
                            ExecutiveConfig& executive);

/// Writes run.json and, with `figures`, the replay page (replay.html) and the
/// PNG figures (learning_curves.png, trajectory.png, mpc_solve_times.png)
/// into `dir`; returns the files written.
std::vector<std::string> write_run_folder(const Scenario& scenario, const MissionResult& result,
                                          const std::string& dir, bool figures = true);

}  // namespace strata
