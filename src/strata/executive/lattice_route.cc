#include "strata/executive/lattice_route.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <utility>

#include "strata/hybrid/robot.h"

namespace strata {

namespace {

// The successor of (s, a) in a deterministic Σ, kNoState if not available.
StateId successor(const TransitionSystem& ts, StateId s, ActionId a) {
  const std::int32_t b = ts.begin(s, a);
  return b == ts.end(s, a) ? kNoState : ts.successor_states()[b];
}

double reward_of(const TransitionSystem& ts, StateId s, ActionId a) {
  return ts.successor_rewards()[ts.begin(s, a)];
}

double penalty(const PlanningProblem& p, int k, StateId s) {
  return p.penalties != nullptr ? p.penalties->at(k, s) : 0.0;
}

void finish(const Abstraction& abstraction, GroundedPlan& plan) {
  plan.poses.clear();
  for (StateId s : plan.states) plan.poses.push_back(abstraction.representative(s));
  plan.reached_goal = true;
}

// Uniform-cost search over Σ, one visit per state (the first, cheapest
// expansion), penalties at the depth a state is entered.
GroundedPlan search_plan(const Abstraction& abstraction, const PlanningProblem& problem,
                         std::span<const std::uint8_t> refused, StateId start) {
  const TransitionSystem& ts = *problem.system;
  struct Node {
    StateId state;
    int parent;
    ActionId action;
    int depth;
    double cost;
  };
  std::vector<Node> nodes{{start, -1, -1, 0, 0.0}};
  std::vector<std::uint8_t> closed(static_cast<std::size_t>(ts.num_states()), 0);
  using Entry = std::pair<double, int>;  // ties by node index: deterministic
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  open.push({0.0, 0});
  int goal = -1;
  while (!open.empty()) {
    const int i = open.top().second;
    open.pop();
    const Node n = nodes[static_cast<std::size_t>(i)];
    if (ts.is_goal(n.state)) {
      goal = i;
      break;
    }
    if (closed[static_cast<std::size_t>(n.state)] != 0 || n.depth >= problem.max_steps) continue;
    closed[static_cast<std::size_t>(n.state)] = 1;
    for (ActionId a : ts.available_actions(n.state)) {
      const StateId t = successor(ts, n.state, a);
      if (t == kNoState || t == n.state || refused[static_cast<std::size_t>(t)] != 0 ||
          closed[static_cast<std::size_t>(t)] != 0) {
        continue;
      }
      const double cost = n.cost - reward_of(ts, n.state, a) + penalty(problem, n.depth + 1, t);
      nodes.push_back({t, i, a, n.depth + 1, cost});
      open.push({cost, static_cast<int>(nodes.size()) - 1});
    }
  }
  GroundedPlan plan;
  if (goal < 0) {
    plan.message = "no path in the lattice from the robot's state reaches the goal within " +
                   std::to_string(problem.max_steps) + " actions";
    return plan;
  }
  for (int i = goal; i >= 0; i = nodes[static_cast<std::size_t>(i)].parent) {
    plan.states.push_back(nodes[static_cast<std::size_t>(i)].state);
    if (nodes[static_cast<std::size_t>(i)].parent >= 0) {
      plan.actions.push_back(nodes[static_cast<std::size_t>(i)].action);
    }
  }
  std::reverse(plan.states.begin(), plan.states.end());
  std::reverse(plan.actions.begin(), plan.actions.end());
  plan.total_reward = -nodes[static_cast<std::size_t>(goal)].cost;
  finish(abstraction, plan);
  return plan;
}

}  // namespace

StateId lattice_start_state(const Abstraction& abstraction, const Pose2& pose) {
  const AbstractionParams& p = abstraction.params();
  const double reach = 2.0 * p.merge_distance_m;
  StateId best = kNoState;
  double best_e = std::numeric_limits<double>::infinity();
  if (std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.phi)) {
    for (StateId s = 0; s < abstraction.system().num_states(); ++s) {
      const Pose2 r = abstraction.representative(s);
      const double d = (r.position() - pose.position()).norm();
      if (d > reach) continue;
      const double ep = d / p.merge_distance_m;
      const double eh = std::abs(wrap_angle(r.phi - pose.phi)) / p.merge_heading_rad;
      if (const double e = ep * ep + eh * eh; e < best_e) {
        best_e = e;
        best = s;
      }
    }
  }
  return best != kNoState ? best : abstraction.nearest_state(pose);
}

