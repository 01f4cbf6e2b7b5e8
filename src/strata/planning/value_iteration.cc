#include "strata/planning/value_iteration.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace strata {

std::vector<std::uint8_t> refused_mask(const PlanningProblem& problem) {
  const TransitionSystem& ts = *problem.system;
  std::vector<std::uint8_t> mask(ts.forbidden_mask().begin(), ts.forbidden_mask().end());
  for (StateId s : problem.blocked) mask[s] = 1;
  return mask;
}

ActionId greedy_action(const TransitionSystem& ts, std::span<const double> q, StateId s) {
  const std::size_t base = static_cast<std::size_t>(s) * ts.num_actions();
  ActionId best = -1;
  double best_q = -std::numeric_limits<double>::infinity();
  for (ActionId a : ts.available_actions(s)) {
    if (best < 0 || q[base + a] > best_q) {
      best = a;
      best_q = q[base + a];
    }
  }
  return best;
}

namespace {

// Σ's pairs as a deterministic unit-cost graph: one successor per available
// pair; every move into another, admitted state has the same reward
// `step` < 0; every outcome that stays (a hit, a refused move) has a reward
// no higher. Then every path to a goal of d steps earns at most the sum of d
// steps and any path that never reaches a goal less than every finite one, so
// the optimum of each state is the shortest path's: a breadth-first search
// is the exact solution (Dijkstra with unit costs). Every state but the goals
// needs an action: a state without any ends the episode with 0, like a goal.
struct UnitSteps {
  bool holds = false;
  double step = 0.0;
};

UnitSteps unit_steps(const PlanningProblem& problem, std::span<const std::uint8_t> mask) {
  const TransitionSystem& ts = *problem.system;
  const auto to = ts.successor_states();
  const auto prob = ts.successor_probabilities();
  const auto rew = ts.successor_rewards();
  UnitSteps u;
  bool have_step = false;
  double worst_stay = -std::numeric_limits<double>::infinity();
  for (StateId s = 0; s < ts.num_states(); ++s) {
    if (!ts.is_goal(s) && ts.available_actions(s).empty()) return u;
    for (ActionId a : ts.available_actions(s)) {
      const std::int32_t i = ts.begin(s, a);
      if (ts.end(s, a) != i + 1 || prob[i] != 1.0) return u;
      const bool refused = mask[to[i]] != 0;
      if (refused || to[i] == s) {
        worst_stay = std::max(worst_stay, refused ? problem.blocked_reward : rew[i]);
      } else if (!have_step) {
        have_step = true;
        u.step = rew[i];
      } else if (rew[i] != u.step) {
        return u;
      }
    }
  }
  u.holds = have_step && u.step < 0.0 && worst_stay <= u.step;
  return u;
}

// Predecessor lists of the admitted moves (s → t, t ≠ s, t not refused) as
// CSR arrays: the predecessors of t are list[first[t] .. first[t + 1]).
struct Predecessors {
  std::vector<std::int32_t> first;
  std::vector<StateId> list;
};

Predecessors predecessors_of(const TransitionSystem& ts, std::span<const std::uint8_t> mask) {
  const int n = ts.num_states();
  const auto to = ts.successor_states();
  Predecessors p;
  p.first.assign(static_cast<std::size_t>(n) + 1, 0);
  auto each_move = [&](auto&& f) {
    for (StateId s = 0; s < n; ++s) {
      for (ActionId a : ts.available_actions(s)) {
        for (std::int32_t i = ts.begin(s, a), e = ts.end(s, a); i < e; ++i) {
          if (!mask[to[i]] && to[i] != s) f(s, to[i]);
        }
      }
    }
  };
  each_move([&](StateId, StateId t) { ++p.first[t + 1]; });
  for (int t = 0; t < n; ++t) p.first[t + 1] += p.first[t];
  p.list.resize(static_cast<std::size_t>(p.first[n]));
  std::vector<std::int32_t> fill(p.first.begin(), p.first.end() - 1);
  each_move([&](StateId s, StateId t) { p.list[fill[t]++] = s; });
  return p;
}

ValueIterationResult value_iteration_impl(const PlanningProblem& problem, double gamma,
                                          double tolerance, int max_iterations,
                                          bool shortest_path_start) {
  const TransitionSystem& ts = *problem.system;
  const int n = ts.num_states(), m = ts.num_actions();
  const std::vector<std::uint8_t> mask = refused_mask(problem);
  const auto to = ts.successor_states();
  const auto prob = ts.successor_probabilities();
  const auto rew = ts.successor_rewards();
  ValueIterationResult out;
  out.values.assign(n, 0.0);
  std::vector<double>& v = out.values;
  // Sweep order: backward breadth-first from the goals, so one Gauss–Seidel
  // sweep carries values along shortest paths; states that cannot reach a goal
  // come last.
  const Predecessors pred = predecessors_of(ts, mask);
  std::vector<StateId> order;
  std::vector<std::int32_t> depth(n, -1);  // steps to the nearest goal, -1: none
  for (StateId s = 0; s < n; ++s) {
    if (ts.is_goal(s)) {
      depth[s] = 0;
      order.push_back(s);
    }
  }
  for (std::size_t head = 0; head < order.size(); ++head) {
    const StateId t = order[head];
    for (std::int32_t i = pred.first[t]; i < pred.first[t + 1]; ++i) {
      const StateId p = pred.list[i];
      if (depth[p] < 0) {
        depth[p] = depth[t] + 1;
        order.push_back(p);
      }
    }
  }
  for (StateId s = 0; s < n; ++s) {
    if (depth[s] < 0) order.push_back(s);
  }
  // On a deterministic unit-cost Σ (unit_steps) the breadth-first depths are
  // the exact solution: start the sweeps there, so that the first sweep only
  // confirms the Bellman equation (the shortest path's value is computed as
  // a sweep computes it, r + γ·V(s') along the path, so it is the sweeps'
  // fixed point to the last bit). Without this start the sweeps need about
  // as many passes as the longest shortest path has steps.
  if (shortest_path_start) {
    if (const UnitSteps u = unit_steps(problem, mask); u.holds) {
      std::vector<double> at_depth{0.0};
      for (StateId s : order) {
        if (depth[s] < 0 || ts.is_goal(s) || ts.available_actions(s).empty()) continue;
        while (static_cast<int>(at_depth.size()) <= depth[s]) {
          double c = 0.0;
          c += 1.0 * (u.step + gamma * at_depth.back());
          at_depth.push_back(c);
        }
        v[s] = at_depth[depth[s]];
      }
    }
  }
  std::vector<StateId> active;
  for (StateId s : order) {
    if (!ts.is_goal(s) && !ts.available_actions(s).empty()) active.push_back(s);
  }
  for (out.iterations = 0; out.iterations < max_iterations;) {
    ++out.iterations;
    double change = 0.0;
    for (StateId s : active) {
      double best = -std::numeric_limits<double>::infinity();
      for (ActionId a : ts.available_actions(s)) {
        // The self-loop part of the action is solved in closed form,
        // q = (c + p_self·r_self) / (1 − γ·p_self): the exact fixed point of
        // repeating the action while it stays, which removes the slow
        // geometric convergence that stochastic self-loops cause.
        double c = 0.0, p_self = 0.0;
        for (std::int32_t i = ts.begin(s, a), e = ts.end(s, a); i < e; ++i) {
          const bool refused = mask[to[i]] != 0;
          const StateId next = refused ? s : to[i];
          const double r = refused ? problem.blocked_reward : rew[i];
          if (next == s) {
            c += prob[i] * r;
            p_self += prob[i];
          } else {
            c += prob[i] * (r + gamma * v[next]);
          }
        }
        const double denom = 1.0 - gamma * p_self;
        const double qa = denom > 1e-12 ? c / denom : c + gamma * p_self * v[s];
        best = std::max(best, qa);
      }
      change = std::max(change, std::abs(best - v[s]));
      v[s] = best;
    }
    if (change < tolerance) {
      out.converged = true;
      break;
    }
  }
  out.q.assign(static_cast<std::size_t>(n) * m, kUnavailableQ);
  for (StateId s = 0; s < n; ++s) {
    for (ActionId a : ts.available_actions(s)) {
      double qa = 0.0;
      for (std::int32_t i = ts.begin(s, a), e = ts.end(s, a); i < e; ++i) {
        const bool refused = mask[to[i]] != 0;
        const StateId next = refused ? s : to[i];
        const double r = refused ? problem.blocked_reward : rew[i];
        qa += prob[i] * (r + gamma * (ts.is_goal(next) ? 0.0 : v[next]));
      }
      out.q[static_cast<std::size_t>(s) * m + a] = qa;
    }
  }
  return out;
}

}  // namespace

