#pragma once
/// @file
/// The planning layer as the executive uses it (SPEC §1.2, §3): Σ abstracted
/// from the robot flow once per map and robot, and per goal place the static
/// solution (value iteration without persons) that initialises every leg's
/// learner and ranks the remaining deliveries. The rl_planner component
/// (components.h) plans and replans on top of it.
///
/// Sharing: a PlanningLayer holds only what follows from the scenario's map,
/// robot and planning block, so one instance may serve many missions on the
/// same scenario (the campaign), which keeps them deterministic and cheap.

#include <memory>

#include "strata/core/geometry.h"
#include "strata/scenario/scenario.h"

namespace strata {

class PlanningLayer {
 public:
  /// Builds Σ from the scenario's distance field, robot and planning block.
  /// Throws InputError (field `planning`) when Σ cannot be built.
  explicit PlanningLayer(const Scenario& scenario);
  ~PlanningLayer();
  PlanningLayer(const PlanningLayer&) = delete;
  PlanningLayer& operator=(const PlanningLayer&) = delete;

  /// The planning layer's value of driving from `from` to `to`: −V*(s) of the
  /// static problem (expected discounted primitives, persons ignored), +inf
  /// when no goal state near `to` is reachable in Σ.
  double path_cost(const Pose2& from, const Pose2& to);

  int num_states() const;
  int num_actions() const;
  std::size_t num_transitions() const;
  double build_time_s() const;

  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace strata
