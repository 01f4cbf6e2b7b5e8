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

// Bit mask of the maximising actions of a row of five (the paper's
// primitives); 0 when every value is −∞ (a caller's table), where only the
// general loop keeps the unavailable actions out of the tie. Unavailable
// actions hold kUnavailableQ (solve_from sets it), so the maximum runs over
// the whole row without branches.
inline unsigned argmax_mask5(const double* qs) {
  // A tree: without ArgmaxMasks the maximum is on the step-to-step chain.
  const double best = std::max(std::max(qs[0], qs[1]), std::max(std::max(qs[2], qs[3]), qs[4]));
  if (best == kUnavailableQ) return 0;
  unsigned mask = 0;
  // ≥ is == against the maximum (solve_from leaves no NaN in the table)
  // and needs one flag test where == needs an ordered-equal pair.
  for (int a = 0; a < 5; ++a) mask |= static_cast<unsigned>(qs[a] >= best) << a;
  return mask;
}

// One of the actions of a non-empty mask, ties broken at random; the usual
// single winner needs no draw.
inline ActionId pick_from_mask(unsigned mask, Rng& rng) {
  if ((mask & (mask - 1)) != 0) {  // ties
    int ties = 0;                  // (std::popcount is a libgcc call without -mpopcnt)
    for (unsigned t = mask; t != 0; t &= t - 1) ++ties;
    int pick = index_of(rng.uniform01(), ties);
    while (pick-- > 0) mask &= mask - 1;
  }
  return static_cast<ActionId>(std::countr_zero(mask));
}

// Greedy action of s over the available actions, ties broken at random.
inline ActionId greedy_general(const StepModel& m, const double* qs, StateId s, Rng& rng) {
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

inline void refresh_mask(std::uint8_t* masks, const double* q_layer, StateId s) {
  masks[s] = static_cast<std::uint8_t>(argmax_mask5(q_layer + 5 * static_cast<std::size_t>(s)));
}

// The argmax masks of the five-primitive loop without traces, one byte per
// (layer, state) and kept in step with Q: a step's greedy choice is then one
// load instead of a row's maximum on the step-to-step dependency chain. Only
// that loop has them: one TD update changes one row, and re-deriving its
// mask is off the chain, where a trace's update touches many rows.
struct ArgmaxMasks {
  std::vector<std::uint8_t> mask;  // argmax_mask5 of every row of Q
  void fill(const double* q, std::size_t rows) {
    mask.resize(rows);
    for (std::size_t r = 0; r < rows; ++r)
      mask[r] = static_cast<std::uint8_t>(argmax_mask5(q + 5 * r));
  }
};

// ε-greedy choice among the available actions (-1: none available). The
// draws (ε test, exploratory action, tie-break) and their order are the same
// in every loop, so all loops give the same curve for a seed. kM is 5 (the
// paper's primitives) or 0 (any action count); `masks` is the layer's
// ArgmaxMasks when the loop keeps them, else null.
template <int kM>
inline ActionId choose(const StepModel& m, const double* q, const std::uint8_t* masks, StateId s,
                       double epsilon, Rng& rng) {
  const int count = m.avail_begin[s + 1] - m.avail_begin[s];
  if (count == 0) return -1;
  if (epsilon > 0.0 && rng.uniform01() < epsilon) {
    return m.avail[m.avail_begin[s] + index_of(rng.uniform01(), count)];
  }
  const int num_actions = kM > 0 ? kM : m.num_actions;
  const double* qs = q + static_cast<std::size_t>(s) * num_actions;
  if constexpr (kM == 5) {
    const unsigned mask = masks ? masks[s] : argmax_mask5(qs);
    if (mask != 0) return pick_from_mask(mask, rng);
  }
  return greedy_general(m, qs, s, rng);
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
                         const LearnerOptions& options, double epsilon, Rng& caller_rng, Traces& tr,
                         std::uint8_t* masks) {
  constexpr bool kMasks = kM == 5 && !kTraces;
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
  if (!kMasks) masks = nullptr;
  StateId s = start;
  double* q_now = layer(m, q, 0);
  std::uint8_t* masks_now = masks;
  ActionId a = choose<kM>(m, q_now, masks_now, s, epsilon, rng);
  double total = 0.0;
  int k = 0;
  for (; k < max_steps && a >= 0; ++k) {
    const std::size_t sa = static_cast<std::size_t>(s) * num_actions + a;
    const std::size_t pair = static_cast<std::size_t>(q_now - q) + sa;
    double* q_next = k + 1 < m.layers ? q_now + m.layer_size : q_now;
    std::uint8_t* masks_next =
        kMasks && k + 1 < m.layers ? masks_now + m.layer_size / kM : masks_now;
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
      apply_td<kTraces>(q, pair, r + o.goal_reward - q[pair], o, tr);
      if constexpr (kMasks) refresh_mask(masks_now, q_now, s);
      st.reached_goal = true;
      ++k;
      break;
    }
    const ActionId next_a = choose<kM>(m, q_next, masks_next, next, epsilon, rng);
    if (next_a < 0) {  // no action available: the episode ends in next
      apply_td<kTraces>(q, pair, r - q[pair], o, tr);
      if constexpr (kMasks) refresh_mask(masks_now, q_now, s);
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
    if constexpr (kMasks) refresh_mask(masks_now, q_now, s);
    if constexpr (kRule == TdRule::kQLearning) {
      // Watkins: the trace only follows greedy behaviour.
      if (kTraces && q_next[static_cast<std::size_t>(next) * num_actions + next_a] < target) {
        tr.reset();
      }
    }
    s = next;
    a = next_a;
    q_now = q_next;
    masks_now = masks_next;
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
    ArgmaxMasks masks;
    if (m.num_actions == 5 && !(options_.lambda > 0.0))
      masks.fill(result.q.data(), result.q.size() / 5);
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
      EpisodeStats st = run(m, result.q.data(), start, episode_cap, options_, epsilon, rng, traces,
                            masks.mask.data());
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
