#include "strata/planning/learners.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "strata/core/rng.h"
#include "strata/planning/value_iteration.h"

namespace strata {
namespace {

enum class TdRule { kSarsa, kQLearning, kExpectedSarsa };

// Read-only view of what one episode step needs, set up once per solve.
struct StepModel {
  const std::int32_t* begin = nullptr;  // CSR offsets, |S|·|A| + 1
  const StateId* to = nullptr;
  const double* cumulative = nullptr;
  const double* reward = nullptr;
  const std::int32_t* avail_begin = nullptr;
  const ActionId* avail = nullptr;
  const std::uint8_t* goal = nullptr;
  const std::uint8_t* refused = nullptr;
  const StepPenalties* penalties = nullptr;
  int penalty_steps = 0;
  int num_actions = 0;
  int layers = 1;  // time layers of Q (planner.h)
  std::size_t layer_size = 0;
  double blocked_reward = -10.0;
};

inline double* layer(const StepModel& m, double* q, int k) {
  return q + (k < m.layers - 1 ? k : m.layers - 1) * m.layer_size;
}

// An index in [0, n) from one uniform draw: a 64-bit division per call (as in
// Rng::uniform_index) would cost more than the rest of a TD step; the bias of
// scaling a 53-bit uniform is below n / 2^53.
inline int draw_index(Rng& rng, int n) {
  const int i = static_cast<int>(rng.uniform01() * n);
  return i < n ? i : n - 1;
}

// ε-greedy choice among the available actions, ties broken at random.
inline ActionId choose(const StepModel& m, const double* q, StateId s, double epsilon, Rng& rng) {
  const ActionId* first = m.avail + m.avail_begin[s];
  const int count = m.avail_begin[s + 1] - m.avail_begin[s];
  if (count == 0) return -1;
  if (epsilon > 0.0 && rng.uniform01() < epsilon) {
    return first[draw_index(rng, count)];
  }
  const double* qs = q + static_cast<std::size_t>(s) * m.num_actions;
  ActionId best = first[0];
  double best_q = qs[best];
  int ties = 1;
  for (int i = 1; i < count; ++i) {
    const double v = qs[first[i]];
    if (v > best_q) {
      best_q = v;
      best = first[i];
      ties = 1;
    } else if (v == best_q) {
      ++ties;
    }
  }
  if (ties > 1) {
    int pick = draw_index(rng, ties);
    for (int i = 0; i < count; ++i) {
      if (qs[first[i]] == best_q && pick-- == 0) return first[i];
    }
  }
  return best;
}

inline double max_q(const StepModel& m, const double* q, StateId s) {
  const ActionId* first = m.avail + m.avail_begin[s];
  const int count = m.avail_begin[s + 1] - m.avail_begin[s];
  const double* qs = q + static_cast<std::size_t>(s) * m.num_actions;
  double best = qs[first[0]];
  for (int i = 1; i < count; ++i) best = std::max(best, qs[first[i]]);
  return best;
}

inline double expected_q(const StepModel& m, const double* q, StateId s, double epsilon) {
  const ActionId* first = m.avail + m.avail_begin[s];
  const int count = m.avail_begin[s + 1] - m.avail_begin[s];
  const double* qs = q + static_cast<std::size_t>(s) * m.num_actions;
  double best = qs[first[0]], sum = 0.0;
  for (int i = 0; i < count; ++i) {
    best = std::max(best, qs[first[i]]);
    sum += qs[first[i]];
  }
  return (1.0 - epsilon) * best + epsilon * sum / count;
}

// Eligibility traces, allocated once per solve: a dense e over all pairs and
// the list of pairs with e > 0.
struct Traces {
  std::vector<double> e;
  std::vector<std::int32_t> active;
  void reset() {
    for (std::int32_t p : active) e[p] = 0.0;
    active.clear();
  }
};

constexpr double kTraceCutoff = 1e-3;

// Q += α·δ·e over the trace, then decay it; the one-step update when λ = 0.
inline void apply_td(double* q, std::size_t pair, double delta, const LearnerOptions& o,
                     Traces& tr) {
  if (o.lambda <= 0.0) {
    q[pair] += o.alpha * delta;
    return;
  }
  const double decay = o.gamma * o.lambda;
  for (std::size_t i = 0; i < tr.active.size();) {
    const std::int32_t p = tr.active[i];
    q[p] += o.alpha * delta * tr.e[p];
    tr.e[p] *= decay;
    if (tr.e[p] < kTraceCutoff) {
      tr.e[p] = 0.0;
      tr.active[i] = tr.active.back();
      tr.active.pop_back();
    } else {
      ++i;
    }
  }
}

inline void visit(Traces& tr, std::size_t pair, const LearnerOptions& o) {
  if (o.lambda <= 0.0) return;
  if (tr.e[pair] == 0.0) tr.active.push_back(static_cast<std::int32_t>(pair));
  tr.e[pair] = 1.0;
}

template <TdRule kRule>
EpisodeStats run_episode(const StepModel& m, double* q, StateId start, int max_steps,
                         const LearnerOptions& o, double epsilon, Rng& rng, Traces& tr) {
  tr.reset();
  EpisodeStats st;
  st.epsilon = epsilon;
  if (m.goal[start]) {
    st.reached_goal = true;
    return st;
  }
  StateId s = start;
  ActionId a = choose(m, layer(m, q, 0), s, epsilon, rng);
  const int num_actions = m.num_actions;
  double* q_now = layer(m, q, 0);
  for (int k = 0; k < max_steps && a >= 0; ++k) {
    const std::size_t sa = static_cast<std::size_t>(s) * num_actions + a;
    const std::size_t pair = static_cast<std::size_t>(q_now - q) + sa;
    double* q_next = layer(m, q, k + 1);
    std::int32_t i = m.begin[sa];
    const std::int32_t last = m.begin[sa + 1] - 1;
    if (i < last) {
      const double u = rng.uniform01();
      while (i < last && m.cumulative[i] <= u) ++i;
    }
    StateId next = m.to[i];
    double r = m.reward[i];
    if (m.refused[next]) {
      next = s;
      r = m.blocked_reward;
    }
    if (k + 1 < m.penalty_steps) r -= m.penalties->row(k + 1)[next];
    st.total_reward += r;
    ++st.steps;
    visit(tr, pair, o);
    if (m.goal[next]) {
      apply_td(q, pair, r - q[pair], o, tr);
      st.reached_goal = true;
      break;
    }
    const ActionId next_a = choose(m, q_next, next, epsilon, rng);
    if (next_a < 0) {  // no action available: the episode ends in next
      apply_td(q, pair, r - q[pair], o, tr);
      break;
    }
    double target;
    if constexpr (kRule == TdRule::kSarsa) {
      target = q_next[static_cast<std::size_t>(next) * num_actions + next_a];
    } else if constexpr (kRule == TdRule::kQLearning) {
      target = max_q(m, q_next, next);
    } else {
      target = expected_q(m, q_next, next, epsilon);
    }
    apply_td(q, pair, r + o.gamma * target - q[pair], o, tr);
    if constexpr (kRule == TdRule::kQLearning) {
      // Watkins: the trace only follows greedy behaviour.
      if (o.lambda > 0.0 &&
          q_next[static_cast<std::size_t>(next) * num_actions + next_a] < target) {
        tr.reset();
      }
    }
    s = next;
    a = next_a;
    q_now = q_next;
  }
  return st;
}

template <TdRule kRule>
class TdPlanner final : public Planner {
 public:
  explicit TdPlanner(const LearnerOptions& options) : options_(options) {}

