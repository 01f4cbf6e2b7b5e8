#include "strata/planning/transition_system.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace strata {

std::vector<Successor> TransitionSystem::successors(StateId s, ActionId a) const {
  std::vector<Successor> out;
  for (std::int32_t i = begin(s, a); i < end(s, a); ++i) {
    out.push_back({to_[i], probability_[i], reward_[i]});
  }
  return out;
}

std::vector<StateId> TransitionSystem::goals() const {
  std::vector<StateId> out;
  for (StateId s = 0; s < num_states(); ++s) {
    if (goal_[s]) out.push_back(s);
  }
  return out;
}

StateId TransitionSystem::find_state(std::string_view name) const {
  for (StateId s = 0; s < num_states(); ++s) {
    if (state_names_[s] == name) return s;
  }
  return kNoState;
}

ActionId TransitionSystem::find_action(std::string_view name) const {
  for (ActionId a = 0; a < num_actions(); ++a) {
    if (action_names_[a] == name) return a;
  }
  return -1;
}

TransitionSystem TransitionSystem::with_start(StateId start) const& {
  return TransitionSystem(*this).with_start(start);
}

TransitionSystem TransitionSystem::with_start(StateId start) && {
  if (start < 0 || start >= num_states()) throw std::invalid_argument("start state out of range");
  start_ = start;
  return std::move(*this);
}

TransitionSystem TransitionSystem::with_goals(std::span<const StateId> goals) const& {
  return TransitionSystem(*this).with_goals(goals);
}

TransitionSystem TransitionSystem::with_goals(std::span<const StateId> goals) && {
  for (StateId g : goals) {
    if (g < 0 || g >= num_states()) throw std::invalid_argument("goal state out of range");
  }
  std::fill(goal_.begin(), goal_.end(), std::uint8_t{0});
  for (StateId g : goals) goal_[g] = 1;
  return std::move(*this);
}

TransitionSystemBuilder::TransitionSystemBuilder(int num_states, int num_actions)
    : num_states_(num_states), num_actions_(num_actions) {
  if (num_states <= 0 || num_actions <= 0) {
    throw std::invalid_argument("a transition system needs at least one state and one action");
  }
  state_names_.resize(num_states);
  action_names_.resize(num_actions);
  goal_.assign(num_states, 0);
  forbidden_.assign(num_states, 0);
}

void TransitionSystemBuilder::set_state_name(StateId s, std::string name) {
  if (s < 0 || s >= num_states_) throw std::invalid_argument("state out of range");
  state_names_[s] = std::move(name);
}

void TransitionSystemBuilder::set_action_name(ActionId a, std::string name) {
  if (a < 0 || a >= num_actions_) throw std::invalid_argument("action out of range");
  action_names_[a] = std::move(name);
}

void TransitionSystemBuilder::add(StateId from, ActionId action, StateId to, double probability,
                                  double reward) {
  if (from < 0 || from >= num_states_ || to < 0 || to >= num_states_) {
    throw std::invalid_argument("transition state out of range");
  }
  if (action < 0 || action >= num_actions_) throw std::invalid_argument("action out of range");
  if (!(probability > 0.0 && probability <= 1.0) || !std::isfinite(reward)) {
    throw std::invalid_argument("transition probability must lie in (0, 1], reward be finite");
  }
  entries_.push_back(
      {static_cast<std::int64_t>(from) * num_actions_ + action, to, probability, reward});
}

void TransitionSystemBuilder::set_start(StateId s) {
  if (s < 0 || s >= num_states_) throw std::invalid_argument("start out of range");
  start_ = s;
}

void TransitionSystemBuilder::add_goal(StateId s) {
  if (s < 0 || s >= num_states_) throw std::invalid_argument("goal out of range");
  goal_[s] = 1;
}

void TransitionSystemBuilder::add_forbidden(StateId s) {
  if (s < 0 || s >= num_states_) throw std::invalid_argument("forbidden state out of range");
  forbidden_[s] = 1;
}

