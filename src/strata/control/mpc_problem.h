#pragma once
/// @file
/// The MPC problem of the control layer (SPEC §1.3) and its exact evaluation.
///
/// At time t_k, with current hybrid state (z0, x0), find inputs u_0..u_{H−1}
/// minimising
///
///   J = Σ_{p=1..H} ‖x_p − y_p‖²_W  (+ ρ Σ_{j=0..H−1} ‖u_j − u_{j−1}‖², off in paper mode)
///
/// subject to
///   x_{j+1} = f(z_j, x_j, u_j)                  the robot automaton (hybrid/robot.h)
///   ‖pos(x_j) − q_i(t_{k+j})‖ ≥ r + r_i + m     every person i, every step j = 1..H
///   D(pos(x_j)) ≥ r + m_s                       static clearance (world/distance_field.h)
///   ‖pos(x_H) − g‖ ≤ r_g                        the goal region, when it is set
///   u_min ≤ u_j ≤ u_max
///   |u_j − u_{j−1}| ≤ a·Δt (per component)    j = 0..H−1, u_{−1} = previous_input
///
/// W weights the heading error (1 in the paper) and the heading error is
/// wrapped to (−π, π]. Locations: z_0 is the given current location; for
/// j ≥ 1, z_j = z2 exactly when pos(x_j) lies inside the slow circle of a
/// person at t_{k+j} (the guard of hybrid/robot.h), so the z1 → z2 switch is
/// part of the prediction. evaluate() is the exact simulation every solver's
/// answer is verified by.
///
/// The input-rate bounds are the robot's acceleration limits
/// (RobotParams::accel_limit_m_s2, turn_accel_limit_rad_s2); with infinite
/// limits they vanish and the problem is the paper's. They are linear in u,
/// so every convex combination of rate-feasible sequences is rate-feasible.

#include <span>
#include <vector>

#include "strata/control/control_config.h"
#include "strata/core/person_forecast.h"
#include "strata/hybrid/robot.h"
#include "strata/world/distance_field.h"

namespace strata {

/// A circular goal region for the terminal state.
struct GoalRegion {
  Vec2 center = Vec2::Zero();
  double radius_m = 0.3;
};

struct MpcProblem {
  RobotParams robot;
  ControlConfig config;  ///< Δt, H, margins, weights, solver options
  RobotState x0 = RobotState::Zero();
  RobotLocation z0 = RobotLocation::kZ1;
  std::vector<RobotState> reference;  ///< y(t_{k+1}) .. y(t_{k+H}), H entries
  std::vector<PredictedDisc> persons;
  const DistanceField* map = nullptr;  ///< borrowed; nullptr: no static constraint
  bool has_goal = false;               ///< enforce the goal region on x_H
  GoalRegion goal;
  /// u_{−1}: the input the robot currently applies (the world simulator's
  /// robot_input(), not the first input of the last solution unless that was
  /// applied unchanged). It anchors the input-rate bounds and the ρ term.
  RobotInput previous_input = RobotInput::Zero();

