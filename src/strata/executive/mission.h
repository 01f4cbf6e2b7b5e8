#pragma once
/// @file
/// The executive: the nested feedback loop of SPEC §3 run as a mission.
/// One tick every Δt:
///
///   1. the System of the current mode steps (adaptation/system.h): sense
///      (robot_sensor, noisy persons) → identify (person_tracker) → tasks →
///      plan or replan when triggered (rl_planner) → knowledge base + MPC
///      (mpc) or hold (hold_position);
///   2. the command of the active actuator is read (the first MPC input);
///   3. the mode switch diagram is evaluated (ModeController) — a switch
///      re-wires the system for the next tick;
///   4. the world steps (WorldSimulator) with the command, and the step is
///      checked for contacts: the robot's and each person's motion between the
///      ticks as linear segments (min_distance_linear_motion), the static map
///      through the distance field at points along the robot's segment.
///
/// The components, the channels and the modes come from the scenario's
/// `adaptation:` block (default_adaptation_yaml() when it has none). The
/// mission ends when every delivery is done or unreachable, or at the time
/// limit (executive.max_mission_s; scenario.duration_s for a scenario without tasks).
///
/// Faults (faults.h: the scenario's and MissionOptions::faults) are injected at
/// the boundaries: the sensor, the MPC solver, the tick. Whatever a component
/// sends, a command that is not finite is replaced by braking before it is applied.

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "strata/adaptation/system.h"
#include "strata/control/flow_map.h"
#include "strata/executive/executive_config.h"
#include "strata/executive/faults.h"
#include "strata/executive/run_trace.h"
#include "strata/scenario/scenario.h"