ValueIterationResult value_iteration(const PlanningProblem& problem, double gamma, double tolerance,
                                     int max_iterations) {
  return value_iteration_impl(problem, gamma, tolerance, max_iterations, true);
}

ValueIterationResult value_iteration_by_sweeps(const PlanningProblem& problem, double gamma,
                                               double tolerance, int max_iterations) {
  return value_iteration_impl(problem, gamma, tolerance, max_iterations, false);
}

ValueIterationResult soft_value_iteration(const PlanningProblem& problem, double gamma,
                                          double epsilon, double tolerance, int max_iterations) {
  ValueIterationResult out = value_iteration(problem, gamma, tolerance, max_iterations);
  if (epsilon <= 0.0) return out;
  const TransitionSystem& ts = *problem.system;
  const int n = ts.num_states(), m = ts.num_actions();
  const std::vector<std::uint8_t> mask = refused_mask(problem);
  const auto to = ts.successor_states();
  const auto prob = ts.successor_probabilities();
  const auto rew = ts.successor_rewards();
  std::vector<double>& v = out.values;
  // Q's part that does not depend on V, and each entry's successor after refusals.
  std::vector<double> base(ts.num_transitions());
  std::vector<StateId> next(ts.num_transitions());
  for (StateId s = 0; s < n; ++s) {
    for (ActionId a : ts.available_actions(s)) {
      for (std::int32_t i = ts.begin(s, a), e = ts.end(s, a); i < e; ++i) {
        const bool refused = mask[to[i]] != 0;
        next[i] = refused ? s : to[i];
        base[i] = prob[i] * (refused ? problem.blocked_reward : rew[i]);
      }
    }
  }
  // V* is an upper bound of V_ε; the ε-greedy backup is a γ-contraction, so
  // Gauss–Seidel sweeps from V* converge to it monotonically.
  out.converged = false;
  std::vector<double> qs(m);
  for (int it = 0; it < max_iterations; ++it) {
    ++out.iterations;
    double change = 0.0;
    for (StateId s = 0; s < n; ++s) {
      const auto actions = ts.available_actions(s);
      if (ts.is_goal(s) || actions.empty()) continue;
      double best = -std::numeric_limits<double>::infinity(), sum = 0.0;
      for (ActionId a : actions) {
        double qa = 0.0;
        for (std::int32_t i = ts.begin(s, a), e = ts.end(s, a); i < e; ++i) {
          qa += base[i] + gamma * prob[i] * (ts.is_goal(next[i]) ? 0.0 : v[next[i]]);
        }
        best = std::max(best, qa);
        sum += qa;
      }
      const double vs =
          (1.0 - epsilon) * best + epsilon * sum / static_cast<double>(actions.size());
      change = std::max(change, std::abs(vs - v[s]));
      v[s] = vs;
    }
    if (change < tolerance) {
      out.converged = true;
      break;
    }
  }
  for (StateId s = 0; s < n; ++s) {
    for (ActionId a : ts.available_actions(s)) {
      double qa = 0.0;
      for (std::int32_t i = ts.begin(s, a), e = ts.end(s, a); i < e; ++i) {
        qa += base[i] + gamma * prob[i] * (ts.is_goal(next[i]) ? 0.0 : v[next[i]]);
      }
      out.q[static_cast<std::size_t>(s) * m + a] = qa;
    }
  }
  return out;
}

