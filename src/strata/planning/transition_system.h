#pragma once
/// @file
/// The planning layer's state transition system Σ = (S, A, δ), δ: S × A → 2^S
/// (SPEC §1.2), as an immutable value: every (state, action) pair has a list of
/// successors, each with a probability and a reward; a pair without successors
/// is not available in that state. Entering a goal state ends an episode;
/// entering a forbidden state is refused (the system stays where it is and
/// receives the problem's blocked reward), like a wall.
///
/// The successors are stored compressed (CSR): pair p = s·|A| + a owns the
/// entries [offset(p), offset(p+1)) of flat arrays, so learners walk plain
/// arrays in their hot loops.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace strata {

using StateId = std::int32_t;   ///< index into S, 0-based
using ActionId = std::int32_t;  ///< index into A, 0-based
inline constexpr StateId kNoState = -1;

/// One entry of δ(s, a).
struct Successor {
  StateId to = kNoState;
  double probability = 1.0;
  double reward = 0.0;
};

/// One entry of δ(s, a) as a sampling loop reads it: the running sum of the
/// pair's probabilities up to this entry, the reward and the successor in
/// one record, so that a sampled step touches one cache line instead of one
/// per flat array.
struct PackedSuccessor {
  double cumulative = 1.0;
  double reward = 0.0;
  StateId to = kNoState;
};

/// Records readable after the last entry of packed_successors() (not part of it).
inline constexpr int kPackedSuccessorPadding = 4;

class TransitionSystemBuilder;

class TransitionSystem {
 public:
  TransitionSystem() = default;

  int num_states() const { return static_cast<int>(state_names_.size()); }
  int num_actions() const { return static_cast<int>(action_names_.size()); }
  std::size_t num_transitions() const { return to_.size(); }

  /// Range [begin, end) of (s, a)'s entries in the flat arrays.
  std::int32_t begin(StateId s, ActionId a) const { return offsets_[pair(s, a)]; }
  std::int32_t end(StateId s, ActionId a) const { return offsets_[pair(s, a) + 1]; }
  bool available(StateId s, ActionId a) const { return begin(s, a) != end(s, a); }
  /// The actions available in s, ascending.
  std::span<const ActionId> available_actions(StateId s) const {
    return {available_.data() + available_offsets_[s],
            available_.data() + available_offsets_[s + 1]};
  }

  /// CSR offsets: pair s·|A| + a owns [offsets[pair], offsets[pair + 1]).
  std::span<const std::int32_t> offsets() const { return offsets_; }
  /// Available actions of s are available_flat()[available_offsets()[s] ..
  /// available_offsets()[s + 1]).
  std::span<const std::int32_t> available_offsets() const { return available_offsets_; }
  std::span<const ActionId> available_flat() const { return available_; }
  // Flat successor arrays (indexed by the ranges above).
  std::span<const StateId> successor_states() const { return to_; }
  std::span<const double> successor_probabilities() const { return probability_; }
  /// Running sums of the probabilities within each pair's range (the last is 1),
  /// for sampling by one uniform draw.
  std::span<const double> successor_cumulative() const { return cumulative_; }
  std::span<const double> successor_rewards() const { return reward_; }
  /// The same entries as one array of records (indexed by the ranges above).
  /// kPackedSuccessorPadding further records follow the span in memory.
  std::span<const PackedSuccessor> packed_successors() const {
    return {packed_.data(), to_.size()};
  }
  std::vector<Successor> successors(StateId s, ActionId a) const;

  StateId start() const { return start_; }
  bool is_goal(StateId s) const { return goal_[s] != 0; }
  bool is_forbidden(StateId s) const { return forbidden_[s] != 0; }
  std::span<const std::uint8_t> goal_mask() const { return goal_; }
  std::span<const std::uint8_t> forbidden_mask() const { return forbidden_; }
  std::vector<StateId> goals() const;

  const std::string& state_name(StateId s) const { return state_names_[s]; }
  const std::string& action_name(ActionId a) const { return action_names_[a]; }
  /// kNoState / -1 when absent (linear search: for files and tests, not hot loops).
  StateId find_state(std::string_view name) const;
  ActionId find_action(std::string_view name) const;

  /// The same Σ with another start state or goal set (cheap to state, copies
  /// arrays; a temporary's are moved, so a chain copies once).
  TransitionSystem with_start(StateId start) const&;
  TransitionSystem with_start(StateId start) &&;
  TransitionSystem with_goals(std::span<const StateId> goals) const&;
  TransitionSystem with_goals(std::span<const StateId> goals) &&;

 private:
  friend class TransitionSystemBuilder;
  std::size_t pair(StateId s, ActionId a) const {
    return static_cast<std::size_t>(s) * action_names_.size() + static_cast<std::size_t>(a);
  }

  std::vector<std::string> state_names_;
  std::vector<std::string> action_names_;
  std::vector<std::int32_t> offsets_;  // |S|·|A| + 1
  std::vector<StateId> to_;
  std::vector<double> probability_;
  std::vector<double> cumulative_;
  std::vector<double> reward_;
  std::vector<PackedSuccessor> packed_;
  std::vector<std::int32_t> available_offsets_;  // |S| + 1
  std::vector<ActionId> available_;
  std::vector<std::uint8_t> goal_;
  std::vector<std::uint8_t> forbidden_;
  StateId start_ = 0;
};

/// Collects states, actions and transitions, then checks and freezes them.
/// Transitions may be added in any order.
class TransitionSystemBuilder {
 public:
  /// Names may be empty (then "s<i>" / "a<i>" is used).
  TransitionSystemBuilder(int num_states, int num_actions);
  void set_state_name(StateId s, std::string name);
  void set_action_name(ActionId a, std::string name);
  /// Precondition (checked, std::invalid_argument): ids in range, p in (0, 1].
  void add(StateId from, ActionId action, StateId to, double probability, double reward);
  void set_start(StateId s);
  void add_goal(StateId s);
  void add_forbidden(StateId s);
  /// Reserves room for `n` transitions.
  void reserve(std::size_t n);

  /// Throws std::invalid_argument if a pair's probabilities do not sum to 1
  /// within `probability_tolerance`. Entries keep their insertion order within a pair.
  TransitionSystem build(double probability_tolerance = 1e-9) &&;

 private:
  struct Entry {
    std::int64_t pair;
    StateId to;
    double probability;
    double reward;
  };
  int num_states_;
  int num_actions_;
  std::vector<std::string> state_names_;
  std::vector<std::string> action_names_;
  std::vector<Entry> entries_;
  std::vector<std::uint8_t> goal_;
  std::vector<std::uint8_t> forbidden_;
  StateId start_ = 0;
};

}  // namespace strata
