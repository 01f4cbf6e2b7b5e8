#pragma once
/// @file
/// The world simulator: the robot's hybrid automaton (hybrid/robot_automaton.h)
/// and the persons' automata (hybrid/person.h) of a scenario, stepped together
/// at the control step Δt (scenario.control.dt_s, the paper's 0.1 s).
///
/// One step from t_k to t_{k+1}:
///   1. the shared variable kPersonPositionsVar is set to the persons'
///      positions at t_k;
///   2. the robot automaton steps with u(t_k) (its z1 ↔ z2 guards read those
///      positions, see automaton.h for the step semantics);
///   3. every person automaton steps with what it perceives at t_k: the
///      distance field, the other persons (positions and velocities) and the
///      robot (its pose at t_k and the velocity of its last step); whether a
///      person's model uses them is its own (hybrid/person_model.h).
/// Starts: a person starts at route[0] unless its disc would come within one
/// step of closing speed (both at full speed for Δt) of the robot's start or
/// of a person placed before it; then its start is drawn again, uniformly
/// along its route, until it is clear (no mission begins with a contact).
/// Recorded persons (the scenario's crowd, scenario/crowd.h) follow the
/// persons: entries: the tracks present during the run, which starts at the
/// recording's draw_crowd_start_s; they start where their recording is and are
/// never moved. A person is present only while its model says so
/// (PersonAutomaton::present()): an absent person is no body to the robot's
/// z2 guard, to the other persons or to the sensor.
/// Randomness: the persons draw from Rng(seed).derive(1 + i) (person i),
/// redrawn starts from that stream's derive(2), the crowd's start from
/// Rng(seed).derive(kCrowdStream) (its person j from that stream's
/// derive(1 + j)), and sensing from Rng(seed).derive(0), so the same scenario
/// and seed give the same run bit for bit, and adding sensing calls does not
/// change the walks.

#include <cstdint>
#include <span>
#include <vector>

#include "strata/core/geometry.h"
#include "strata/core/rng.h"
#include "strata/hybrid/automaton.h"
#include "strata/hybrid/person.h"
#include "strata/hybrid/robot.h"
#include "strata/scenario/scenario.h"

namespace strata {

class WorldSimulator {
 public:
  /// Starts at t = 0 with the robot at scenario.robot_start, in the location
  /// whose invariant holds there, and every person at its start (above).
  /// Keeps a pointer to scenario.distance_field (the persons' walls): the
  /// scenario must outlive the simulator. Throws InputError when a person's
  /// route has no point clear of the robot's start and the other persons.
  /// horizon_s: how long the run may last, for the crowd's start (0: the
  /// scenario's duration_s).
  WorldSimulator(const Scenario& scenario, std::uint64_t seed, double horizon_s = 0.0);

  /// The stream of the crowd's draws, beyond the persons' 1 + i.
  static constexpr std::uint64_t kCrowdStream = 1u << 20;

  /// Advances the world by one Δt with robot input u commanded: the base
  /// applies limit_input_rate(robot, robot_input(), u, Δt) (hybrid/robot.h),
  /// so it cannot stop or turn at once when its acceleration is limited.
  StepResult step(const RobotInput& u);

  double dt_s() const { return dt_s_; }
  /// t_k = k·Δt (computed from k, so it does not drift).
  double time_s() const { return static_cast<double>(steps_) * dt_s_; }
  std::int64_t step_count() const { return steps_; }

  /// The input applied in the last step (zero before the first: the robot
  /// starts at rest), what the MPC's previous_input is.
  const RobotInput& robot_input() const { return applied_input_; }
  RobotState robot_state() const { return {robot_.x[0], robot_.x[1], robot_.x[2]}; }
  Pose2 robot_pose() const { return {robot_.x[0], robot_.x[1], robot_.x[2]}; }
  RobotLocation robot_location() const { return static_cast<RobotLocation>(robot_.location); }
  const HybridAutomaton& robot_automaton() const { return robot_ha_; }
  const RobotParams& robot_params() const { return robot_params_; }

  std::span<const PersonAutomaton> persons() const { return persons_; }
  /// Every person's position, absent ones included (where they left or will
  /// appear: check persons()[i].present() before using one).
  std::vector<Vec2> person_positions() const;
  /// The recorded time at t = 0 of the crowd's replay; NaN without a crowd.
  double crowd_start_s() const { return crowd_start_s_; }
  /// The robot's velocity over its last step, m/s (zero before the first).
  Vec2 robot_velocity() const { return robot_velocity_; }
  /// The persons' positions as a sensor reports them: each coordinate with
  /// Gaussian noise of the scenario's measurement_noise_m; NaN for an absent
  /// person (nothing to sense, and no draw).
  std::vector<Vec2> sense_person_positions();

 private:
  RobotParams robot_params_;
  HybridAutomaton robot_ha_;
  HybridState robot_;
  std::vector<PersonAutomaton> persons_;
  std::vector<PersonBody> bodies_;  // scratch: the persons at t_k
  std::vector<PersonBody> others_;  // scratch: all but the one stepped
  const DistanceField* walls_ = nullptr;
  Vec2 robot_velocity_ = Vec2::Zero();
  RobotInput applied_input_ = RobotInput::Zero();
  SharedVariables shared_;
  Rng sensing_rng_;
  double crowd_start_s_;
  double noise_m_;
  double dt_s_;
  std::int64_t steps_ = 0;
};

}  // namespace strata
