#pragma once
/// @file
/// Scenario files: the world (map, places), the robot, the persons, the
/// tasks and the layers' parameter blocks, loaded and fully validated.
///
/// Format (YAML, snake_case keys, SI units: metres, seconds, radians):
///
///   name: kitchen                 # required, used in run folder names
///   duration_s: 60                # simulated time, (0, 86400]
///   seed: 1                       # non-negative integer, the run's Rng seed
///   map:                          # either a geometric map ...
///     size: [8.0, 6.0]            #   width, height (m); the map spans origin .. origin + size
///     resolution: 0.05            #   m per cell, [0.005, 1]
///     origin: [0.0, 0.0]          #   lower-left corner (optional)
///     border_walls: 0.1           #   thickness of walls around the border (0: none)
///     shapes:                     #   obstacles, each optionally named
///       - {name: table, type: rectangle, center: [4, 3], size: [1.6, 0.9], yaw: 0.0}
///       - {type: circle, center: [1, 1], radius: 0.2}
///       - {type: polygon, points: [[0, 0], [1, 0], [0, 1]]}
///   # map: {map_yaml: maps/lab.yaml}   # ... or a ROS map_server file, relative to this file
///   places:                       # name → approach pose; heading as phi (the paper's φ,
///     table: {x: 4, y: 2.2, phi: 0}   #   from +y towards +x) or yaw (REP-103, from +x)
///   robot:
///     radius: 0.3
///     speed: [-0.2, 1.0]          # input bounds on u1 = v, m/s (min <= 0 < max)
///     turn_rate: [-1.0, 1.0]      # input bounds on u2 = ω, rad/s (min < 0 < max)
///     slow_radius: 0.8            # r_slow of location z2 (the default; hybrid/robot.h says why)
///     start: {x: 1, y: 1, phi: 0}
///   persons:
///     - name: anna
///       radius: 0.25
///       route: [[1, 1], [7, 5]]   # waypoints (at least 2), walked in order
///       loop: true
///       speed: [0.4, 1.0]         # m/s, drawn per leg and at pace changes
///       dwell: [0.0, 2.0]         # s, drawn per waypoint
///       skip_probability: 0.05    # optional, see hybrid/person.h
///       turn_back_probability: 0.05
///       pace_change_mean_s: 6.0
///       model: route              # route (default), social_force or stop_and_go
///       sees_robot: 0.8           # social_force: probability it sees the robot, drawn per mission
///       alert_distance_m: 1.2     # stop_and_go: stands while the robot is this close in front
///   crowd:                        # optional: a recorded crowd replayed around the robot
///     tracks: ../data/pedestrians/eth_hotel.csv   # (scenario/crowd.h), relative to this file
///     frame_s: 0.4
///     transform: {x: 5.25, y: 12.31, theta: 0.0}  # scene → world
///     start_s: 120                # optional; drawn per run (seed) when absent
///     ids: all                    # or a list of track ids
///   sensing: {measurement_noise: 0.02}   # std-dev of sensed person positions, m
///   tasks:
///     - {object: plate, from: kitchenette, to: table}
///   planning: {...}               # PlanningConfig fields (planning/planning_config.h)
///   control: {...}                # ControlConfig fields
///   knowledge_base: {...}         # KnowledgeConfig fields
///   executive: {max_mission_s: 900}   # ExecutiveConfig fields (executive/executive_config.h),
///                                 #   kept as raw YAML; read by executive/settings.h
///   adaptation: {...}             # kept as raw YAML for the adaptation layer
///
/// `duration_s` limits a scenario without tasks; a mission (a scenario with
/// tasks) runs until its tasks are done or executive.max_mission_s has
/// passed. A key that has no effect so is listed in Scenario::unused.
///
/// Validation checks everything and throws the FIRST problem found as an
/// InputError `file:line:column: field: what is wrong`: unknown keys (with a
/// "did you mean"), wrong types, NaN/inf, out-of-range or non-positive sizes,
/// absurd map sizes (before allocating), missing map files, shapes entirely
/// outside the map, the start or a place off the map or overlapping an
/// obstacle, places unreachable from the start (flood fill with the robot's
/// radius), person waypoints and route legs through obstacles, unknown place
/// names in tasks, a crowd's missing or malformed tracks file (its own
/// `file:line:` error), unknown track ids, a start_s outside the recording
/// and recorded positions off the map or inside an obstacle. Type and range errors of every block
/// come before the geometric checks, which need the whole map.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "strata/control/control_config.h"
#include "strata/core/error.h"
#include "strata/core/geometry.h"
#include "strata/hybrid/person.h"
#include "strata/hybrid/robot.h"
#include "strata/knowledge/knowledge_config.h"
#include "strata/planning/planning_config.h"
#include "strata/scenario/crowd.h"
#include "strata/world/distance_field.h"
#include "strata/world/occupancy_grid.h"
#include "strata/world/places.h"
#include "strata/world/shapes.h"