namespace {

double penalty(const StepPenalties* pen, int k, StateId s) {
  return pen ? pen->at(k, s) : 0.0;
}

}  // namespace

namespace {

// Backward induction over (s, k); with `reach` the states are visited in
// order of their distance from the start and step k stops after those within
// k steps (reach_count[k] of them): the others cannot be occupied at step k,
// and their successors are within k + 1 steps, so every value read was
// written in the step before.
double backward_induction(const PlanningProblem& problem, std::span<const StateId> reach_order,
                          std::span<const std::int32_t> reach_count) {
  const TransitionSystem& ts = *problem.system;
  const int n = ts.num_states();
  const std::vector<std::uint8_t> mask = refused_mask(problem);
  const auto to = ts.successor_states();
  const auto prob = ts.successor_probabilities();
  const auto rew = ts.successor_rewards();
  std::vector<double> next_v(n, 0.0), v(n, 0.0);
  const StepPenalties* pen = problem.penalties;
  const bool restricted = !reach_order.empty();
  for (int k = problem.max_steps - 1; k >= 0; --k) {
    const int count =
        restricted ? reach_count[std::min<std::size_t>(k, reach_count.size() - 1)] : n;
    // Once every state is within reach the order does not matter (each step
    // reads only the step after it): plain index order then.
    const bool indexed = restricted && count < n;
    for (int j = 0; j < count; ++j) {
      const StateId s = indexed ? reach_order[j] : j;
      if (ts.is_goal(s) || ts.available_actions(s).empty()) {
        v[s] = 0.0;
        continue;
      }
      double best = -std::numeric_limits<double>::infinity();
      for (ActionId a : ts.available_actions(s)) {
        double qa = 0.0;
        for (std::int32_t i = ts.begin(s, a), e = ts.end(s, a); i < e; ++i) {
          const bool refused = mask[to[i]] != 0;
          const StateId nx = refused ? s : to[i];
          const double r = (refused ? problem.blocked_reward : rew[i]) - penalty(pen, k + 1, nx);
          qa += prob[i] * (r + next_v[nx]);
        }
        best = std::max(best, qa);
      }
      v[s] = best;
    }
    std::swap(v, next_v);
  }
  const StateId start = problem.start_state();
  return ts.is_goal(start) ? 0.0 : next_v[start];
}

}  // namespace

