#pragma once
/// @file
/// A person walking through the scene: a hybrid automaton without inputs
/// (SPEC §1.3, "environment parts are automata without inputs") that follows a
/// route of waypoints. It does not react to the robot.
///
/// State x = (px, py, vx, vy, timer, target), locations and transitions:
///
///   walk:  p moves towards route[target] at |v| (landing exactly on it), timer -= Δt
///   stand: v = 0, timer -= Δt
///
///   walk → stand  "arrive"      (priority 1) guard p = route[target];
///                                reset v = 0, timer = dwell ~ U[dwell_min, dwell_max]
///   walk → walk   "change_pace" (priority 0) guard timer ≤ 0;
///                                reset |v| ~ U[speed_min, speed_max], timer ~
///                                Exp(pace_change_mean_s)
///   stand → walk  "depart"      guard timer ≤ 0 and the route is not finished;
///                                reset target = the next waypoint, |v| ~ U[speed_min, speed_max],
///                                timer ~ Exp(pace_change_mean_s)
///
/// The next waypoint after i is i + 1, except with probability
/// skip_probability i + 2 (a skipped waypoint) and with probability
/// turn_back_probability i − 1 (the person turns back and repeats a leg).
/// With loop the route is cyclic; without it the person stops for good at the
/// last waypoint. The person starts standing at route[0] with a drawn dwell.
/// Every draw comes from the Rng given at construction, so a seed fixes the run.

#include <memory>
#include <string>
#include <vector>

#include "strata/core/geometry.h"
#include "strata/core/rng.h"
#include "strata/hybrid/automaton.h"

namespace strata {

/// The parameters of one person (the scenario file's `persons:` entries).
struct PersonParams {
  std::string name;
  double radius_m = 0.25;
  std::vector<Vec2> route;  ///< waypoints, walked in order (loop = true: cyclic)
  bool loop = true;
  double speed_min_m_s = 0.4, speed_max_m_s = 1.0;  ///< walking speed drawn per leg
  double dwell_min_s = 0.0, dwell_max_s = 2.0;      ///< standing time drawn per waypoint
  double skip_probability = 0.05;                   ///< chance to skip the next waypoint
  double turn_back_probability = 0.05;  ///< chance to walk back to the previous waypoint
  double pace_change_mean_s = 6.0;      ///< mean time between pace changes mid-leg; 0: never
};

enum class PersonLocation : int { kWalk = 0, kStand = 1 };
const char* to_string(PersonLocation z);

class PersonAutomaton {
 public:
  /// Throws std::invalid_argument on an empty route, non-finite waypoints,
  /// or ranges that are empty, negative or not finite.
  PersonAutomaton(PersonParams params, Rng rng);
  PersonAutomaton(const PersonAutomaton& other);
  PersonAutomaton& operator=(const PersonAutomaton& other);
  PersonAutomaton(PersonAutomaton&&) noexcept;
  PersonAutomaton& operator=(PersonAutomaton&&) noexcept;
  ~PersonAutomaton();

  /// One step of the automaton's semantics (automaton.h), dt_s > 0.
  void step(double dt_s);

  Vec2 position() const;
  /// The walking velocity (zero while standing), m/s.
  Vec2 velocity() const;
  PersonLocation location() const;
  /// Index of the waypoint walked to (or stood at).
  int target_waypoint() const;
  const PersonParams& params() const;
  const HybridAutomaton& automaton() const;
  const HybridState& state() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace strata
