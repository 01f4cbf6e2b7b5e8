#include "strata/planning/learners.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>

#include "strata/core/rng.h"
#include "strata/planning/value_iteration.h"

namespace strata {
namespace {

enum class TdRule { kSarsa, kQLearning, kExpectedSarsa };

constexpr std::uint8_t kGoalFlag = 1;     // entering the state ends the episode
constexpr std::uint8_t kRefusedFlag = 2;  // forbidden or blocked: the move is refused

// Read-only view of what one episode step needs, set up once per solve.
struct StepModel {
  const std::int32_t* begin = nullptr;  // CSR offsets, |S|·|A| + 1
  const PackedSuccessor* successors = nullptr;
  const std::int32_t* avail_begin = nullptr;
  const ActionId* avail = nullptr;
  const std::uint8_t* flags = nullptr;  // kGoalFlag | kRefusedFlag per state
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

// An index in [0, n) from a uniform u (no 64-bit division as in Rng::uniform_index).
inline int index_of(double u, int n) {
  const int i = static_cast<int>(u * n);
  return i < n ? i : n - 1;
}

// Greedy action of s, ties broken at random. Unavailable actions hold
// kUnavailableQ (solve_from sets it), so a compile-time action count kM
// lets the maximum run over the whole row without branches, and a bit mask
// of the maximising actions resolves the usual single winner without a draw.
template <int kM>
inline ActionId greedy(const StepModel& m, const double* qs, StateId s, Rng& rng) {
  if constexpr (kM > 0) {
    double best;
    if constexpr (kM == 5) {  // a tree: the maximum is on the step-to-step dependency chain
      best = std::max(std::max(qs[0], qs[1]), std::max(std::max(qs[2], qs[3]), qs[4]));
    } else {
      best = qs[0];
      for (int a = 1; a < kM; ++a) best = std::max(best, qs[a]);
    }
    // Every available value −∞ (a caller's table): only the general loop
    // keeps the unavailable actions out of the tie.
    if (best == kUnavailableQ) return greedy<0>(m, qs, s, rng);
    unsigned mask = 0;
    // ≥ is == against the maximum (solve_from leaves no NaN in the table)
    // and needs one flag test where == needs an ordered-equal pair.
    for (int a = 0; a < kM; ++a) mask |= static_cast<unsigned>(qs[a] >= best) << a;
    if ((mask & (mask - 1)) != 0) {  // ties
      int ties = 0;                  // (std::popcount is a libgcc call without -mpopcnt)
      for (unsigned t = mask; t != 0; t &= t - 1) ++ties;
      int pick = index_of(rng.uniform01(), ties);
      while (pick-- > 0) mask &= mask - 1;
    }
    return static_cast<ActionId>(std::countr_zero(mask));
  } else {
    const ActionId* first = m.avail + m.avail_begin[s];
    const int count = m.avail_begin[s + 1] - m.avail_begin[s];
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
      int pick = index_of(rng.uniform01(), ties);
      for (int i = 0; i < count; ++i) {
        if (qs[first[i]] == best_q && pick-- == 0) return first[i];
      }
    }
    return best;
  }
}

// ε-greedy choice among the available actions (-1: none available). The
// draws (ε test, exploratory action, tie-break) and their order are those of
// the general loop, so both loops give the same curve for a seed.
template <int kM>
inline ActionId choose(const StepModel& m, const double* q, StateId s, double epsilon, Rng& rng) {
  const int count = m.avail_begin[s + 1] - m.avail_begin[s];
  if (count == 0) return -1;
  if (epsilon > 0.0 && rng.uniform01() < epsilon) {
    return m.avail[m.avail_begin[s] + index_of(rng.uniform01(), count)];
  }
  const int num_actions = kM > 0 ? kM : m.num_actions;
  return greedy<kM>(m, q + static_cast<std::size_t>(s) * num_actions, s, rng);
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

// Eligibility traces, allocated once per solve: a dense e
// over all pairs and the list of pairs with e > 0.
struct Traces {
  std::vector<double> e;
  std::vector<std::int32_t> active;
  void reset() {
    for (std::int32_t p : active) e[p] = 0.0;
    active.clear();
  }
};

constexpr double kTraceCutoff = 1e-3;

// Q += α·δ·e over the trace, then decay it; the one-step update without
// traces (kTraces = false, λ = 0: the trace code is not in that loop at all).
template <bool kTraces>
inline void apply_td(double* q, std::size_t pair, double delta, const LearnerOptions& o,
                     Traces& tr) {
  if (!kTraces) {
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

template <bool kTraces>
inline void visit(Traces& tr, std::size_t pair) {
  if (!kTraces) return;
  if (tr.e[pair] == 0.0) tr.active.push_back(static_cast<std::int32_t>(pair));
  tr.e[pair] = 1.0;
}

template <TdRule kRule, int kM, bool kTraces>
EpisodeStats run_episode(const StepModel& model, double* q, StateId start, int max_steps,
                         const LearnerOptions& options, double epsilon, Rng& caller_rng,
                         Traces& tr) {
  // Local copies: stores into q (double*) could alias the referenced doubles
  // and would force reloading them after every update; the generator's copy
  // keeps its state in registers, and the caller's continues from it.
  const StepModel m = model;
  const LearnerOptions o = options;
  Rng rng = caller_rng;
  struct WriteBack {
    Rng& to;
    const Rng& from;
    ~WriteBack() { to = from; }
  } write_back{caller_rng, rng};
  tr.reset();
  EpisodeStats st;
  st.epsilon = epsilon;
  if (m.flags[start] & kGoalFlag) {
    st.reached_goal = true;
    return st;
  }
  const int num_actions = kM > 0 ? kM : m.num_actions;
  StateId s = start;
  ActionId a = choose<kM>(m, layer(m, q, 0), s, epsilon, rng);
  double* q_now = layer(m, q, 0);
  double total = 0.0;
  int k = 0;
  for (; k < max_steps && a >= 0; ++k) {
    const std::size_t sa = static_cast<std::size_t>(s) * num_actions + a;
    const std::size_t pair = static_cast<std::size_t>(q_now - q) + sa;
    double* q_next = k + 1 < m.layers ? q_now + m.layer_size : q_now;
    // Successor by one uniform draw: its index is the number of cumulative
    // probabilities at or below the draw (a count, not a data-dependent branch).
    const PackedSuccessor* entries = m.successors + m.begin[sa];
    const std::int32_t count = m.begin[sa + 1] - m.begin[sa];
    std::int32_t i = 0;
    if (count == 1) {
      // deterministic: no draw
    } else if (count <= kPackedSuccessorPadding + 1) {
      // A fixed number of masked comparisons: a loop over `count` entries
      // mispredicts its exit whenever the successor count changes.
      const double u = rng.uniform01();
      for (int j = 0; j < kPackedSuccessorPadding; ++j) {
        i += static_cast<int>(j + 1 < count) & static_cast<int>(entries[j].cumulative <= u);
      }
    } else {
      const double u = rng.uniform01();
      for (std::int32_t j = 0; j + 1 < count; ++j) i += entries[j].cumulative <= u;
    }
    StateId next = entries[i].to;
    double r = entries[i].reward;
    std::uint8_t flags = m.flags[next];
    if (flags & kRefusedFlag) {
      next = s;
      r = m.blocked_reward;
      flags = m.flags[s];
    }
    if (k + 1 < m.penalty_steps) r -= m.penalties->row(k + 1)[next];
    total += r;
    visit<kTraces>(tr, pair);
    if (flags & kGoalFlag) {
      apply_td<kTraces>(q, pair, r - q[pair], o, tr);
      st.reached_goal = true;
      ++k;
      break;
    }
    const ActionId next_a = choose<kM>(m, q_next, next, epsilon, rng);
    if (next_a < 0) {  // no action available: the episode ends in next
      apply_td<kTraces>(q, pair, r - q[pair], o, tr);
      ++k;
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
    apply_td<kTraces>(q, pair, r + o.gamma * target - q[pair], o, tr);
    if constexpr (kRule == TdRule::kQLearning) {
      // Watkins: the trace only follows greedy behaviour.
      if (kTraces && q_next[static_cast<std::size_t>(next) * num_actions + next_a] < target) {
        tr.reset();
      }
    }
    s = next;
    a = next_a;
    q_now = q_next;
  }
  st.total_reward = total;
  st.steps = k;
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
    std::vector<std::uint8_t> flags = refused_mask(problem);
    for (StateId st = 0; st < ts.num_states(); ++st) {
      flags[st] = static_cast<std::uint8_t>((flags[st] ? kRefusedFlag : 0) |
                                            (ts.is_goal(st) ? kGoalFlag : 0));
    }
    StepModel m;
    m.begin = ts.offsets().data();
    m.successors = ts.packed_successors().data();
    m.flags = flags.data();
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
    // The paper's five primitives get an unrolled argmax, other systems the
    // general loop; one-step learning a loop without the trace code.
    auto* const run =
        m.num_actions == 5
            ? (options_.lambda > 0.0 ? &run_episode<kRule, 5, true> : &run_episode<kRule, 5, false>)
            : (options_.lambda > 0.0 ? &run_episode<kRule, 0, true>
                                     : &run_episode<kRule, 0, false>);
    for (int e = 0; e < budget.max_episodes; ++e) {
      if (e > 0 && std::isfinite(budget.max_wall_time_s)) {
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (elapsed >= budget.max_wall_time_s) break;
      }
      EpisodeStats st = run(m, result.q.data(), start, episode_cap, options_, epsilon, rng, traces);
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