double optimal_expected_return_by_induction(const PlanningProblem& problem) {
  return backward_induction(problem, {}, {});
}

double optimal_expected_return(const PlanningProblem& problem) {
  const TransitionSystem& ts = *problem.system;
  const int n = ts.num_states();
  const StateId start = problem.start_state();
  if (ts.is_goal(start)) return 0.0;
  const std::vector<std::uint8_t> mask = refused_mask(problem);
  const auto to = ts.successor_states();
  // Breadth first from the start over every possible outcome (a refused move
  // stays); a goal ends the episode, so it is not expanded.
  std::vector<std::int32_t> dist(n, -1);
  std::vector<StateId> order{start};
  dist[start] = 0;
  int goal_steps = -1;
  for (std::size_t head = 0; head < order.size(); ++head) {
    const StateId s = order[head];
    if (ts.is_goal(s)) {
      if (goal_steps < 0) goal_steps = dist[s];
      continue;
    }
    if (dist[s] >= problem.max_steps) continue;
    for (ActionId a : ts.available_actions(s)) {
      for (std::int32_t i = ts.begin(s, a), e = ts.end(s, a); i < e; ++i) {
        const StateId t = mask[to[i]] ? s : to[i];
        if (dist[t] < 0) {
          dist[t] = dist[s] + 1;
          order.push_back(t);
        }
      }
    }
  }
  if (problem.penalties == nullptr && goal_steps >= 0) {
    if (const UnitSteps u = unit_steps(problem, mask); u.holds) {
      // The return the induction computes along the shortest path, summed as
      // it sums: V_k = r + V_{k+1} from the goal's 0.
      double value = 0.0;
      for (int k = 0; k < goal_steps; ++k) {
        double qa = 0.0;
        qa += 1.0 * ((u.step - 0.0) + value);
        value = qa;
      }
      return value;
    }
  }
  // order is by distance; reach_count[k]: how many are within k steps.
  std::vector<std::int32_t> reach_count;
  for (std::size_t j = 0; j < order.size(); ++j) {
    while (static_cast<int>(reach_count.size()) < dist[order[j]]) {
      reach_count.push_back(static_cast<std::int32_t>(j));
    }
  }
  reach_count.push_back(static_cast<std::int32_t>(order.size()));
  return backward_induction(problem, order, reach_count);
}