 protected:
  void do_solve(const PlanningProblem& problem, const PlanningBudget& budget, Rng& rng,
                PlanResult& result) const override {
    const TransitionSystem& ts = *problem.system;
    const std::vector<std::uint8_t> refused = refused_mask(problem);
    StepModel m;
    m.begin = ts.offsets().data();
    m.to = ts.successor_states().data();
    m.cumulative = ts.successor_cumulative().data();
    m.reward = ts.successor_rewards().data();
    m.goal = ts.goal_mask().data();
    m.refused = refused.data();
    m.penalties = problem.penalties;
    m.penalty_steps = problem.penalties ? problem.penalties->steps() : 0;
    m.num_actions = ts.num_actions();
    m.blocked_reward = problem.blocked_reward;
    m.layers = result.q_layers;
    m.layer_size = static_cast<std::size_t>(ts.num_states()) * ts.num_actions();
    m.avail_begin = ts.available_offsets().data();
    m.avail = ts.available_flat().data();

    const auto t0 = std::chrono::steady_clock::now();
    const StateId start = problem.start_state();
    const int episode_cap =
        problem.episode_max_steps > 0 ? problem.episode_max_steps : problem.max_steps;
    double epsilon = options_.epsilon;
    Traces traces;
    if (options_.lambda > 0.0) {
      traces.e.assign(result.q.size(), 0.0);
      traces.active.reserve(result.q.size());
    }
    result.episodes.reserve(static_cast<std::size_t>(std::min(budget.max_episodes, 1 << 20)));
    for (int e = 0; e < budget.max_episodes; ++e) {
      if (e > 0 && std::isfinite(budget.max_wall_time_s)) {
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (elapsed >= budget.max_wall_time_s) break;
      }
      EpisodeStats st = run_episode<kRule>(m, result.q.data(), start, episode_cap, options_,
                                           epsilon, rng, traces);
      result.updates += st.steps;
      if (budget.track_greedy_return) st.greedy_return = evaluate_greedy_return(problem, result.q);
      result.episodes.push_back(st);
      epsilon = std::max(epsilon * options_.epsilon_decay, options_.epsilon_min);
    }
  }

