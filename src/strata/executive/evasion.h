#pragma once
/// @file
/// Evasion of walking persons over a horizon longer than the MPC's.
///
/// Persons do not yield. A robot that stops in a walking person's way (the
/// braking fallback of an infeasible MPC, a pick, a wait) is walked into,
/// and the MPC's 1 s horizon sees the person too late for an escape: near a
/// person the robot is in z2 (half speed and half turn rate), so stepping
/// 0.65 m out of a path it faces along takes about 2-3 s. The executive
/// therefore forecasts every tracked person over a few seconds (constant
/// velocity; persons slower than walking_speed_m_s count as standing) and
///
///  - flags a threat when a walking person's forecast comes closer to the
///    robot's current spot than the margin (standing_threat());
///  - escapes by a receding-horizon search over open-loop manoeuvres
///    (EvasionPlanner): turn and/or drive, then drive straight or stop,
///    simulated with the robot's flow f(z, x, u) including the z2 slow-down
///    of the forecast positions, scored by the smallest predicted clearance.
///
/// The safety margin of a forecast grows with its lead time by growth_m_s
/// per second (a person's heading and pace are less certain the further
/// ahead). Clearances are beyond both radii.

#include <functional>
#include <span>
#include <vector>

#include "strata/core/geometry.h"
#include "strata/hybrid/robot.h"
#include "strata/world/distance_field.h"

namespace strata {

/// A tracked person: position, velocity estimate and radius.
struct MovingDisc {
  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  double radius_m = 0.25;
};

struct EvasionSettings {
  double dt_s = 0.1;
  double horizon_s = 3.0;           ///< forecast and manoeuvre length
  double margin_m = 0.2;            ///< clearance wanted beyond both radii
  double growth_m_s = 0.02;         ///< margin growth per second of lead time
  double walking_speed_m_s = 0.15;  ///< slower persons count as standing
  double static_margin_m = 0.02;    ///< clearance wanted from static obstacles

  int steps() const;  ///< forecast steps: ceil(horizon_s / dt_s), at least 1
};

/// One hypothesis of a person's motion: positions at t, t + dt, ..,
/// t + steps·dt. A person may have several (person_trails.h).
struct ForecastPath {
  int person = 0;
  double radius_m = 0.25;
  bool walking = false;  ///< the margin grows with lead time (a standing person's does not)
  std::vector<Vec2> positions{};
  /// The person's own motion (constant velocity, standing when it stands)
  /// rather than an alternative (a way it may take instead): when no escape
  /// is clear of every hypothesis, the one clear of the primary ones wins.
  bool primary = true;
};

/// The constant-velocity hypothesis of a tracked person (standing when
/// slower than walking_speed_m_s).
ForecastPath constant_velocity_forecast(int person, const MovingDisc& p, const EvasionSettings& s);

/// The smallest margin-adjusted clearance min_t (clearance(t) − growth·t) of
/// a robot standing at `at` to the walking hypotheses approaching it, and
/// whether it is below the margin: a hypothesis coming closer than the margin
/// (and at least 0.05 m closer than now).
struct ThreatAssessment {
  bool threat = false;
  double margin_m = 1e6;  ///< the smallest adjusted clearance over approaching hypotheses
  int person = -1;        ///< the most threatening person (−1: none)
};
ThreatAssessment standing_threat(const Vec2& at, double robot_radius_m,
                                 std::span<const ForecastPath> forecasts, const EvasionSettings& s);

/// Receding-horizon escape: plan() chooses a manoeuvre every tick and returns
/// its first input. Among the manoeuvres whose adjusted clearance stays above
/// margin + 0.05 m it takes the one that moves least (standing still when
/// that is safe), else the one with the largest adjusted clearance; the
/// previous manoeuvre, shifted by a tick, competes with a small bonus so the
/// choice does not dither. When no manoeuvre is safe against every
/// hypothesis, the one safe against the primary hypotheses (the persons'
/// own motion) with the largest clearance to the others is taken, if any
/// (the robot, trapped between a walking person and the ways a standing one
/// might take, stood still and was walked into). When even the best manoeuvre comes into contact
/// within 0.3 s it brakes instead: a contact is then the person's doing.
/// Within 0.12 m of a person it moves only to gain clearance, and never
/// closer to any person that near than standing still would be.
class EvasionPlanner {
 public:
  /// `map` is borrowed (nullptr: no static obstacles).
  EvasionPlanner(const RobotParams& robot, const EvasionSettings& settings,
                 const DistanceField* map);
  /// Whether an unsafe situation falls back on the escapes safe against the
  /// primary hypotheses (on by default).
  void set_primary_fallback(bool on) { primary_fallback_ = on; }

  /// Every forecast must have settings.steps() + 1 positions.
  RobotInput plan(const RobotState& x, std::span<const ForecastPath> forecasts);
  /// With a goal: among the safe manoeuvres the one whose end state has the
  /// lowest `to_goal` cost (ties: the least effort) — the robot makes way
  /// while it stays clear; unsafe situations are answered as by plan().
  RobotInput plan(const RobotState& x, std::span<const ForecastPath> forecasts,
                  const std::function<double(const RobotState&)>& to_goal);
  /// Forgets the previous manoeuvre.
  void reset() { previous_.clear(); }

  /// The adjusted clearance of the last chosen manoeuvre, m.
  double last_score() const { return last_score_; }
  /// Whether the last plan() braked because contact looked unavoidable.
  bool last_braked() const { return last_braked_; }

 private:
  struct Scored {
    double score;      // smallest adjusted clearance (−inf: hits a static obstacle)
    double effort;     // distance driven plus turning
    double early_min;  // smallest raw clearance over the first 0.3 s
    double primary;    // smallest adjusted clearance to the primary hypotheses
    RobotState end;    // the state after the manoeuvre
  };
  Scored score(const RobotState& x, std::span<const ForecastPath> forecasts,
               std::span<const RobotInput> inputs, double give_up_below);
  // The robot's location for step k from `p`: z2 when any hypothesis is
  // within the slow radius at step k − 1 (the slower prediction is the safe one).
  RobotLocation location_for_step(const Vec2& p, std::span<const ForecastPath> forecasts,
                                  std::size_t k) const;
  // The smallest clearance over the next two ticks of `inputs`.
  double near_min(const RobotState& x, std::span<const ForecastPath> forecasts,
                  std::span<const RobotInput> inputs) const;
  // Whether `inputs` bring the robot, over the next two ticks, closer to a
  // hypothesis of a person now within the close clearance than standing
  // still would (a contact that motion makes is the robot's).
  bool closes_in(const RobotState& x, std::span<const ForecastPath> forecasts,
                 std::span<const RobotInput> inputs) const;

  RobotParams robot_;
  EvasionSettings s_;
  const DistanceField* map_;
  int steps_;
  std::vector<std::vector<RobotInput>> candidates_;  // fixed manoeuvres
  std::vector<RobotInput> stand_still_;
  std::vector<RobotInput> previous_;
  double last_score_ = 0.0;
  bool last_braked_ = false;
  bool primary_fallback_ = true;
};

}  // namespace strata
