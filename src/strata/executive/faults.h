#pragma once
/// @file
/// Faults in the loop (issue 16): a mission's FaultSpecs (scenario/fault_spec.h)
/// as a schedule the executive's boundaries ask by simulated time.
///
///   sensor_dropout   robot_sensor measures no person (each one's position is
///                    NaN, "not measured"): the tracker coasts its tracks, and
///                    the sensor's `blind_s` rises, which
///                    the default mode switch diagram answers by braking to rest
///                    (mode `blind`) until measurements come again
///   person_jump      robot_sensor reports the person nearest the robot off by
///                    offset_m, in a direction drawn from the mission's seed
///   nan_measurement  the pose and every person measurement are NaN; the sensor
///                    keeps the last finite pose, the tracker rejects the NaN
///   solver_timeout   every MPC solve returns MpcStatus::kTimeout with the
///                    braking fallback (fault_solver.h)
///   slow_tick        the control loop (sense .. MPC, the mode switch) runs only
///                    every factor · Δt, while the world goes on at Δt: time
///                    does not wait for a late computer. A command is valid for
///                    the Δt it was computed (and checked) for; on the ticks
///                    without a fresh one the base brakes, as a robot base's
///                    command timeout does. Holding the command instead drove
///                    the kitchen's robot into a wall at factor 5 (0.5 s of a
///                    set-point checked for 0.1 s, with a 0.02 m static margin).
///
/// A fault is active on the ticks t_k with at_s ≤ t_k < at_s + duration_s
/// (the one-tick kinds: the first tick at or after at_s). The executive calls
/// advance() once per tick, which traces `fault_start` and `fault_end` events
/// (detail: the fault's compact form) and records what was applied.

#include <cstdint>
#include <string>
#include <vector>

#include "strata/core/geometry.h"
#include "strata/scenario/fault_spec.h"

namespace strata {

struct RunTrace;

/// A fault of the mission and what became of it.
struct AppliedFault {
  FaultSpec spec{};
  double start_s = -1.0;  ///< the tick it began, -1 if the mission ended before
  double end_s = -1.0;    ///< the first tick without it, -1 if still active at the end
  int person = -1;        ///< person_jump: the person moved (index in the scenario)
};

/// The mission's streams: sensing derives 0 and person i derives 1 + i
/// (simulator.h) with at most kMaxPersons persons; the faults' streams lie far
/// above (the ASCII of "fault" and "faulu"), so that injecting faults leaves
/// the persons' walks and the sensing noise as they were.
inline constexpr std::uint64_t kFaultStream = 0x6661756c74;
inline constexpr std::uint64_t kFaultDrawStream = 0x6661756c75;

/// One fault drawn from a mission's seed (campaign --faults random): the kind
/// uniformly, at_s uniform in [5, 60) s (within every kitchen mission, after
/// the robot has set off), and its argument uniform in the ranges
/// sensor_dropout 1–5 s, person_jump 0.5–3 m, solver_timeout 0.5–3 s,
/// slow_tick 1–5 s with a factor 2–5 (a pedestrian's reaction time of about
/// 1 s at most doubled, up to ten times the controller's 0.1 s period).
FaultSpec draw_random_fault(std::uint64_t seed);

class FaultSchedule {
 public:
  FaultSchedule(std::vector<FaultSpec> faults, double dt_s, std::uint64_t seed);

  bool empty() const { return faults_.empty(); }
  bool has(FaultKind kind) const;

  /// Marks the faults that begin or end at tick t_s, tracing their events.
  void advance(double t_s, RunTrace& trace);

  bool dropout(double t_s) const { return active(FaultKind::kSensorDropout, t_s) >= 0; }
  bool nan_measurement(double t_s) const { return active(FaultKind::kNanMeasurement, t_s) >= 0; }
  bool solver_timeout(double t_s) const { return active(FaultKind::kSolverTimeout, t_s) >= 0; }
  /// The control period in units of Δt at t_s: the largest active slow_tick
  /// factor, 1 when none.
  double tick_factor(double t_s) const;

  /// The sensor's measurement at t_s under the active faults: false when the
  /// frame of person measurements is dropped (every person NaN: not
  /// measured); else `pose` and `persons` corrupted by an active person_jump
  /// (the person nearest the pose among those `present`, all when it is
  /// shorter) or nan_measurement.
  bool corrupt(double t_s, Pose2& pose, std::vector<Vec2>& persons,
               const std::vector<bool>& present = {});

  const std::vector<AppliedFault>& faults() const { return faults_; }

 private:
  /// Index of the first fault of `kind` active at t_s, or -1.
  int active(FaultKind kind, double t_s) const;
  double end_of(const FaultSpec& f) const;

  std::vector<AppliedFault> faults_;
  std::vector<bool> started_;
  std::vector<bool> ended_;
  std::vector<double> jump_angle_;  ///< direction of each person_jump, rad
  double dt_s_;
};

}  // namespace strata