  int horizon() const { return config.horizon; }
  int num_persons() const { return static_cast<int>(persons.size()); }
  /// Nonlinear inequality constraints c_l(u) ≥ 0, in the order
  /// for j = 1..H: persons 0..P−1, then static (if map); then goal (if has_goal).
  int num_constraints() const {
    return horizon() * (num_persons() + (map ? 1 : 0)) + (has_goal ? 1 : 0);
  }
};

/// kInputRate: |u_j − u_{j−1}| > a·Δt (appended: the older values keep their numbers).
enum class ConstraintKind : int {
  kNone = 0,
  kPerson,
  kStatic,
  kGoal,
  kInputBound,
  kInvalid,
  kInputRate
};
const char* to_string(ConstraintKind k);

/// The worst violated constraint: what, which person (−1 if none), which step.
struct ConstraintViolation {
  ConstraintKind kind = ConstraintKind::kNone;
  int person = -1;
  int step = -1;        ///< j in 0..H (0: already violated at the current state)
  double amount = 0.0;  ///< by how much, m (rad/s or m/s for input bounds)
};

/// Outcome of simulating an input sequence exactly.
struct MpcEvaluation {
  double cost = 0.0;
  double max_violation = 0.0;  ///< over all constraints incl. step 0 and input bounds
  ConstraintViolation worst;
  bool finite = true;
};

/// Throws nothing; returns an empty string when `p` is well formed, else why
/// not (dimensions, non-finite state, reference, prediction or parameters).
std::string validate_problem(const MpcProblem& p);

/// Exact simulation of the automaton: fills states (H + 1) and locations
/// (H + 1) — either span may be empty — and returns cost and violations.
/// Allocation-free. Precondition: inputs.size() == H.
MpcEvaluation evaluate(const MpcProblem& p, std::span<const RobotInput> inputs,
                       std::span<RobotState> states, std::span<RobotLocation> locations);

/// The guard: location of position `pos` at step j given the forecasts.
RobotLocation location_at_step(const MpcProblem& p, const Vec2& pos, int step);

/// Slack of nonlinear constraint l (order of num_constraints()) at states x
/// (H + 1); positive = satisfied. If grad_pos is non-null it receives
/// ∂c/∂pos(x_j) and *step the j it depends on.
double constraint_value(const MpcProblem& p, std::span<const RobotState> states, int l,
                        Vec2* grad_pos, int* step, ConstraintKind* kind, int* person);

/// Braking fallback: decelerate at the acceleration limits from
/// previous_input towards standing still (zero speed and turn rate, or the
/// bound nearest zero when zero is outside the bounds) and stay there. Always
/// within the input bounds and, when previous_input is, the rate bounds; with
/// infinite limits it stands still from the first step (the paper's).
void braking_fallback(const MpcProblem& p, std::span<RobotInput> out);
std::vector<RobotInput> braking_fallback(const MpcProblem& p);

/// A feed-forward initial guess from the reference (speed from consecutive
/// reference positions, turn rate from headings), passed through
/// limit_input_rate from previous_input: within the bounds and rate-feasible.
void reference_guess(const MpcProblem& p, std::span<RobotInput> out);

/// The previous solution shifted one step (last input repeated), passed
/// through limit_input_rate from previous_input (rate-feasible; with infinite
/// limits simply clamped to the bounds).
void shift_inputs(const MpcProblem& p, std::span<const RobotInput> previous,
                  std::span<RobotInput> out);

/// A uniform grid over the bounding boxes of moving discs' paths: the
/// spatial index behind keep_reachable_discs(). Built once per tick from
/// the forecasts (linear in their positions), it answers "which discs can be
/// within a radius of a point at some step" by reading only the cells the
/// query overlaps, not every disc.
class DiscGrid {
 public:
  /// Indexes `discs` (all of equal length) in cells of cell_m (grown so that
  /// at most max_cells_per_axis² cells cover the discs).
  void build(std::span<const PredictedDisc> discs, double cell_m = 1.0,
             int max_cells_per_axis = 128);
  /// Appends to `out` the indices (ascending) of the discs whose path's box
  /// comes within `radius_m` of `center` (a superset of the discs that do).
  void query(const Vec2& center, double radius_m, std::vector<int>& out);
  int size() const { return static_cast<int>(boxes_.size()); }

 private:
  struct Box {
    Vec2 lo, hi;
  };
  int cell_x(double x) const;
  int cell_y(double y) const;
  std::vector<Box> boxes_;
  Vec2 origin_ = Vec2::Zero();
  double cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<int> cell_start_;  // CSR: discs of cell c are entries_[cell_start_[c] .. [c + 1])
  std::vector<int> entries_;
  std::vector<int> unbounded_;  // discs with a non-finite position: in every answer
  std::vector<int> stamp_;      // last query that reported each disc
  int query_id_ = 0;
};

/// Removes from p.persons every disc that cannot matter to the problem, and
/// returns how many were kept. A disc matters only if at some step j = 0..H it
/// comes within reach_j + max(r_slow, r + r_i + m) of the robot's start, where
/// reach_j = j·Δt·max|u1| bounds how far the robot can get in j steps (with a
/// finite acceleration limit a: Σ_{k<j} Δt·min(max|u1|, |u1,−1| + (k+1)·a·Δt),
/// the speed it can have reached by then): farther
/// ones can neither bind a constraint nor trigger the z2 guard for any input
/// sequence within the bounds, so dropping them leaves the problem's solution
/// unchanged. The candidates come from `grid` (built from p.persons here);
/// only they are checked step by step. Order of the kept discs is preserved.
int keep_reachable_discs(MpcProblem& p, DiscGrid& grid, std::vector<int>& scratch);

/// True when every input is finite, within the bounds and within the rate
/// bounds from previous_input (tolerance `rate_tolerance`, for round-off).
bool inputs_within_bounds(const MpcProblem& p, std::span<const RobotInput> inputs,
                          double rate_tolerance = 1e-9);

/// Makes `inputs` rate-feasible in place: each u_j = limit_input_rate(u_{j−1}, u_j)
/// from u_{−1} = previous_input (non-finite entries become the step towards
/// zero). Leaves rate-feasible sequences within the bounds unchanged.
void make_rate_feasible(const MpcProblem& p, std::span<RobotInput> inputs);

}  // namespace strata