double greedy_expected_return(const PlanningProblem& problem, std::span<const double> q) {
  const TransitionSystem& ts = *problem.system;
  const int n = ts.num_states();
  const std::vector<std::uint8_t> mask = refused_mask(problem);
  const auto to = ts.successor_states();
  const auto prob = ts.successor_probabilities();
  const auto rew = ts.successor_rewards();
  // The greedy policy breaks ties uniformly at random, as the learners do.
  // With time layers (planner.h) the maximising actions depend on the
  // step's layer. Layer l < last is used at step l only, where each live
  // state is visited once: its ties are found there. The last (stationary)
  // layer's are found when a state first carries mass in it and kept:
  // tied[tied_begin[s] .. + tied_count[s]); tied_begin −1: not yet.
  const std::size_t layer_size = static_cast<std::size_t>(n) * ts.num_actions();
  const int layers = static_cast<int>(q.size() / layer_size);
  std::vector<std::int32_t> tied_begin(static_cast<std::size_t>(n), -1);
  std::vector<std::int32_t> tied_count(static_cast<std::size_t>(n), 0);
  std::vector<ActionId> tied, step_tied;
  const auto find_ties = [&](std::span<const double> ql, StateId s, std::vector<ActionId>& out) {
    const ActionId best = greedy_action(ts, ql, s);
    if (best >= 0) {
      const std::size_t row = static_cast<std::size_t>(s) * ts.num_actions();
      for (ActionId a : ts.available_actions(s)) {
        if (ql[row + a] == ql[row + best]) out.push_back(a);
      }
    }
  };
  // Forward propagation of the state distribution; only states carrying mass are visited.
  std::vector<double> mass(n, 0.0), next_mass(n, 0.0);
  std::vector<StateId> live, next_live;
  std::vector<std::uint8_t> listed(n, 0);
  const StateId start = problem.start_state();
  if (ts.is_goal(start)) return 0.0;
  mass[start] = 1.0;
  live.push_back(start);
  double expected = 0.0;
  for (int k = 0; k < problem.max_steps && !live.empty(); ++k) {
    next_live.clear();
    const int l = std::min(k, layers - 1);
    const std::span<const double> ql =
        q.subspan(static_cast<std::size_t>(l) * layer_size, layer_size);
    for (StateId s : live) {
      const double ms = mass[s];
      mass[s] = 0.0;
      if (ms == 0.0) continue;
      const ActionId* acts = nullptr;
      int ties = 0;
      if (l == layers - 1) {
        if (tied_begin[s] < 0) {
          tied_begin[s] = static_cast<std::int32_t>(tied.size());
          find_ties(ql, s, tied);
          tied_count[s] = static_cast<std::int32_t>(tied.size()) - tied_begin[s];
        }
        acts = tied.data() + tied_begin[s];
        ties = tied_count[s];
      } else {
        step_tied.clear();
        find_ties(ql, s, step_tied);
        acts = step_tied.data();
        ties = static_cast<int>(step_tied.size());
      }
      if (ties == 0) continue;
      for (int t = 0; t < ties; ++t) {
        const ActionId a = acts[t];
        for (std::int32_t i = ts.begin(s, a), e = ts.end(s, a); i < e; ++i) {
          const bool refused = mask[to[i]] != 0;
          const StateId nx = refused ? s : to[i];
          const double w = ms * prob[i] / ties;
          expected += w * ((refused ? problem.blocked_reward : rew[i]) -
                           penalty(problem.penalties, k + 1, nx));
          if (ts.is_goal(nx)) continue;
          next_mass[nx] += w;
          if (!listed[nx]) {
            listed[nx] = 1;
            next_live.push_back(nx);
          }
        }
      }
    }
    for (StateId s : next_live) listed[s] = 0;
    std::swap(mass, next_mass);
    std::swap(live, next_live);
  }
  return expected;
}