namespace strata {

class ExperienceStore;
class PlanningLayer;

struct MissionOptions {
  std::optional<std::uint64_t> seed{};  ///< default: the scenario's seed
  ExecutiveConfig executive{};
  /// Borrowed; built from the scenario when null. Must be built from a
  /// scenario with the same map, robot and planning block.
  PlanningLayer* planning = nullptr;
  std::ostream* trajectory_csv = nullptr;  ///< trajectory.csv rows (trajectory_csv.h)
  bool record_samples = true;              ///< keep the poses of every tick (figures)
  /// Faults to inject besides the scenario's `faults:` (faults.h).
  std::vector<FaultSpec> faults{};
  /// Borrowed; the experience store the mission reads when it starts (the
  /// planner's Q-tables, the knowledge base's situations: mission_experience.h)
  /// and writes what it learned into when it ends. nullptr: no experience.
  ExperienceStore* experience = nullptr;
  bool experience_read_only = false;
  /// Called after every mode switch with the re-configured system.
  std::function<void(const ModeSwitchRecord&, const System&)> on_switch{};
};

/// The numbers of `strata run --json`.
struct MissionSummary {
  int deliveries_done = 0;
  int deliveries_total = 0;
  int deliveries_unreachable = 0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  /// CPU time (user + system) of the mission's thread over the same span as
  /// wall_time_s: a mission runs on one thread, so this is what the process
  /// spent on it, also when a campaign runs several missions at once.
  double cpu_time_s = 0.0;
  double distance_m = 0.0;
  int mode_switches = 0;
  std::int64_t replans = 0;
  int collisions_static = 0;
  int collisions_person = 0;         ///< contacts (entering contact) with persons
  int collisions_person_moving = 0;  ///< ... while the robot moved faster than 0.05 m/s
  /// collisions_person by cause (social_metrics.h): the robot moved towards
  /// the person, or it did not (at rest, or moving away).
  int contacts_robot_on_person = 0;
  int contacts_person_on_robot = 0;
  double min_person_clearance_m = 0.0;
  /// The social-navigation metrics (social_metrics.h).
  double intimate_intrusion_s = 0.0;
  double personal_intrusion_s = 0.0;
  double freezing_s = 0.0;
  double freezing_fraction = 0.0;  ///< freezing_s / sim_time_s
  /// Failure to progress (social_metrics.h StallMeter) and its share of sim_time_s.
  double stalled_s = 0.0;
  double stalled_fraction = 0.0;
  /// The base that ran (hybrid/robot.h): +∞ is the paper's instant stop.
  double robot_accel_limit_m_s2 = 0.0;
  double robot_turn_accel_limit_rad_s2 = 0.0;
  /// sim_time_s when every delivery was done, NaN otherwise.
  double time_to_complete_s = 0.0;
  /// The time limit ended the mission with deliveries neither done nor
  /// found unreachable.
  bool timeout = false;
  double mpc_median_us = 0.0;
  double mpc_p99_us = 0.0;
  std::int64_t mpc_solves = 0;
  std::int64_t infeasible_solves = 0;
  /// Ticks whose command passive safety replaced by braking, and ticks with
  /// no braking manoeuvre clear of the forecasts (control/passive_safety.h).
  std::int64_t braking_ticks = 0;
  std::int64_t braking_ics_entered = 0;
  std::int64_t kb_hits = 0;
  std::int64_t kb_lookups = 0;
  /// Learning episodes the planner ran over the mission (plans and replans).
  std::int64_t planning_episodes = 0;
  /// With an experience store: the Q-tables read from it, the situations
  /// the knowledge base started with, and the seconds of plan following
  /// whose observed cost entered the delay map (mission_experience.h).
  std::int64_t experience_tables_loaded = 0;
  std::int64_t experience_situations_loaded = 0;
  double experience_observed_s = 0.0;
  /// The MPC solve times (wall, µs) by where the command came from: the
  /// solver's optimised answer, a knowledge-base hit (no optimisation), or
  /// the braking fallback (the solver's answer was unusable).
  struct MpcTimes {
    std::int64_t solves = 0;
    double median_us = 0.0;
    double p99_us = 0.0;
    double total_us = 0.0;
  };
  MpcTimes mpc_optimised{}, mpc_kb_hit{}, mpc_fallback{};
  double mpc_total_us = 0.0;  ///< all MPC solves of the mission together
  /// Every delivery done within the time limit, with no contact of either
  /// kind and none with a static obstacle.
  bool success = false;
  std::string final_mode{};
  /// The faults that began during the mission, in compact form (fault_spec.h).
  std::vector<std::string> faults{};
};

/// The robot and the persons at one tick.
struct TickSample {
  double time_s = 0.0;
  Pose2 robot{};
  std::vector<Vec2> persons{};  ///< MissionResult::person_names order; NaN: absent
  std::string mode{};
  RobotLocation location = RobotLocation::kZ1;
  RobotInput command = RobotInput::Zero();  ///< applied from this tick to the next
};

struct MissionResult {
  std::string scenario{};
  std::uint64_t seed = 0;
  /// The world's persons (the scenario's, then the recorded ones of the
  /// crowd that this run meets), the order of TickSample::persons.
  std::vector<std::string> person_names{};
  std::vector<double> person_radii{};
  /// The recorded time at t = 0 of the crowd's replay; NaN without a crowd.
  double crowd_start_s = std::numeric_limits<double>::quiet_NaN();
  double robot_radius_m = 0.0;
  MissionSummary summary{};
  RunTrace trace{};
  std::vector<TickSample> samples{};   ///< every tick (when record_samples)
  std::vector<std::string> modes{};    ///< the diagram's leaf modes
  std::vector<AppliedFault> faults{};  ///< every fault of the mission and when it was active
  /// The map of dynamics: the experience store's (when there is one) plus
  /// what this mission's trackers observed.
  FlowMap flow_map{};
};

/// Runs the mission. Throws InputError for a bad adaptation block or tasks.
MissionResult run_mission(const Scenario& scenario, const MissionOptions& options = {});

/// The mode switch diagram used when a scenario has no `adaptation:` block:
/// the built-in kitchen's (scenarios/kitchen.yaml), its one source. The YAML
/// text of the whole scenario; the diagram is its `adaptation:` block.
std::string_view default_adaptation_yaml();

}  // namespace strata
