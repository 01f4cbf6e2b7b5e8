#include "strata/hybrid/automaton.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace strata {

void SharedVariables::set(std::string_view name, Eigen::VectorXd value) {
  for (auto& [n, v] : values_) {
    if (n == name) {
      v = std::move(value);
      return;
    }
  }
  values_.emplace_back(std::string(name), std::move(value));
}

const Eigen::VectorXd* SharedVariables::find(std::string_view name) const {
  for (const auto& [n, v] : values_) {
    if (n == name) return &v;
  }
  return nullptr;
}

const Eigen::VectorXd& SharedVariables::get(std::string_view name) const {
  if (const Eigen::VectorXd* v = find(name)) return *v;
  throw std::out_of_range("shared variable '" + std::string(name) + "' is not set");
}

HybridAutomaton::HybridAutomaton(std::string name, int state_dim, int input_dim)
    : name_(std::move(name)), state_dim_(state_dim), input_dim_(input_dim) {
  if (state_dim < 1 || input_dim < 0) {
    throw std::invalid_argument("hybrid automaton '" + name_ + "': bad dimensions");
  }
  const double inf = std::numeric_limits<double>::infinity();
  u_min_ = Eigen::VectorXd::Constant(input_dim, -inf);
  u_max_ = Eigen::VectorXd::Constant(input_dim, inf);
}

void HybridAutomaton::set_input_bounds(Eigen::VectorXd u_min, Eigen::VectorXd u_max) {
  if (u_min.size() != input_dim_ || u_max.size() != input_dim_ ||
      (u_min.array() > u_max.array()).any()) {
    throw std::invalid_argument("hybrid automaton '" + name_ + "': bad input bounds");
  }
  u_min_ = std::move(u_min);
  u_max_ = std::move(u_max);
}

LocationId HybridAutomaton::add_location(LocationSpec location) {
  if (!location.flow) {
    throw std::invalid_argument("location '" + location.name + "' has no flow");
  }
  if (find_location(location.name)) {
    throw std::invalid_argument("duplicate location '" + location.name + "'");
  }
  locations_.push_back(std::move(location));
  outgoing_.emplace_back();
  return static_cast<LocationId>(locations_.size() - 1);
}

TransitionId HybridAutomaton::add_transition(TransitionSpec transition) {
  const int n = location_count();
  if (transition.from < 0 || transition.from >= n || transition.to < 0 || transition.to >= n) {
    throw std::invalid_argument("transition '" + transition.name + "' has an unknown location");
  }
  if (!transition.guard) {
    throw std::invalid_argument("transition '" + transition.name + "' has no guard");
  }
  const auto id = static_cast<TransitionId>(transitions_.size());
  auto& out = outgoing_[static_cast<std::size_t>(transition.from)];
  const int priority = transition.priority;
  transitions_.push_back(std::move(transition));
  // Insert after every transition of equal or higher priority: ties keep
  // declaration order.
  const auto pos = std::find_if(out.begin(), out.end(), [&](TransitionId t) {
    return transitions_[static_cast<std::size_t>(t)].priority < priority;
  });
  out.insert(pos, id);
  return id;
}

std::optional<LocationId> HybridAutomaton::find_location(std::string_view name) const {
  for (std::size_t i = 0; i < locations_.size(); ++i) {
    if (locations_[i].name == name) return static_cast<LocationId>(i);
  }
  return std::nullopt;
}

bool HybridAutomaton::invariant_holds(LocationId z, const Eigen::VectorXd& x,
                                      const SharedVariables& shared) const {
  const LocationSpec& loc = locations_.at(static_cast<std::size_t>(z));
  return !loc.invariant || loc.invariant(x, shared);
}

std::optional<LocationId> HybridAutomaton::initial_location(const Eigen::VectorXd& x,
                                                            const SharedVariables& shared) const {
  for (LocationId z = 0; z < location_count(); ++z) {
    if (invariant_holds(z, x, shared)) return z;
  }
  return std::nullopt;
}

std::optional<TransitionId> HybridAutomaton::enabled_transition(
    const HybridState& s, const SharedVariables& shared) const {
  for (TransitionId t : outgoing_.at(static_cast<std::size_t>(s.location))) {
    if (transitions_[static_cast<std::size_t>(t)].guard(s.x, shared)) return t;
  }
  return std::nullopt;
}

StepResult HybridAutomaton::step(HybridState& s, const Eigen::VectorXd& u,
                                 const SharedVariables& shared, double dt_s) const {
  if (s.x.size() != state_dim_ || u.size() != input_dim_) {
    throw std::invalid_argument("hybrid automaton '" + name_ + "': state or input dimension");
  }
  if (s.location < 0 || s.location >= location_count()) {
    throw std::invalid_argument("hybrid automaton '" + name_ + "': unknown location");
  }
  if (!(dt_s > 0.0)) throw std::invalid_argument("hybrid automaton step: dt must be positive");

  StepResult result;
  const Eigen::VectorXd u_sat = u.cwiseMax(u_min_).cwiseMin(u_max_);
  result.input_saturated = (u_sat.array() != u.array()).any();

  result.fired = enabled_transition(s, shared);
  if (result.fired) {
    const TransitionSpec& t = transitions_[static_cast<std::size_t>(*result.fired)];
    if (t.reset) s.x = t.reset(s.x, shared);
    s.location = t.to;
  }
  s.x = locations_[static_cast<std::size_t>(s.location)].flow(s.x, u_sat, shared, dt_s);
  if (s.x.size() != state_dim_) {
    throw std::logic_error("hybrid automaton '" + name_ +
                           "': a flow or reset changed the dimension");
  }
  result.invariant_holds = invariant_holds(s.location, s.x, shared);
  return result;
}

}  // namespace strata
