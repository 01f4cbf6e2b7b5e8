#pragma once
/// @file
/// How a person walks: the motion of the person automaton's `walk` location
/// (hybrid/person.h), one model per person, chosen by name (`model:` in the
/// scenario file). The automaton keeps the locations, the route, the pace
/// and the dwell draws; a model turns "walk towards this waypoint at this
/// pace, among these walls, persons and this robot" into one Δt of motion,
/// and may ask the automaton to stand for the robot.
///
/// Registered models (person_model_names()):
///   route         the straight walk of the first round: towards the waypoint
///                 at the drawn pace, blind to walls, persons and the robot
///                 (route_walker.cc)
///   social_force  Helbing & Molnár (1995) with the pedestrian interaction of
///                 Moussaïd et al. (2009) (social_force.cc)
///   stop_and_go   walks like `route` and stands while the robot is within
///                 alert_distance_m in front of it (stop_and_go.cc)
///   recorded      replays a recorded pedestrian (PersonParams::recording, a
///                 crowd: block's track), blind to the robot as the recording
///                 is, present only while its track lasts (recorded_walker.cc)

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "strata/core/geometry.h"

namespace strata {

class DistanceField;
struct PersonParams;

/// A body the person sees: centre, velocity (m/s) and radius (m).
struct PersonBody {
  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  double radius_m = 0.0;
};

/// The social force model's parameters, with their published values. Forces
/// are per unit mass (m/s²); distances are between centres, as in the papers.
struct SocialForceParams {
  /// τ: the time in which a person regains its desired velocity (Helbing &
  /// Molnár 1995, Phys. Rev. E 51, 4282: τ = 0.5 s; Moussaïd et al. 2009
  /// measured 0.54 s).
  double relaxation_time_s = 0.5;
  /// A, λ, γ, n, n': the pedestrian interaction of Moussaïd et al. 2009
  /// (Proc. R. Soc. B 276, 2755), fitted to tracked pairs of pedestrians.
  double interaction_strength_m_s2 = 4.5;
  double interaction_lambda = 2.0;
  double interaction_gamma = 0.35;
  double interaction_n = 2.0;
  double interaction_n_prime = 3.0;
  /// U0 and R of the wall potential U0·exp(−d/R) (Helbing & Molnár 1995:
  /// 10 m²/s² and 0.2 m); the force is its gradient, (U0/R)·exp(−d/R).
  double wall_strength_m2_s2 = 10.0;
  double wall_range_m = 0.2;
  /// The speed cap v_max = 1.3·v0 (Helbing & Molnár 1995).
  double max_speed_factor = 1.3;
  /// A waypoint is a destination area, as in Helbing & Molnár 1995 (a person
  /// aims at a gate, not a point): reached within this distance. 0.5 m: a
  /// walker at the kitchens' slowest pace (0.4 m/s) halts where the wall force
  /// balances its drive, 0.83 m from a wall it walks at; the route waypoints
  /// by walls lie 0.5 m from them.
  double arrival_radius_m = 0.5;
};

/// What a person perceives at t_k. Borrowed; empty surroundings (no walls, no
/// one else, no robot) are valid.
struct PersonSurroundings {
  const DistanceField* walls = nullptr;  ///< the static map's distance field
  std::span<const PersonBody> others{};  ///< the other persons
  std::optional<PersonBody> robot{};     ///< the robot
};

/// The walking person at t_k.
struct WalkState {
  double time_s = 0.0;  ///< t_k, from the start of the run
  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  Vec2 target = Vec2::Zero();  ///< the waypoint walked to
  double pace_m_s = 0.0;       ///< the drawn walking speed (desired speed)
  double radius_m = 0.0;
  bool sees_robot = false;  ///< drawn once per mission (PersonParams::sees_robot)
};

/// The person at t_{k+1}.
struct WalkStep {
  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  bool arrived = false;  ///< at the target: the automaton stands
};

class PersonModel {
 public:
  virtual ~PersonModel() = default;
  virtual std::string_view name() const = 0;
  /// One step of dt_s > 0 towards s.target.
  virtual WalkStep walk(const WalkState& s, const PersonSurroundings& env, double dt_s) const = 0;
  /// True while the person stands for the robot (the automaton's `halt`
  /// transition, and `walk_on` once it is false again).
  virtual bool halts_for_robot(const WalkState& /*s*/, const PersonSurroundings& /*env*/) const {
    return false;
  }
  /// True when the velocity is the model's state (forces accelerate it): a
  /// pace change then changes the desired speed only, not the velocity.
  virtual bool keeps_velocity() const { return false; }
  /// Whether the person is in the scene at time_s (from the start of the
  /// run): the automaton's `appear` and `leave` transitions. Route models
  /// are always present; a recorded person only while its track lasts.
  virtual bool present(double /*time_s*/) const { return true; }
};

/// The model that replays PersonParams::recording.
inline constexpr const char* kRecordedPersonModel = "recorded";

/// The registered model names, sorted.
std::vector<std::string> person_model_names();
/// The models that walk a route (every one but `recorded`, which replays a
/// recording instead), sorted: the choices of a scenario's persons: entry.
std::vector<std::string> route_person_model_names();
/// The model `params.model` with the person's parameters. Throws
/// std::invalid_argument for an unknown name.
std::unique_ptr<PersonModel> make_person_model(const PersonParams& params);

// The registry's factories, one per model file.
std::unique_ptr<PersonModel> make_route_walker(const PersonParams& params);
std::unique_ptr<PersonModel> make_social_force(const PersonParams& params);
std::unique_ptr<PersonModel> make_stop_and_go(const PersonParams& params);
std::unique_ptr<PersonModel> make_recorded_walker(const PersonParams& params);

}  // namespace strata
