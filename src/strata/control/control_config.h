#pragma once
/// @file
/// The scenario's `control:` block. The control layer owns these fields.
/// Every MPC parameter is runtime configuration: the paper's Δt = 0.1 s and
/// H = 10 are the defaults; "paper mode" is the default too (no input-rate term).

#include <cstdint>
#include <string>

#include "strata/core/params.h"

namespace strata {

/// The native SQP solver (control/native_solver.h).
struct NativeSolverConfig {
  int max_iterations = 40;       ///< SQP iterations
  double step_tolerance = 1e-7;  ///< stop when the QP step is this small (∞-norm of Δu)
  double cost_tolerance = 1e-5;  ///< ... or when an iteration gains less than this share of J
  double feasibility_tolerance = 1e-7;  ///< internal target; feasible results are checked at 1e-6
  double relevance_distance_m = 1.5;    ///< constraints with more slack are left out of the QP
  int stall_window =
      4;  ///< give up when infeasible and the violation fell < 10 % in this many iterations

  void visit_params(ParamVisitor& v) {
    v.field("max_iterations", max_iterations, "SQP iterations", {.min = 1, .max = 10000});
    v.field("step_tolerance", step_tolerance, "stop when |Δu|∞ is below this",
            {.min = 1e-14, .max = 1.0});
    v.field("cost_tolerance", cost_tolerance, "stop when the relative merit gain is below this",
            {.min = 0.0, .max = 1.0});
    v.field("feasibility_tolerance", feasibility_tolerance, "internal constraint tolerance",
            {.min = 1e-12, .max = 1e-6});
    v.field("stall_window", stall_window, "iterations of the infeasibility stagnation test",
            {.min = 1, .max = 10000});
    v.field("relevance_distance_m", relevance_distance_m,
            "constraints with more slack are not linearised into the QP", {.min = 0.0, .max = 1e3});
  }
};

/// The MPPI sampling solver (control/mppi_solver.h).
struct MppiSolverConfig {
  int samples = 1000;                  ///< rollouts per iteration
  int iterations = 2;                  ///< MPPI update rounds per solve
  double temperature = 0.05;           ///< λ of the softmin weights, relative to the best cost
  double noise_speed_m_s = 0.25;       ///< std-dev of the speed perturbation
  double noise_turn_rate_rad_s = 0.4;  ///< std-dev of the turn-rate perturbation
  double constraint_penalty = 1e4;     ///< cost per metre of violation (sampling cannot enforce)
  int seed = 1;                        ///< seed of the solver's own strata::Rng stream

  void visit_params(ParamVisitor& v) {
    v.field("samples", samples, "rollouts per iteration", {.min = 1, .max = 1000000});
    v.field("iterations", iterations, "update rounds per solve", {.min = 1, .max = 1000});
    v.field("temperature", temperature, "softmin temperature (relative)",
            {.min = 1e-9, .max = 1e9});
    v.field("noise_speed_m_s", noise_speed_m_s, "speed noise std-dev, m/s",
            {.min = 0.0, .max = 100.0});
    v.field("noise_turn_rate_rad_s", noise_turn_rate_rad_s, "turn-rate noise std-dev, rad/s",
            {.min = 0.0, .max = 100.0});
    v.field("constraint_penalty", constraint_penalty, "penalty per metre of violation",
            {.min = 0.0, .max = 1e12});
    v.field("seed", seed, "seed of the sampling stream", {.min = 0, .max = 2147483647});
  }
};

/// The IPOPT reference solver (control/ipopt_solver.h), set up as a user
/// would tune it for MPC: KKT tolerance 1e-6, the adaptive barrier update,
/// and warm starts from the previous solve.
struct IpoptSolverConfig {
  int max_iterations = 300;
  double tolerance = 1e-6;
  /// Below the 1e-6 at which every answer is verified (mpc_solver.h), so that
  /// a converged answer passes the check.
  double constraint_tolerance = 1e-7;
  std::string mu_strategy = "adaptive";
  /// When the initial guess is the previous solve's answer shifted one step,
  /// start from it with the shifted multipliers (IPOPT's warm_start_init_point).
  bool warm_start = true;

