#pragma once
/// @file
/// JSON views of a mission: the summary of `strata run --json` and run.json,
/// the trace of every layer (mode switches with the predicate that fired and
/// the values it read, plans with trigger, outcome and learning curve, every
/// MPC solve with status, cause, time and knowledge-base outcome, the
/// mission's events and deliveries). Wall-clock fields are named `*_us` or
/// `wall_time_s`; everything else is a function of scenario and seed.

#include <nlohmann/json.hpp>

#include "strata/executive/mission.h"

namespace strata {

/// {"deliveries_done", "deliveries_total", "sim_time_s", "wall_time_s",
///  "distance_m", "mode_switches", "replans", "collisions_static",
///  "collisions_person", "min_person_clearance_m", "mpc_median_us",
///  "mpc_p99_us", "kb_hits", "kb_lookups"} and a few more.
nlohmann::json summary_json(const MissionSummary& summary);

/// The whole trace (run.json).
nlohmann::json run_json(const MissionResult& result);

}  // namespace strata