bool greedy_path(const PlanningProblem& problem, std::span<const double> q,
                 std::vector<ActionId>* plan, std::vector<StateId>* path, double* total_reward,
                 bool* cycles) {
  const TransitionSystem& ts = *problem.system;
  const std::vector<std::uint8_t> mask = refused_mask(problem);
  const auto to = ts.successor_states();
  const auto prob = ts.successor_probabilities();
  const auto rew = ts.successor_rewards();
  double total = 0.0;
  if (total_reward) *total_reward = 0.0;
  if (cycles) *cycles = false;
  plan->clear();
  path->clear();
  StateId s = problem.start_state();
  path->push_back(s);
  const std::size_t layer_size = static_cast<std::size_t>(ts.num_states()) * ts.num_actions();
  const int layers = static_cast<int>(q.size() / layer_size);
  std::vector<std::uint8_t> seen_stationary;  // states met in the last (stationary) layer
  bool looping = false;
  for (int k = 0; k < problem.max_steps; ++k) {
    if (ts.is_goal(s)) return true;
    if (!looping && k >= layers - 1) {
      if (seen_stationary.empty())
        seen_stationary.assign(static_cast<std::size_t>(ts.num_states()), 0);
      if (seen_stationary[s] != 0) {
        looping = true;  // the rest repeats: count it, keep it out of plan and path
        if (cycles) *cycles = true;
      }
      seen_stationary[s] = 1;
    }
    const ActionId a = greedy_action(
        ts, q.subspan(q_layer_offset(k, layers, ts.num_states(), ts.num_actions()), layer_size), s);
    if (a < 0) return false;
    std::int32_t best = ts.begin(s, a);
    for (std::int32_t i = best + 1; i < ts.end(s, a); ++i) {
      if (prob[i] > prob[best]) best = i;
    }
    const bool refused = mask[to[best]] != 0;
    s = refused ? s : to[best];
    total += (refused ? problem.blocked_reward : rew[best]) - penalty(problem.penalties, k + 1, s);
    if (total_reward) *total_reward = total;
    if (!looping) {
      plan->push_back(a);
      path->push_back(s);
    }
  }
  return !looping && ts.is_goal(s);
}

}  // namespace strata

namespace strata {

double greedy_path_return(const PlanningProblem& problem, std::span<const double> q) {
  std::vector<ActionId> plan;
  std::vector<StateId> path;
  double total = 0.0;
  greedy_path(problem, q, &plan, &path, &total);
  return total;
}

double evaluate_greedy_return(const PlanningProblem& problem, std::span<const double> q) {
  return problem.greedy_evaluator ? problem.greedy_evaluator(q)
                                  : greedy_expected_return(problem, q);
}

}  // namespace strata