namespace strata {

/// A named place and its approach pose (paper heading φ).
using PlaceSpec = Place;
/// A person of the scenario: the parameters of its PersonAutomaton.
using PersonSpec = PersonParams;

struct TaskSpec {
  std::string object;
  std::string from;  ///< place name
  std::string to;    ///< place name
};

/// An obstacle of a geometric map (name may be empty).
struct ShapeSpec {
  std::string name;
  Shape shape;
};

struct Scenario {
  std::string name;    ///< "kitchen"
  std::string source;  ///< file path, or "<builtin kitchen>"
  /// What the loader accepted but a user may not mean (a map_server key it
  /// does not know, as map_server ignores it), one line each.
  std::vector<std::string> warnings;
  OccupancyGrid grid;             ///< the static map
  DistanceField distance_field;   ///< of `grid`
  std::vector<ShapeSpec> shapes;  ///< the obstacles of a geometric map, border walls first
  std::string map_yaml_path;      ///< the ROS map file when the map came from one, else ""
  std::vector<PlaceSpec> places;
  RobotParams robot;
  Pose2 robot_start;
  std::vector<PersonSpec> persons;
  /// The recorded crowd; its persons are made per run (WorldSimulator),
  /// after `persons`, since which tracks a run meets depends on its start.
  std::optional<CrowdSpec> crowd;
  double measurement_noise_m = 0.02;  ///< std-dev of sensed person positions
  std::vector<TaskSpec> tasks;
  double duration_s = 60.0;
  std::uint64_t seed = 1;
  PlanningConfig planning;
  ControlConfig control;
  KnowledgeConfig knowledge_base;
  YAML::Node adaptation;  ///< raw `adaptation:` block (parsed by the adaptation layer)
  YAML::Node executive;   ///< raw `executive:` block (read by executive/settings.h)
  /// Keys written in the file that have no effect on what `run` does with
  /// it (`duration_s` in a scenario with tasks), one line each,
  /// `file:line:column: key: why`. `validate` reports them.
  std::vector<std::string> unused;

  /// The place called `name`, or nullptr.
  const PlaceSpec* find_place(std::string_view name) const;
};

/// Caps on the sizes a scenario may ask for (checked before allocating).
inline constexpr std::size_t kMaxScenarioFileBytes = 16u * 1024u * 1024u;
inline constexpr std::size_t kMaxShapes = 10000;
inline constexpr std::size_t kMaxPolygonPoints = 10000;
inline constexpr std::size_t kMaxPlaces = 1000;
inline constexpr std::size_t kMaxPersons = 100;
inline constexpr std::size_t kMaxRouteWaypoints = 1000;
inline constexpr std::size_t kMaxTasks = 10000;
inline constexpr double kMaxSimulationSteps = 1e7;  ///< duration_s / control.dt_s

/// Loads and validates a scenario file; `path` is used verbatim in messages
/// and a relative `map_yaml` is resolved against its folder. Throws InputError.
Scenario load_scenario_file(const std::string& path);
/// Loads and validates scenario text; `source_name` names it in messages and
/// a relative `map_yaml` is resolved against the current directory.
Scenario load_scenario_text(const std::string& yaml, const std::string& source_name);
/// The built-in kitchen (scenarios/kitchen.yaml, embedded at build time).
Scenario builtin_kitchen();
/// The embedded text of scenarios/kitchen.yaml.
std::string_view builtin_kitchen_yaml();

/// One line describing a loaded scenario, e.g.
/// "kitchen: map 8 x 6 m (160 x 120 cells, 0.05 m), 5 places, 2 persons, 6 tasks", and
/// for a scenario without tasks its duration_s: "..., 0 tasks, 60 s". Map sizes
/// are printed with the decimals of the resolution (core/number_text.h).
std::string scenario_summary(const Scenario& scenario);

}  // namespace strata
