#pragma once
/// @file
/// Σ abstracted from the control layer's robot automaton (SPEC §1.2, the
/// paper's "quantised robot dynamics B2").
///
/// States are drivable cells x heading bins: a cell of edge `cell_size_m`
/// (laid over the map in the map frame) is drivable if the robot's disc at
/// its centre is free in the distance field; heading bin h covers
/// φ ∈ [h·w − w/2, h·w + w/2), w = 2π / heading_bins (φ from the +y axis).
/// Actions are the paper's five constant inputs, scaled to
/// u = (u1·speed_factor_m_s, u2·turn_rate_factor_rad_s):
///
///   0 forward     u1 = (1, 0)       3 curve_cw   u4 = (1, +1/4)
///   1 rotate_cw   u2 = (0, +1/4)    4 curve_ccw  u5 = (1, −1/4)
///   2 rotate_ccw  u3 = (0, −1/4)
///
/// each applied for T = primitive_time_s. The successors of (state, action)
/// come from integrating the z1 flow (robot_flow, steps of about
/// integration_dt_s) for T from position_samples² x heading_samples sample
/// poses inside the state: each sample gives one outcome, the outcome counts
/// give the probabilities. A sample whose disc touches a static obstacle at
/// any integration step, or that ends outside every drivable cell, "hits":
/// the robot stays in the state and gets obstacle_reward (−10); every other
/// primitive gets step_reward (−1).

#include <array>
#include <span>
#include <string>
#include <vector>

#include "strata/hybrid/robot.h"
#include "strata/planning/planner.h"
#include "strata/planning/planning_config.h"
#include "strata/planning/transition_system.h"
#include "strata/world/distance_field.h"

namespace strata {

/// Most states Σ may have (drivable cells x heading bins).
inline constexpr double kMaxAbstractionStates = 1.0e6;

struct AbstractionParams {
  double cell_size_m = 0.35;
  int heading_bins = 4;
  double primitive_time_s = 2.0;
  double speed_factor_m_s = 0.175;
  double turn_rate_factor_rad_s = 3.141592653589793;
  double integration_dt_s = 0.1;
  int position_samples = 3;
  int heading_samples = 2;
  double step_reward = -1.0;
  double obstacle_reward = -10.0;

  static AbstractionParams from(const PlanningConfig& config);
  /// Throws std::invalid_argument on values outside their ranges.
  void check() const;
};

/// The paper's primitives as unit inputs (u1, u2).
struct Primitive {
  const char* name;
  double u1;
  double u2;
};
inline constexpr std::array<Primitive, 5> kPrimitives = {{{"forward", 1.0, 0.0},
                                                          {"rotate_cw", 0.0, 0.25},
                                                          {"rotate_ccw", 0.0, -0.25},
                                                          {"curve_cw", 1.0, 0.25},
                                                          {"curve_ccw", 1.0, -0.25}}};

/// The result of driving one primitive from a continuous pose.
struct PrimitiveOutcome {
  Pose2 end;
  bool hit = false;          ///< the disc touched an obstacle, or ended off the drivable cells
  StateId state = kNoState;  ///< the state of `end` (kNoState if not drivable)
};

/// A greedy plan grounded in the continuous dynamics (see ground_greedy_plan).
struct GroundedPlan {
  bool reached_goal = false;
  std::string message;  ///< why not, when not reached
  std::vector<ActionId> actions;
  std::vector<StateId> states;  ///< actions.size() + 1
  std::vector<Pose2> poses;     ///< pose after every action, actions.size() + 1 (start first)
  double total_reward = 0.0;    ///< along this path, penalties included
};

class Abstraction {
 public:
  /// Builds Σ (start state 0, no goals yet). Throws std::invalid_argument on
  /// bad parameters and InputError (field "planning") if no cell is drivable
  /// or Σ would exceed 2^31 transitions.
  Abstraction(const DistanceField& field, const RobotParams& robot,
              const AbstractionParams& params);

  const TransitionSystem& system() const { return system_; }
  const AbstractionParams& params() const { return params_; }
  const RobotParams& robot() const { return robot_; }
  const DistanceField& field() const { return *field_; }

  int columns() const { return columns_; }
  int rows() const { return rows_; }
  int num_drivable_cells() const { return static_cast<int>(cell_index_.size()); }
  /// Cell (column, row) of a state, and its heading bin.
  int cell_of_state(StateId s) const { return cell_index_[s / params_.heading_bins]; }
  int heading_of_state(StateId s) const { return s % params_.heading_bins; }
  Vec2 cell_center(int linear_cell) const;
  Vec2 state_center(StateId s) const { return cell_center(cell_of_state(s)); }
  double heading_center(int bin) const;
  /// The state of a pose, kNoState if its cell is not drivable or off the map.
  StateId state_of(const Pose2& pose) const;
  /// state_of(pose), or else the state of the drivable cell whose centre is
  /// nearest to the pose's position, with the pose's heading bin.
  StateId nearest_state(const Pose2& pose) const;
  /// Every heading of the drivable cells whose centre is within radius_m of p,
  /// and of the cell containing p if it is drivable.
  std::vector<StateId> states_near(const Vec2& p, double radius_m) const;
  /// Every heading of a linear cell (empty if not drivable).
  std::vector<StateId> states_of_cell(int linear_cell) const;

  /// The scaled input of an action.
  RobotInput input(ActionId a) const;
  /// The sample poses the successors of s are computed from.
  std::vector<Pose2> sample_poses(StateId s) const;
  /// Drives action a from `from` with the z1 flow for T, checking the disc at
  /// every integration step; appends the intermediate poses (excluding `from`)
  /// to `trajectory` if given.
  PrimitiveOutcome simulate(const Pose2& from, ActionId a,
                            std::vector<Pose2>* trajectory = nullptr) const;
  /// Integration steps per primitive and their length (T / steps ≈ integration_dt_s).
  int substeps() const { return substeps_; }
  double substep_s() const { return params_.primitive_time_s / substeps_; }

 private:
  void build();
  int cell_linear_of(const Vec2& p) const;  // -1 outside

  const DistanceField* field_;
  RobotParams robot_;
  AbstractionParams params_;
  int columns_ = 0, rows_ = 0;
  double origin_x_ = 0, origin_y_ = 0, cos_yaw_ = 1, sin_yaw_ = 0;
  int substeps_ = 1;
  std::vector<int> cell_index_;  // drivable rank → linear cell
  std::vector<int> cell_rank_;   // linear cell → drivable rank, -1
  TransitionSystem system_;
};

/// The reference trajectory y(t) of a plan: its primitives integrated with the
/// z1 flow from the actual start pose, sampled every substep (≈ Δt); the
/// first entry is the start. Obstacles are not checked here.
std::vector<RobotState> reference_trajectory(const Abstraction& abstraction, const Pose2& start,
                                             std::span<const ActionId> plan);

/// Follows the greedy policy of q from the continuous pose `start`: in the
/// state of the current pose, the available actions are tried in order of
/// decreasing Q and the first whose continuous integration does not hit and
/// does not enter a refused state is taken; stops at a goal, after
/// problem.max_steps actions, or when no action is possible. When that walk
/// does not reach a goal (it can cycle from a pose whose heading is far from
/// its bin's centre), a best-first search over the grounded poses, one per
/// state, ordered by cost so far plus the table's value-to-go, returns the
/// cheapest primitive sequence it finds instead; the message says why
/// neither reached a goal.
GroundedPlan ground_greedy_plan(const Abstraction& abstraction, const PlanningProblem& problem,
                                std::span<const double> q, const Pose2& start);

}  // namespace strata