  void visit_params(ParamVisitor& v) {
    v.field("max_iterations", max_iterations, "IPOPT max_iter", {.min = 1, .max = 100000});
    v.field("tolerance", tolerance, "IPOPT tol", {.min = 1e-14, .max = 1.0});
    v.field("constraint_tolerance", constraint_tolerance, "IPOPT constr_viol_tol",
            {.min = 1e-14, .max = 1e-6});
    v.choice("mu_strategy", mu_strategy, "IPOPT mu_strategy", {"adaptive", "monotone"});
    v.field("warm_start", warm_start,
            "start from the shifted previous solution and its multipliers when given it");
  }
};

/// Person prediction and identification (control/person_prediction.h).
struct PredictionConfig {
  double acceleration_noise_m_s2 = 0.8;  ///< white-acceleration intensity of the CV model
  double innovation_gate = 13.8;         ///< χ²(2) threshold (p = 0.999) of the innovation test
  int reset_after_outliers = 2;          ///< consecutive gate failures that re-fit the model

  void visit_params(ParamVisitor& v) {
    v.field("acceleration_noise_m_s2", acceleration_noise_m_s2,
            "acceleration noise of the constant-velocity model, m/s²", {.min = 1e-6, .max = 100.0});
    v.field("innovation_gate", innovation_gate, "χ² gate of the innovation test",
            {.min = 0.1, .max = 1e6});
    v.field("reset_after_outliers", reset_after_outliers,
            "consecutive outliers before the model is re-fitted", {.min = 1, .max = 1000});
  }
};

struct ControlConfig {
  double dt_s = 0.1;  ///< Δt, the paper's control step
  int horizon = 10;   ///< H, the paper's prediction horizon
  std::string solver = "native";
  double person_margin_m = 0.1;   ///< extra separation beyond r_robot + r_person
  double static_margin_m = 0.02;  ///< extra clearance from static obstacles
  double heading_weight = 1.0;  ///< weight of the heading error in ‖x − y‖² (1: the paper's)
  double input_rate_weight = 0.0;  ///< ρ of Σ‖u_j − u_{j−1}‖²; 0 in paper mode
  /// Hypotheses of a person's forecast with at least this weight are checked
  /// by the braking test (control/passive_safety.h), and each person's most
  /// likely one whatever its weight. With posterior weights (control/
  /// person_prediction.h) 0.15 keeps the hypotheses the person's recent
  /// motion supports and drops the unlikely side branches, which alone would
  /// close a corridor to a robot that must pass a person.
  double hypothesis_min_weight = 0.15;
  NativeSolverConfig native;
  MppiSolverConfig mppi;
  IpoptSolverConfig ipopt;
  PredictionConfig prediction;

  void visit_params(ParamVisitor& v) {
    v.field("dt_s", dt_s, "control time step Δt, s", {.min = 1e-4, .max = 10.0});
    v.field("horizon", horizon, "prediction horizon H, steps", {.min = 1, .max = 500});
    // The names of mpc_solver_names() (a test keeps the two lists equal):
    // an unknown name must fail where the file says it, not fall back to
    // another solver when the component is created.
    v.choice("solver", solver, "MPC solver name", {"ipopt", "mppi", "native"});
    v.field("person_margin_m", person_margin_m, "separation margin around persons, m",
            {.min = 0.0, .max = 10.0});
    v.field("static_margin_m", static_margin_m, "clearance margin from static obstacles, m",
            {.min = 0.0, .max = 10.0});
    v.field("heading_weight", heading_weight, "weight of the heading error",
            {.min = 0.0, .max = 1e6});
    v.field("input_rate_weight", input_rate_weight, "input-rate weight ρ (0: paper mode)",
            {.min = 0.0, .max = 1e6});
    v.field("hypothesis_min_weight", hypothesis_min_weight,
            "forecast hypotheses with at least this weight (and each person's most likely) are "
            "checked by the braking test",
            {.min = 0.0, .max = 1.0});
    v.block("native", native, "native SQP solver");
    v.block("mppi", mppi, "MPPI sampling solver");
    v.block("ipopt", ipopt, "IPOPT reference solver");
    v.block("prediction", prediction, "person prediction");
  }
};

}  // namespace strata
