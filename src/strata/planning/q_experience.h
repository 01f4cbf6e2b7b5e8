#pragma once
/// @file
/// Learned Q-tables in the project's experience store (SPEC §2: experience
/// that lasts): one blob of kind "q_table" per (map, robot, goal, abstraction
/// parameters), reused as the initialisation the next time that goal is planned.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "strata/hybrid/robot.h"
#include "strata/knowledge/experience_store.h"
#include "strata/planning/abstraction.h"
#include "strata/world/occupancy_grid.h"

namespace strata {

inline constexpr const char* kQTableKind = "q_table";

/// A stable key: "q1-" and the 64-bit FNV-1a hash (hex) of the map's cells,
/// size, resolution and origin, the robot's parameters, the abstraction
/// parameters (a lattice's seeds too) and the sorted goal states.
std::string q_table_key(const OccupancyGrid& map, const RobotParams& robot,
                        const AbstractionParams& params, std::span<const StateId> goals,
                        std::span<const Pose2> seeds = {});

/// Stores q (|S|·|A| entries) under key, replacing an older table.
void store_q_table(ExperienceStore& store, const std::string& key, int num_states, int num_actions,
                   std::span<const double> q);

/// The stored table, or nullopt if there is none or it does not match |S|, |A|
/// (a store written by another build) or is corrupt (NaN or +∞ included; −∞ marks a refused action).
std::optional<std::vector<double>> load_q_table(const ExperienceStore& store,
                                                const std::string& key, int num_states,
                                                int num_actions);

}  // namespace strata
