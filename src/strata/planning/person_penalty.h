#pragma once
/// @file
/// Persons in planning (SPEC §1.2): their predicted motion becomes
/// time-indexed penalties on the cells it occupies, so the learned policy
/// keeps away from where people will be, at the time they will be there.

#include <span>
#include <vector>

#include "strata/core/geometry.h"
#include "strata/planning/abstraction.h"
#include "strata/planning/planner.h"

namespace strata {

/// A person's predicted positions: positions[k] at time k·step_s.
struct RouteForecast {
  std::vector<Vec2> positions;
  double step_s = 1.0;
  double radius_m = 0.25;
};

/// The nominal motion of a route-walking person from its initial state (the
/// PersonAutomaton of hybrid/person.h starts standing at route[0]): stand
/// dwell_s, walk to the next waypoint at speed_m_s, stand dwell_s, ... (cyclic
/// with loop, else stay at the last waypoint). `steps` + 1 positions.
/// Precondition: a non-empty route, speed_m_s > 0.
RouteForecast forecast_route(std::span<const Vec2> route, bool loop, double speed_m_s,
                             double dwell_s, double radius_m, double step_s, int steps);

/// Penalties for Σ of `abstraction`: entering a state at step k costs `cost`
/// if the robot's disc (radius + margin_m) at the state's cell centre overlaps
/// a predicted person anywhere in the step's interval ((k−1)·T, k·T], sampled
/// at four instants. The table has as many steps as the shortest forecast.
StepPenalties person_penalties(const Abstraction& abstraction,
                               std::span<const RouteForecast> forecasts, double cost,
                               double margin_m);

}  // namespace strata