 private:
  std::string_view do_name() const override {
    if constexpr (kRule == TdRule::kSarsa) return "sarsa";
    if constexpr (kRule == TdRule::kQLearning) return "q-learning";
    return "expected-sarsa";
  }
  PlannerCapabilities do_capabilities() const override {
    return {.learns_from_episodes = true, .uses_time_penalties = true, .exact = false};
  }

  LearnerOptions options_;
};

class ValueIterationPlanner final : public Planner {
 public:
  explicit ValueIterationPlanner(const LearnerOptions& options) : options_(options) {}

 protected:
  void do_solve(const PlanningProblem& problem, const PlanningBudget&, Rng&,
                PlanResult& result) const override {
    ValueIterationResult vi =
        value_iteration(problem, options_.gamma, options_.vi_tolerance, options_.vi_max_iterations);
    result.q = std::move(vi.q);
    result.value_iterations = vi.iterations;
  }

 private:
  std::string_view do_name() const override { return "value-iteration"; }
  PlannerCapabilities do_capabilities() const override {
    return {.learns_from_episodes = false, .uses_time_penalties = false, .exact = true};
  }
  LearnerOptions options_;
};

}  // namespace

std::unique_ptr<Planner> make_sarsa(const LearnerOptions& options) {
  return std::make_unique<TdPlanner<TdRule::kSarsa>>(options);
}
std::unique_ptr<Planner> make_q_learning(const LearnerOptions& options) {
  return std::make_unique<TdPlanner<TdRule::kQLearning>>(options);
}
std::unique_ptr<Planner> make_expected_sarsa(const LearnerOptions& options) {
  return std::make_unique<TdPlanner<TdRule::kExpectedSarsa>>(options);
}
std::unique_ptr<Planner> make_value_iteration_planner(const LearnerOptions& options) {
  return std::make_unique<ValueIterationPlanner>(options);
}

}  // namespace strata
