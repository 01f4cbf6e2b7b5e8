#pragma once
/// @file
/// The trace of one mission, recorded by the executive and its components
/// (SPEC §3): every mode switch with the predicate that fired, every plan and
/// replan with its trigger and outcome, every MPC solve with its status,
/// cause, time and knowledge-base outcome, and the mission's events (pick,
/// place, control infeasible, no plan, resume, ...). run.json is this trace.
///
/// Plain values only, so the trace can be written, compared and drawn without
/// the layers that produced it.

#include <cstdint>
#include <string>
#include <vector>

#include "strata/adaptation/mode_controller.h"
#include "strata/core/geometry.h"

namespace strata {

/// What one MPC solve saw and answered, in positions, for drawing it (the
/// replay page); recorded only when the mission keeps its samples.
struct MpcHorizonRecord {
  /// A person forecast as the solve's constraint: the robot's centre must
  /// stay outside the circle of radius_m (r + r_i + margin) around each centre.
  struct Forbidden {
    int person = -1;  ///< index among the mission's persons
    double radius_m = 0.0;
    std::vector<Vec2> centres{};  ///< q_i(t_{k+1}) .. q_i(t_{k+H})
  };
  std::vector<Vec2> predicted{};  ///< pos(x_0) .. pos(x_H) of the answer (exact simulation)
  std::vector<Vec2> reference{};  ///< y(t_{k+1}) .. y(t_{k+H})
  std::vector<Forbidden> forbidden{};
};

/// One MPC solve (the `mpc` or `hold_position` component).
struct MpcSolveRecord {
  double time_s = 0.0;
  std::string component{};
  std::string solver{};
  std::string status{};  ///< to_string(MpcStatus)
  std::string cause{};   ///< the worst violated constraint when infeasible ("" otherwise)
  int cause_person = -1;
  double solve_time_us = 0.0;  ///< wall time (not deterministic)
  int iterations = 0;
  double cost = 0.0;
  std::string kb{};  ///< hit, warm, cold, or "" without knowledge base
  bool used_fallback = false;
  MpcHorizonRecord horizon{};  ///< empty unless the mission keeps its samples
};

/// One planning call of the planning layer.
struct PlanRecord {
  double time_s = 0.0;
  int leg = 0;                            ///< 0-based leg index (two legs per delivery)
  std::string trigger{};                  ///< new_goal, mpc_infeasible, deviation, resume, stalled
  std::string goal{};                     ///< place name
  std::string learner{};                  ///< planner registry name
  std::string status{};                   ///< ok or no_plan
  std::string message{};                  ///< the reason when no plan
  int actions = 0;                        ///< primitives of the grounded plan
  int episodes = 0;                       ///< learning episodes run
  int blocked_states = 0;                 ///< states blocked by the control layer's reports
  double wall_time_s = 0.0;               ///< not deterministic
  std::vector<double> episode_returns{};  ///< total reward per run (the paper's Fig. 4)
  std::vector<Pose2> reference{};         ///< y(t), every Δt (empty when no plan)
  std::vector<Pose2> plan_poses{};        ///< the Σ plan: pose after every action, start first
  std::vector<int> plan_states{};         ///< the Σ plan's states, start first
  /// The planning layer's time axis (s from time_s): the persons' penalty of
  /// step k is the one at step_times_s[k], when the executive following the
  /// reference is expected at plan_states[k] (as long as the plan).
  std::vector<double> step_times_s{};
};

/// A mission event: kind is one of pick, place, delivery_done, mpc_infeasible,
/// replan, no_plan, resume, task_order, unreachable.
struct TraceEvent {
  double time_s = 0.0;
  std::string kind{};
  std::string detail{};
};

/// The persons' forecast hypotheses at one tick (person_tracker), recorded
/// only when the mission keeps its samples.
struct ForecastRecord {
  struct Hypothesis {
    int person = 0;
    bool walking = false;
    bool primary = true;
    std::vector<Vec2> positions{};  ///< every step_s from the tick on
  };
  double time_s = 0.0;
  double step_s = 0.0;
  std::vector<Hypothesis> hypotheses{};
};

struct DeliveryRecord {
  std::string object{};
  std::string from{};
  std::string to{};
  double picked_s = -1.0;
  double placed_s = -1.0;
};

struct RunTrace {
  std::vector<ModeSwitchRecord> mode_switches{};
  std::vector<PlanRecord> plans{};
  std::vector<MpcSolveRecord> mpc{};
  std::vector<TraceEvent> events{};
  std::vector<DeliveryRecord> deliveries{};
  std::vector<ForecastRecord> forecasts{};  ///< every tick, when the mission keeps its samples
  std::int64_t kb_lookups = 0;
  std::int64_t kb_hits = 0;
  std::int64_t kb_warm = 0;
  std::int64_t infeasible_solves = 0;
  /// Ticks whose command the passive-safety check replaced by braking.
  std::int64_t braking_ticks = 0;
  /// Ticks where no braking manoeuvre stayed clear of the persons'
  /// forecasts (an inevitable collision state for them).
  std::int64_t braking_ics_entered = 0;
  std::int64_t replans = 0;  ///< plan calls after the first of a leg

  void event(double time_s, std::string kind, std::string detail = {}) {
    events.push_back({time_s, std::move(kind), std::move(detail)});
  }
};

}  // namespace strata
