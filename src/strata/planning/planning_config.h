#pragma once
/// @file
/// The scenario's `planning:` block. The planning layer owns these fields.
///
/// Defaults are chosen for the built-in kitchen so that Σ has 800–1500 states
/// and the kitchenette → table leg takes 15–30 primitives (the paper: about
/// 1000 states, about 20 actions).

#include <numbers>
#include <string>

#include "strata/core/params.h"

namespace strata {

/// The abstraction integrates a primitive in primitive_time_s /
/// integration_dt_s steps from every sample point; more steps than this are
/// refused (a build of hours, not a useful model).
inline constexpr double kMaxIntegrationStepsPerPrimitive = 10000.0;

struct PlanningConfig {
  // Abstraction Σ (SPEC §1.2): states = drivable cells x heading bins.
  // Kitchen: 231 drivable cells x 4 headings = 924 states; u1 drives one cell
  // (0.35 m) in T = 2 s, u2 turns one heading bin (π/2) in T at π/4 rad/s,
  // within the robot's 1 rad/s.
  double cell_size_m = 0.35;      ///< edge of an abstraction cell
  int heading_bins = 4;           ///< headings per cell
  double primitive_time_s = 2.0;  ///< T, how long each primitive is applied
  /// Speed of a primitive's unit translation: u1 = 1 is driven at this speed.
  double speed_factor_m_s = 0.175;
  /// Turn rate of a primitive's unit rotation: u2 = ±1/4 turns at a quarter of this.
  double turn_rate_factor_rad_s = std::numbers::pi;
  double integration_dt_s = 0.1;   ///< step of the z1 flow integration (the control Δt)
  int position_samples = 3;        ///< sample points per cell axis (n x n per cell)
  int heading_samples = 2;         ///< sample headings per heading bin
  double step_reward = -1.0;       ///< every primitive
  double obstacle_reward = -10.0;  ///< a primitive whose swept disc hits a static obstacle
  double goal_radius_m = 0.2;      ///< cells whose centre is this close to the place are goals

  // Persons: time-indexed penalties on the cells their predicted motion occupies.
  double person_penalty = 10.0;     ///< cost of entering a cell a person will occupy then
  double person_margin_m = 0.1;     ///< added to robot and person radius
  double person_forecast_s = 60.0;  ///< how far the person prediction reaches

  // Learning.
  std::string learner = "sarsa";
  std::string init = "static";  ///< "static" (value iteration without persons) or "zero"
  int episodes = 300;
  int max_steps = 300;  ///< horizon of the reported returns (and of the greedy plan)
  /// Step cap of a learning episode: long enough that an episode from a zero
  /// Q-table still reaches the goal (the paper's first runs: return ≈ −800).
  int episode_max_steps = 5000;
  /// Time layers of the learned Q with persons: 0 = one per forecast step
  /// (the time-expanded Σ), 1 = one stationary table (the paper's).
  int q_time_layers = 0;
  double alpha = 0.1;
  double gamma = 0.99;
  double epsilon = 0.1;
  double epsilon_decay = 0.98;  ///< ε is multiplied by this after every episode
  double epsilon_min = 0.0;
  double lambda = 0.0;  ///< eligibility-trace decay λ (0: one-step SARSA)
  /// The static solution `init: static` starts from: "optimal" (Q* of Σ
  /// without persons) or "epsilon-greedy" (the fixed point of the ε-greedy
  /// policy on Σ without persons, soft_value_iteration in value_iteration.h).
  std::string static_init_policy = "optimal";

  /// Integration steps per primitive (see kMaxIntegrationStepsPerPrimitive).
  double integration_steps() const { return primitive_time_s / integration_dt_s; }

  void visit_params(ParamVisitor& v) {
    v.field("cell_size_m", cell_size_m, "edge of an abstraction cell, m",
            {.min = 0.01, .max = 10.0});
    v.field("heading_bins", heading_bins, "heading bins per cell", {.min = 1, .max = 64});
    v.field("primitive_time_s", primitive_time_s, "duration T of one action primitive, s",
            {.min = 0.01, .max = 60.0});
    v.field("speed_factor_m_s", speed_factor_m_s, "speed of the unit translation u1 = 1, m/s",
            {.min = 0.001, .max = 10.0});
    v.field("turn_rate_factor_rad_s", turn_rate_factor_rad_s,
            "turn rate of the unit rotation u2 = 1, rad/s", {.min = 0.0, .max = 50.0});
    v.field("integration_dt_s", integration_dt_s, "integration step of the z1 flow, s",
            {.min = 1e-4, .max = 10.0});
    v.field("position_samples", position_samples, "sample points per cell axis",
            {.min = 1, .max = 16});
    v.field("heading_samples", heading_samples, "sample headings per heading bin",
            {.min = 1, .max = 16});
    // Bounded so that a return of max_steps rewards stays finite.
    v.field("step_reward", step_reward, "reward of every primitive", {.min = -1e6, .max = 1e6});
    v.field("obstacle_reward", obstacle_reward, "reward of a primitive that hits an obstacle",
            {.min = -1e6, .max = 1e6});
    v.field("goal_radius_m", goal_radius_m, "goal cells lie this close to the place, m",
            {.min = 0.0, .max = 100.0});
    v.field("person_penalty", person_penalty, "cost of entering a cell a person occupies then",
            {.min = 0.0, .max = 1e6});
    v.field("person_margin_m", person_margin_m, "margin around a predicted person, m",
            {.min = 0.0, .max = 10.0});
    v.field("person_forecast_s", person_forecast_s, "horizon of the person prediction, s",
            {.min = 0.0, .max = 3600.0});
    v.choice("learner", learner, "planner algorithm name",
             {"expected-sarsa", "q-learning", "sarsa", "value-iteration"});
    v.choice("init", init, "Q initialisation", {"static", "zero"});
    v.field("episodes", episodes, "learning episodes", {.min = 0, .max = 10000000});
    v.field("max_steps", max_steps, "steps per episode and return horizon",
            {.min = 1, .max = 1000000});
    v.field("episode_max_steps", episode_max_steps, "step cap of a learning episode",
            {.min = 1, .max = 10000000});
    v.field("q_time_layers", q_time_layers, "time layers of Q (0: one per forecast step)",
            {.min = 0, .max = 100000});
    v.field("alpha", alpha, "learning rate α", {.min = 0.0, .max = 1.0});
    v.field("gamma", gamma, "discount γ", {.min = 0.0, .max = 1.0});
    v.field("epsilon", epsilon, "exploration rate ε", {.min = 0.0, .max = 1.0});
    v.field("epsilon_decay", epsilon_decay, "factor on ε after every episode",
            {.min = 0.0, .max = 1.0});
    v.field("epsilon_min", epsilon_min, "lower bound of the decayed ε", {.min = 0.0, .max = 1.0});
    v.field("lambda", lambda, "eligibility-trace decay λ", {.min = 0.0, .max = 1.0});
    v.choice("static_init_policy", static_init_policy,
             "static initialisation: optimal Q* or the ε-greedy fixed point",
             {"epsilon-greedy", "optimal"});
  }
};

}  // namespace strata
