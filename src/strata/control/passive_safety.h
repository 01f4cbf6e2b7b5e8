#pragma once
/// @file
/// Passive motion safety (Fraichard 2007; Bouraine, Fraichard & Salhi 2012):
/// if a contact happens, the robot is at rest. A robot with acceleration
/// limits needs time and room to stop, so every input it applies must leave
/// a braking manoeuvre — decelerating at the limits to rest — that stays
/// clear of every forecast hypothesis of every person until the robot
/// stands. A state from which no such manoeuvre exists is an inevitable
/// collision state (ICS) for the forecasts; the check keeps the robot out of
/// them as long as the persons move as one of the hypotheses says.

#include <span>

#include "strata/core/person_forecast.h"
#include "strata/hybrid/robot.h"
#include "strata/world/distance_field.h"

namespace strata {

/// What the braking check looks at.
struct BrakingCheckConfig {
  double dt_s = 0.1;  ///< the control step
  /// Hypotheses below this weight are not checked, except each person's
  /// most likely one, which always is.
  double min_weight = 0.15;
  double slow_radius_m = 0.8;  ///< the z2 guard around the hypotheses
  int substeps = 10;           ///< checks per Δt along the manoeuvre
  /// Extra clearance beyond both radii, m.
  double margin_m = 0.0;
  /// The static map the manoeuvre must stay clear of too (borrowed; nullptr:
  /// persons only). A base with acceleration limits slides on while it
  /// brakes, so a wall ahead is as much a reason to brake now as a person.
  const DistanceField* map = nullptr;
};

/// The input one step of braking after `u`: each component towards zero at
/// its acceleration limit (at once with an infinite limit).
RobotInput braking_input(const RobotParams& robot, const RobotInput& u, double dt_s);

struct BrakingCheck {
  bool safe = true;
  /// Smallest clearance beyond both radii (and the margin) along the
  /// manoeuvre while the robot moves, m (+∞ with no person).
  double clearance_m = 0.0;
  std::string person{};  ///< whose hypothesis came closest
  double stop_s = 0.0;   ///< time until rest from now
  /// The manoeuvre runs (deeper) into a static obstacle of the map.
  bool hits_map = false;
};

/// Checks "apply `u` (already rate-limited) for one Δt from state x, then
/// brake to rest" against every hypothesis of weight ≥ min_weight and each
/// person's most likely hypothesis whatever its weight, at
/// sub-steps, from time t_s on. The locations follow the z2 guard around the
/// checked hypotheses (z2 halves the motion). With a map, the manoeuvre is
/// unsafe too where the robot's disc would touch an obstacle and be deeper
/// in it than at the start (a robot grazing a wall may still back away).
/// A robot already at rest with u = 0 is safe by definition: a contact then
/// is not its doing.
BrakingCheck check_braking(const RobotParams& robot, const RobotState& x, const RobotInput& u,
                           std::span<const PersonForecast> persons, double t_s,
                           const BrakingCheckConfig& config);

/// The result of filtering one command.
struct SafeCommand {
  RobotInput input = RobotInput::Zero();  ///< what to apply (rate-limited)
  bool braking = false;                   ///< the wanted input was not safe: braking instead
  bool ics = false;  ///< not even braking was safe (an inevitable collision state)
};

/// The passive-safety filter: `wanted` (rate-limited from `current`) if its
/// braking manoeuvre is safe, else braking; `ics` when braking is not safe
/// either (the robot brakes anyway: it is the manoeuvre that stops it soonest).
/// A non-finite `wanted` is never applied.
SafeCommand passive_safety(const RobotParams& robot, const RobotState& x, const RobotInput& current,
                           const RobotInput& wanted, std::span<const PersonForecast> persons,
                           double t_s, const BrakingCheckConfig& config);

}  // namespace strata
