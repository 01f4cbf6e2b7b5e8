#pragma once
// Small transition systems shared by the planning tests.

#include "strata/core/rng.h"
#include "strata/planning/transition_system.h"

namespace strata::testing {

/// A deterministic n x n grid: actions up, down, left, right; -1 per move,
/// -10 and no movement against the border; start (0, 0), goal (n-1, n-1).
/// State id = y·n + x.
inline TransitionSystem grid_world(int n) {
  TransitionSystemBuilder b(n * n, 4);
  const char* names[] = {"up", "down", "left", "right"};
  const int dx[] = {0, 0, -1, 1}, dy[] = {1, -1, 0, 0};
  for (int a = 0; a < 4; ++a) b.set_action_name(a, names[a]);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      for (int a = 0; a < 4; ++a) {
        const int nx = x + dx[a], ny = y + dy[a];
        const bool inside = nx >= 0 && ny >= 0 && nx < n && ny < n;
        b.add(y * n + x, a, inside ? ny * n + nx : y * n + x, 1.0, inside ? -1.0 : -10.0);
      }
    }
  }
  b.set_start(0);
  b.add_goal(n * n - 1);
  return std::move(b).build();
}

/// A random MDP: every state has 1..actions available actions with 1..3
/// successors of random probabilities and rewards in [-5, 0); the last state is the goal.
inline TransitionSystem random_mdp(int states, int actions, Rng& rng) {
  TransitionSystemBuilder b(states, actions);
  for (StateId s = 0; s < states; ++s) {
    for (ActionId a = 0; a < actions; ++a) {
      if (a > 0 && rng.bernoulli(0.3)) continue;
      const int k = 1 + static_cast<int>(rng.uniform_index(3));
      double w[3], sum = 0;
      for (int i = 0; i < k; ++i) sum += (w[i] = 0.1 + rng.uniform01());
      StateId used[3] = {-1, -1, -1};
      double left = 1.0;
      for (int i = 0; i < k; ++i) {
        StateId to;
        bool dup;
        do {
          to = static_cast<StateId>(rng.uniform_index(states));
          dup = false;
          for (int j = 0; j < i; ++j) dup = dup || used[j] == to;
        } while (dup);
        used[i] = to;
        const double p = i + 1 == k ? left : w[i] / sum;
        left -= p;
        b.add(s, a, to, p, -5.0 * rng.uniform01() - 0.01);
      }
    }
  }
  b.set_start(0);
  b.add_goal(states - 1);
  return std::move(b).build(1e-9);
}

}  // namespace strata::testing