void TransitionSystemBuilder::reserve(std::size_t n) {
  entries_.reserve(n);
}

TransitionSystem TransitionSystemBuilder::build(double probability_tolerance) && {
  // Builders that add in pair order (the abstractions) need no sort.
  const auto by_pair = [](const Entry& a, const Entry& b) { return a.pair < b.pair; };
  if (!std::is_sorted(entries_.begin(), entries_.end(), by_pair)) {
    std::stable_sort(entries_.begin(), entries_.end(), by_pair);
  }
  TransitionSystem ts;
  const std::size_t pairs = static_cast<std::size_t>(num_states_) * num_actions_;
  if (entries_.size() > static_cast<std::size_t>(INT32_MAX)) {
    throw std::invalid_argument("too many transitions");
  }
  ts.offsets_.assign(pairs + 1, 0);
  ts.to_.reserve(entries_.size());
  ts.probability_.reserve(entries_.size());
  ts.cumulative_.reserve(entries_.size());
  ts.reward_.reserve(entries_.size());
  ts.packed_.reserve(entries_.size());
  std::size_t i = 0;
  for (std::size_t p = 0; p < pairs; ++p) {
    ts.offsets_[p] = static_cast<std::int32_t>(ts.to_.size());
    double sum = 0.0;
    const std::size_t first = i;
    for (; i < entries_.size() && entries_[i].pair == static_cast<std::int64_t>(p); ++i) {
      sum += entries_[i].probability;
    }
    if (i == first) continue;
    if (std::abs(sum - 1.0) > probability_tolerance) {
      throw std::invalid_argument("probabilities of state " + std::to_string(p / num_actions_) +
                                  ", action " + std::to_string(p % num_actions_) + " sum to " +
                                  std::to_string(sum));
    }
    double running = 0.0;
    for (std::size_t k = first; k < i; ++k) {
      ts.to_.push_back(entries_[k].to);
      ts.probability_.push_back(entries_[k].probability);
      running += entries_[k].probability;
      // The last running sum is exactly 1 so that a draw in [0, 1) always lands.
      ts.cumulative_.push_back(k + 1 == i ? 1.0 : running);
      ts.reward_.push_back(entries_[k].reward);
      ts.packed_.push_back({ts.cumulative_.back(), entries_[k].reward, entries_[k].to});
    }
  }
  ts.offsets_[pairs] = static_cast<std::int32_t>(ts.to_.size());
  // Readable records past the last pair: samplers may compare a fixed number
  // of entries and mask the ones beyond a pair's range.
  ts.packed_.resize(ts.packed_.size() + kPackedSuccessorPadding);
  ts.available_offsets_.assign(num_states_ + 1, 0);
  for (StateId s = 0; s < num_states_; ++s) {
    ts.available_offsets_[s] = static_cast<std::int32_t>(ts.available_.size());
    for (ActionId a = 0; a < num_actions_; ++a) {
      const std::size_t p = static_cast<std::size_t>(s) * num_actions_ + a;
      if (ts.offsets_[p] != ts.offsets_[p + 1]) {
        ts.available_.push_back(a);
      }
    }
  }
  ts.available_offsets_[num_states_] = static_cast<std::int32_t>(ts.available_.size());
  auto fallback = [](char prefix, int i, const std::string& name) {
    if (!name.empty()) return name;
    std::string out(1, prefix);
    out += std::to_string(i);
    return out;
  };
  for (StateId s = 0; s < num_states_; ++s)
    ts.state_names_.push_back(fallback('s', s, state_names_[s]));
  for (ActionId a = 0; a < num_actions_; ++a) {
    ts.action_names_.push_back(fallback('a', a, action_names_[a]));
  }
  ts.goal_ = std::move(goal_);
  ts.forbidden_ = std::move(forbidden_);
  ts.start_ = start_;
  return ts;
}

}  // namespace strata
