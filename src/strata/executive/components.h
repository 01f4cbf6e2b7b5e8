#pragma once
/// @file
/// The executive's component types for the adaptation layer's registry
/// (adaptation/component_registry.h). Each wraps the real object of its layer:
///
///   robot_sensor    the world simulator's robot pose and noisy person positions
///   person_tracker  one Kalman PersonTracker per person (control/person_prediction.h)
///   task_list       the deliveries (task_list.h): goal, goal_reached, tasks_left
///   rl_planner      the planning layer (planning_layer.h) with a Planner-registry algorithm
///   mpc             ExperienceGuidedMpc with an MpcSolver-registry algorithm
///   hold_position   holds a safe pose: MPC towards the pose where it was activated
///   evade_persons   steps out of walking persons' forecast ways (evasion.h)
///   knowledge_base  the control layer's knowledge base (its size)
///   brake           brakes to rest (mode `blind`: the robot cannot see the persons)
///
/// Ports (inputs ← outputs), with the predicate variables they expose:
///
///   robot_sensor:   → pose (pose), persons (person_tracks, raw measurements),
///                   blind_s (seconds since the last frame of person measurements)
///   person_tracker: pose, persons → tracks, min_person_distance (clearance, m), way_clear (flag),
///                   person_threat (flag: a walking person's forecast reaches the robot's spot)
///   task_list:      pose → goal (pose), goal_reached (flag), tasks_left (number)
///   rl_planner:     pose, goal, tracks?, mpc? → plan (plan), reference (y over H+1 steps)
///   mpc:            pose, reference, tracks? → command (mpc_result)
///   hold_position:  pose, tracks? → command (mpc_result), holding (flag)
///   evade_persons:  pose, tracks → command (mpc_result), evading (flag)
///   knowledge_base: → kb_size (number)
///   brake:          → command (mpc_result: zero speed and turn rate)
///
/// The executive applies the `command` of the active component that has one
/// (at most one may be active: the mode switch diagram rejects the variable
/// `command_feasible` exposed twice).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "strata/adaptation/component_registry.h"
#include "strata/executive/evasion.h"
#include "strata/executive/executive_config.h"
#include "strata/executive/run_trace.h"
#include "strata/executive/simulator.h"
#include "strata/executive/task_list.h"
#include "strata/scenario/scenario.h"

namespace strata {

class FaultSchedule;
class KnowledgeBase;
class MissionExperience;
class PersonTrails;
class PlanningLayer;

/// What the components share during one mission (all borrowed).
struct MissionContext {
  const Scenario* scenario = nullptr;
  const ExecutiveConfig* config = nullptr;
  WorldSimulator* world = nullptr;
  TaskList* tasks = nullptr;
  KnowledgeBase* kb = nullptr;  ///< nullptr: no knowledge base
  PlanningLayer* planning = nullptr;
  RunTrace* trace = nullptr;
  /// The persons' observed ways, written by person_tracker and read by
  /// evade_persons (nullptr: constant-velocity forecasts only).
  PersonTrails* trails = nullptr;
  /// What the mission learns across missions (mission_experience.h); nullptr: nothing.
  MissionExperience* experience = nullptr;
  /// The faults injected into the mission (faults.h); nullptr: none.
  FaultSchedule* faults = nullptr;
  std::uint64_t seed = 1;
  bool record_mpc = true;  ///< keep every MPC solve in the trace
  /// Also keep what each solve and forecast looked like (positions, for the replay page).
  bool record_horizons = false;
};

/// Registers robot_sensor, task_list and knowledge_base.
void register_world_components(ComponentRegistry& registry, MissionContext& context);
/// Registers person_tracker, mpc and hold_position.
void register_control_components(ComponentRegistry& registry, MissionContext& context);
/// Registers rl_planner.
void register_planner_component(ComponentRegistry& registry, MissionContext& context);

/// The evasion settings of the mission's executive config (evasion.h).
EvasionSettings evasion_settings(const MissionContext& ctx);
/// Every hypothesis of every tracked person: from the mission's trails when
/// it keeps them (constant velocity of the fitted track plus the ways each
/// was seen to walk), else constant velocity of the tracks. Replaces `out`.
void person_forecasts(const MissionContext& ctx, const PersonTracks& tracks, double t_s,
                      std::vector<ForecastPath>& out);

/// The forecasts of the crossing check (executive.cross_*): every tracked
/// person over `s.horizon_s`, its constant velocity also cross_speedup times
/// faster (up to the fastest it was seen to walk, if faster) and at 0.6
/// times, a walking person also along the ways it walked on from its alike
/// passes (it turns where it turned before). Replaces `out`.
void crossing_forecasts(const MissionContext& ctx, const PersonTracks& tracks, double t_s,
                        const EvasionSettings& s, std::vector<ForecastPath>& out);

/// Port declarations for the registrations above.
PortSpec input_port(std::string name, PortType type, bool required, std::string description);
PortSpec output_port(std::string name, PortType type, std::string description);
/// A registry's algorithm names with `first` moved to the front (the
/// component's default algorithm).
std::vector<std::string> with_default(std::vector<std::string> names, const std::string& first);

/// All of the above. `context` must outlive the registry and every component
/// it creates.
ComponentRegistry make_executive_registry(MissionContext& context);

}  // namespace strata
