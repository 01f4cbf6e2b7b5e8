#pragma once
/// @file
/// A general discrete-time hybrid automaton HA = (X, U, Z, inv, Θ, g, f) as the
/// paper defines it for the control layer (SPEC §1.3):
///
///   X = R^n (continuous state), U = [u_min, u_max] ⊂ R^m (a box of inputs),
///   Z = the locations, each with a discrete-time flow
///       x(t_{k+1}) = f(z(t_k), x(t_k), u(t_k))      and an invariant inv(z) ⊆ X,
///   Θ = the transitions z → z', each with a guard g(θ) ⊆ X, a reset and a priority.
///
/// Automata are coupled through shared variables: named vectors that other
/// automata (or the world) write and guards, invariants, flows and resets read,
/// e.g. the persons' positions read by the robot's z1 → z2 guard.
///
/// Step semantics (one call of HybridAutomaton::step, from t_k to t_{k+1}):
///   1. The input is saturated to U (actuator limits).
///   2. The guards of the transitions leaving the current location z_k are
///      evaluated on (x_k, shared_k). Of the enabled ones, the one with the
///      highest priority fires; ties go to the one declared first. At most one
///      transition fires per step (no chains, so a step cannot loop).
///   3. A fired transition applies its reset, x_k' = r(x_k, shared_k) (identity
///      when it has none), and the location becomes its target z'.
///   4. The flow of the (new) location is applied: x_{k+1} = f(z', x_k', u_k).
///   5. The invariant of z' is evaluated on (x_{k+1}, shared_k); a violation is
///      reported in the result (it is not an error: in discrete time a state can
///      leave its location's invariant between two samples, and the next step's
///      guards move it on).
/// So a transition takes effect on the step on which its guard becomes true:
/// the flow of that very step is already the target location's flow.

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace strata {

/// Index of a location within its automaton (declaration order).
using LocationId = int;
/// Index of a transition within its automaton (declaration order).
using TransitionId = int;

/// Named vectors shared between automata (the coupling of SPEC §1.3). Values
/// are looked up by name; the container is small and not on a hot path.
class SharedVariables {
 public:
  /// Sets (or replaces) the variable `name`.
  void set(std::string_view name, Eigen::VectorXd value);
  /// The variable `name`; throws std::out_of_range if it was never set.
  const Eigen::VectorXd& get(std::string_view name) const;
  /// The variable `name`, or nullptr if it was never set.
  const Eigen::VectorXd* find(std::string_view name) const;

 private:
  std::vector<std::pair<std::string, Eigen::VectorXd>> values_;
};

/// A predicate over the continuous state and the shared variables (guards, invariants).
using StatePredicate = std::function<bool(const Eigen::VectorXd& x, const SharedVariables& shared)>;
/// A discrete-time flow x⁺ = f(x, u) of one location, over one step of dt_s seconds.
using LocationFlow =
    std::function<Eigen::VectorXd(const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                  const SharedVariables& shared, double dt_s)>;
/// A reset x' = r(x) applied when a transition fires.
using TransitionReset =
    std::function<Eigen::VectorXd(const Eigen::VectorXd& x, const SharedVariables& shared)>;

struct LocationSpec {
  std::string name{};
  LocationFlow flow{};         ///< required
  StatePredicate invariant{};  ///< empty: the whole of X
};

struct TransitionSpec {
  std::string name{};
  LocationId from = 0;
  LocationId to = 0;
  StatePredicate guard{};   ///< required
  TransitionReset reset{};  ///< empty: identity
  int priority = 0;         ///< higher fires first; ties: declaration order
};

/// The hybrid state s = (z, x).
struct HybridState {
  LocationId location = 0;
  Eigen::VectorXd x;
};

struct StepResult {
  std::optional<TransitionId> fired;  ///< the transition taken at t_k, if any
  bool input_saturated = false;       ///< u was outside U and was clipped
  bool invariant_holds = true;        ///< inv(z_{k+1}) at (x_{k+1}, shared_k)
};

class HybridAutomaton {
 public:
  /// An automaton with state dimension n ≥ 1 and input dimension m ≥ 0 (0: an
  /// automaton without inputs, like a person). U defaults to all of R^m.
  /// Throws std::invalid_argument on negative dimensions or n = 0.
  HybridAutomaton(std::string name, int state_dim, int input_dim);

  /// Sets U = [u_min, u_max]; throws std::invalid_argument on a dimension
  /// mismatch or u_min > u_max.
  void set_input_bounds(Eigen::VectorXd u_min, Eigen::VectorXd u_max);
  /// Adds a location; throws std::invalid_argument without a flow or on a duplicate name.
  LocationId add_location(LocationSpec location);
  /// Adds a transition; throws std::invalid_argument on unknown locations or without a guard.
  TransitionId add_transition(TransitionSpec transition);

  const std::string& name() const { return name_; }
  int state_dim() const { return state_dim_; }
  int input_dim() const { return input_dim_; }
  const Eigen::VectorXd& input_min() const { return u_min_; }
  const Eigen::VectorXd& input_max() const { return u_max_; }
  int location_count() const { return static_cast<int>(locations_.size()); }
  int transition_count() const { return static_cast<int>(transitions_.size()); }
  const LocationSpec& location(LocationId z) const { return locations_.at(z); }
  const TransitionSpec& transition(TransitionId t) const { return transitions_.at(t); }
  /// The location named `name`, or nullopt.
  std::optional<LocationId> find_location(std::string_view name) const;

  /// Does x satisfy the invariant of location z?
  bool invariant_holds(LocationId z, const Eigen::VectorXd& x, const SharedVariables& shared) const;
  /// The first location (declaration order) whose invariant holds at x, for
  /// choosing an initial location consistently; nullopt if none does.
  std::optional<LocationId> initial_location(const Eigen::VectorXd& x,
                                             const SharedVariables& shared) const;
  /// The transition that would fire from `s` now (step 2 of the semantics).
  std::optional<TransitionId> enabled_transition(const HybridState& s,
                                                 const SharedVariables& shared) const;

  /// Advances `s` by one step of dt_s seconds with input u, following the
  /// semantics in the file comment. Throws std::invalid_argument if the state
  /// or input dimension is wrong, the location is unknown or dt_s ≤ 0.
  StepResult step(HybridState& s, const Eigen::VectorXd& u, const SharedVariables& shared,
                  double dt_s) const;

 private:
  std::string name_;
  int state_dim_;
  int input_dim_;
  Eigen::VectorXd u_min_;
  Eigen::VectorXd u_max_;
  std::vector<LocationSpec> locations_;
  std::vector<TransitionSpec> transitions_;
  /// Per location: its outgoing transitions, sorted by priority (descending),
  /// declaration order among equals, so step() takes the first enabled one.
  std::vector<std::vector<TransitionId>> outgoing_;
};

}  // namespace strata
