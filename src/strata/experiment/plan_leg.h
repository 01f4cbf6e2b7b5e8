#pragma once
/// @file
/// One leg of a scenario planned on the abstraction Σ (`strata plan` and the
/// Python module's `strata.plan`): the leg's Σ, the persons' forecasts it is
/// planned with, the learner's run from the chosen initialisation and the
/// optimal references it is measured against.

#include <array>
#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "strata/planning/abstraction.h"
#include "strata/planning/person_penalty.h"
#include "strata/planning/planner.h"
#include "strata/planning/transition_system.h"
#include "strata/scenario/scenario.h"

namespace strata {

/// The place called `name`; throws InputError (field `field`) naming the known places.
const Place& place_or_throw(const Scenario& scenario, const std::string& name,
                            const std::string& field);

/// The persons' forecasts a leg starting now is planned with. oracle: the
/// scenario's routes at their mean speeds and dwells, from t = 0. tracked:
/// what the robot knows when it starts the leg: the persons walk as the
/// scenario says for planning.observe_s, sensed every control step with the
/// scenario's measurement noise and fitted by the executive's tracker, then
/// extrapolated at constant velocity (step 0 = the leg's start). none: no forecasts.
std::vector<RouteForecast> person_forecasts(const Scenario& scenario, const PlanningConfig& config,
                                            const std::string& mode, std::uint64_t seed);

/// The leg's Σ: the state nearest the start place's approach pose, and as
/// goals the states within the goal radius of the goal place (or, with none
/// that near, those of the goal pose's cell).
TransitionSystem leg_system(const Abstraction& abstraction, const Place& from, const Place& to,
                            double goal_radius_m);

struct LegPlanOptions {
  std::string from;                   ///< start place
  std::string to;                     ///< goal place
  std::string learner;                ///< empty: planning.learner
  std::string init;                   ///< static or zero; empty: planning.init
  std::optional<std::uint64_t> seed;  ///< default: the scenario's
  std::optional<int> episodes;        ///< default: planning.episodes
  std::string persons = "tracked";    ///< tracked, oracle or none
  bool use_experience = true;         ///< read (and write) the experience store
  bool experience_read_only = false;
  std::string experience_path;  ///< empty: default_experience_path()
  /// When the command started (its wall_time_s counts from here).
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
};

struct LegPlan {
  /// The keys of `strata plan --json` but curve_csv.
  nlohmann::json summary;
  std::vector<EpisodeStats> episodes;
  /// The plan's reference y(t) from the start place's pose: (t s, x m, y m, φ rad).
  std::vector<std::array<double, 4>> reference;
  /// What the experience store did ("experience: <path> (read-only)"), for stderr.
  std::vector<std::string> notes;
  bool reached_goal = false;
};

/// Throws InputError for unknown places, learners, initialisations or person modes.
LegPlan plan_leg(const Scenario& scenario, const LegPlanOptions& options);

}  // namespace strata