GroundedPlan lattice_plan(const Abstraction& abstraction, const PlanningProblem& problem,
                          std::span<const double> q, StateId start) {
  GroundedPlan plan;
  const TransitionSystem& ts = *problem.system;
  if (start == kNoState || start >= ts.num_states()) {
    plan.message = "the robot's pose has no lattice state";
    return plan;
  }
  std::vector<std::uint8_t> refused(ts.forbidden_mask().begin(), ts.forbidden_mask().end());
  for (StateId b : problem.blocked) refused[static_cast<std::size_t>(b)] = 1;
  const int na = ts.num_actions();
  const std::size_t layer_size = static_cast<std::size_t>(ts.num_states()) * na;
  const int layers = q.size() >= layer_size ? static_cast<int>(q.size() / layer_size) : 0;
  StateId s = start;
  plan.states.push_back(s);
  std::vector<ActionId> order;
  for (int k = 0; k < problem.max_steps && layers > 0 && !ts.is_goal(s); ++k) {
    const double* qs = q.data() + q_layer_offset(k, layers, ts.num_states(), na) +
                       static_cast<std::size_t>(s) * na;
    order.assign(ts.available_actions(s).begin(), ts.available_actions(s).end());
    std::stable_sort(order.begin(), order.end(),
                     [qs](ActionId x, ActionId y) { return qs[x] > qs[y]; });
    StateId next = kNoState;
    for (ActionId a : order) {
      const StateId t = successor(ts, s, a);
      if (t == kNoState || t == s || refused[static_cast<std::size_t>(t)] != 0) continue;
      next = t;
      plan.actions.push_back(a);
      plan.total_reward += reward_of(ts, s, a) - penalty(problem, k + 1, t);
      break;
    }
    if (next == kNoState) break;
    s = next;
    plan.states.push_back(s);
  }
  if (ts.is_goal(s)) {
    finish(abstraction, plan);
    return plan;
  }
  // The greedy walk is stuck (every successor refused) or loops: search.
  return search_plan(abstraction, problem, refused, start);
}

std::vector<Pose2> lattice_reference(const Abstraction& abstraction, const Pose2& pose,
                                     const GroundedPlan& plan) {
  std::vector<Pose2> out{pose};
  const int n = abstraction.substeps();
  for (std::size_t i = 0; i < plan.actions.size(); ++i) {
    const Pose2 from = abstraction.representative(plan.states[i]);
    const Pose2 to = abstraction.representative(plan.states[i + 1]);
    const std::vector<RobotState> y =
        reference_trajectory(abstraction, from, std::span<const ActionId>(&plan.actions[i], 1));
    const RobotState& end = y.back();
    const Vec2 d0 = i == 0 ? Vec2(pose.x - from.x, pose.y - from.y) : Vec2::Zero();
    const double h0 = i == 0 ? wrap_angle(pose.phi - from.phi) : 0.0;
    const Vec2 d1(to.x - end[0], to.y - end[1]);
    const double h1 = wrap_angle(to.phi - end[2]);
    for (int j = 1; j <= n; ++j) {
      const double w = static_cast<double>(j) / n;
      const Vec2 d = (1.0 - w) * d0 + w * d1;
      const RobotState& x = y[static_cast<std::size_t>(j)];
      // Headings stay continuous (no 2π jumps between primitives).
      const double phi = x[2] + (1.0 - w) * h0 + w * h1;
      out.push_back(
          {x[0] + d.x(), x[1] + d.y(), out.back().phi + wrap_angle(phi - out.back().phi)});
    }
  }
  return out;
}

}  // namespace strata
