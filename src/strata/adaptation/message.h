#pragma once
/// @file
/// The messages that travel over the adaptation layer's channels (SPEC §1.1):
/// a closed set of port types and one value type per port type, held in a
/// `std::variant` so that a channel carries plain values and a type mismatch is
/// caught when the system is built, not when a message arrives.
///
/// Each port also exposes named numeric *variables* that mode-switch
/// predicates read (`plan_feasible`, `min_person_distance`, ...). The rule is
/// fixed per port type, so the variables of a component type follow from its
/// port declaration alone (see variable_names()).

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "strata/core/geometry.h"
#include "strata/core/person_forecast.h"

namespace strata {

/// The type of a port. The order matches the alternatives of `Message`.
enum class PortType : int {
  kPose = 0,             ///< Pose2: a robot pose estimate
  kPersonTracks,         ///< PersonTracks: the persons perceived now
  kPlan,                 ///< PlanMessage: the planning layer's action plan
  kReferenceTrajectory,  ///< ReferenceTrajectory: y for the control layer
  kMpcResult,            ///< MpcResultMessage: one MPC solve
  kFlag,                 ///< bool: a status flag (goal_reached, ...)
  kNumber,               ///< double: any scalar (a distance, a count, ...)
  kPersonForecasts,      ///< PersonForecasts: every tracked person's forecast
  kVelocity,             ///< RobotVelocity: the input the robot is driving now
};

/// One tracked person: position and velocity estimate (m, m/s).
struct PersonTrack {
  std::string name{};
  /// The tracker's number for the person, stable for a mission while the
  /// person comes and goes (−1: not assigned); its place in a list is not.
  int id = -1;
  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  double radius_m = 0.25;
};
using PersonTracks = std::vector<PersonTrack>;

/// The planning layer's answer for one goal. `feasible` is false when no plan
/// exists; `reason` then says why (feasibility flows up, SPEC §1.1).
struct PlanMessage {
  bool feasible = false;
  std::string goal{};              ///< the goal's name (a place)
  std::vector<int> actions{};      ///< action indices of the planning layer
  std::vector<Pose2> waypoints{};  ///< the state path, one pose per action end
  std::string reason{};
};

/// A reference trajectory y sampled every dt_s seconds.
struct ReferenceTrajectory {
  double dt_s = 0.1;
  std::vector<Pose2> poses{};
};

/// The input the robot is driving with (odometry): with acceleration limits
/// the next input can only be a step away from it.
struct RobotVelocity {
  double speed_m_s = 0.0;
  double turn_rate_rad_s = 0.0;
};

/// The outcome of one MPC solve as the adaptation layer sees it.
struct MpcResultMessage {
  bool feasible = false;
  /// The passive-safety check replaced the solver's input by braking.
  bool braking = false;
  double speed_m_s = 0.0;        ///< first input u1
  double turn_rate_rad_s = 0.0;  ///< first input u2
  double cost = 0.0;             ///< J
  double solve_time_us = 0.0;
  int iterations = 0;
};

/// A message on a channel; `index()` equals the PortType's value.
using Message = std::variant<Pose2, PersonTracks, PlanMessage, ReferenceTrajectory,
                             MpcResultMessage, bool, double, PersonForecasts, RobotVelocity>;

/// Predicate variables by name (sorted; lookups by string_view).
using VariableMap = std::map<std::string, double, std::less<>>;

/// The port type of a message.
PortType type_of(const Message& message);

/// The YAML/diagnostic spelling: "pose", "person_tracks", "plan",
/// "reference_trajectory", "mpc_result", "flag", "number", "person_forecasts",
/// "velocity".
const char* to_string(PortType type);

/// Parses the spelling of to_string(); nullopt when unknown.
std::optional<PortType> port_type_from_string(std::string_view text);

/// The variables a port named `port` of type `type` exposes:
///   flag, number      → `port`
///   pose              → `port_x`, `port_y`, `port_phi`
///   person_tracks     → `port_count`
///   plan              → `port_feasible`, `port_length` (number of actions)
///   reference_traj.   → `port_length` (number of poses)
///   mpc_result        → `port_feasible`, `port_braking`, `port_cost`, `port_solve_time_us`
///   person_forecasts  → `port_count`
///   velocity          → `port_speed`, `port_turn_rate`
/// Flags and `*_feasible` are 1 for true and 0 for false.
std::vector<std::string> variable_names(std::string_view port, PortType type);

/// Writes the variables of `message`, sent on a port named `port`, into `out`
/// (the same names as variable_names(port, type_of(message))).
void append_variables(std::string_view port, const Message& message, VariableMap& out);

}  // namespace strata
