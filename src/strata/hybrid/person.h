#pragma once
/// @file
/// A person walking through the scene: a hybrid automaton without inputs
/// (SPEC §1.3, "environment parts are automata without inputs") that follows a
/// route of waypoints. How it walks between them is its PersonModel
/// (person_model.h: `route` is blind to everything, `social_force` avoids
/// walls, persons and, if it sees it, the robot, `stop_and_go` stands for the
/// robot); what it perceives is passed to step().
///
/// State x = (px, py, vx, vy, timer, target, pace, arrived, halted, clock),
/// locations and transitions (every flow also advances clock += Δt, the time
/// since the start of the run):
///
///   walk:  (p, v) = the model's step towards route[target] at the pace;
///          arrived = the model says it is there; timer -= Δt
///   stand: v = 0, timer -= Δt
///   away:  not in the scene (p held, v = 0): a recorded person before its
///          track starts or after it ends
///
///   walk, stand → away  "leave"  (priority 3) guard the model is not present
///                                at t_{k+1}; reset v = 0
///   away → walk   "appear"      guard the model is present at t_{k+1}
///   walk → stand  "halt"        (priority 2) guard the model halts for the robot;
///                                reset v = 0, halted = 1
///   walk → stand  "arrive"      (priority 1) guard arrived;
///                                reset v = 0, timer = dwell ~ U[dwell_min, dwell_max]
///   walk → walk   "change_pace" (priority 0) guard timer ≤ 0;
///                                reset pace ~ U[speed_min, speed_max] (and v = pace
///                                towards the target unless the model keeps v),
///                                timer ~ Exp(pace_change_mean_s)
///   stand → walk  "walk_on"     guard halted and the model no longer halts;
///                                reset halted = 0, v = pace towards the target
///   stand → walk  "depart"      guard timer ≤ 0, not halted, the route is not finished;
///                                reset target = the next waypoint, pace ~ U[speed_min, speed_max],
///                                v = pace towards it, timer ~ Exp(pace_change_mean_s)
///
/// The next waypoint after i is i + 1, except with probability
/// skip_probability i + 2 (a skipped waypoint) and with probability
/// turn_back_probability i − 1 (the person turns back and repeats a leg).
/// With loop the route is cyclic; without it the person stops for good at the
/// last waypoint. The person starts standing at route[0] with a drawn dwell
/// (or, placed by start_at(), walking from a point of the route); a recorded
/// person starts walking where its recording is at t = 0, or away when it is
/// not present then. Presence looks one step ahead (t_{k+1}, the time of the
/// state the step produces), so a recorded person is in the scene at exactly
/// the ticks its track covers. Every draw
/// comes from the Rng given at construction, so a seed fixes the run; whether
/// it sees the robot is drawn once, from a stream derived from it.

#include <memory>
#include <string>
#include <vector>

#include "strata/core/geometry.h"
#include "strata/core/rng.h"
#include "strata/hybrid/automaton.h"
#include "strata/hybrid/person_model.h"
#include "strata/hybrid/recorded_path.h"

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
  std::string model = "route";          ///< a person_model_names() entry
  /// Probability that the person sees the robot (social_force), drawn once
  /// per mission. 0.8: the value of the baseline figures.
  double sees_robot = 0.8;
  /// stop_and_go: stands while the robot's body is this close in front of
  /// its own, m. 1.2 m: the outer edge of personal space (Hall 1966), the
  /// distance at which people react to an approaching body.
  double alert_distance_m = 1.2;
  SocialForceParams social_force{};
  /// The walk the `recorded` model replays, in the run's time (s from its
  /// start) and the world frame; empty for every other model.
  RecordedPath recording{};
};

enum class PersonLocation : int { kWalk = 0, kStand = 1, kAway = 2 };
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

  /// One step of the automaton's semantics (automaton.h), dt_s > 0, with
  /// what the person perceives at t_k.
  void step(double dt_s, const PersonSurroundings& surroundings);
  /// A step with nothing around (no walls, no one, no robot).
  void step(double dt_s) { step(dt_s, PersonSurroundings{}); }
  /// Restarts the person walking from `position` towards route[target]
  /// (a fresh pace and pace timer drawn). For a start redrawn along the route.
  void start_at(const Vec2& position, int target);

  /// In the scene (not away). An absent person's position is not a place it
  /// occupies: draw it nowhere, sense it nowhere, meet it nowhere.
  bool present() const { return location() != PersonLocation::kAway; }
  Vec2 position() const;
  /// The walking velocity (zero while standing), m/s.
  Vec2 velocity() const;
  PersonLocation location() const;
  /// Whether the person sees the robot in this mission (drawn once).
  bool sees_robot() const;
  const PersonModel& model() const;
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
