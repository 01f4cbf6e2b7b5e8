// The exact finite-horizon dynamic program over the time-expanded Σ: states
// (k, s) for the steps k of the return's horizon, the person penalties of
// step k + 1 in the rewards, backward from V_H = 0. Its Q-table holds Q_k in
// time layer k and Q of the first stationary step in the last layer, so its
// greedy policy attains optimal_expected_return (value_iteration.h), the
// reference the learners are measured against.

#include <algorithm>
#include <limits>

#include "strata/planning/learners.h"
#include "strata/planning/value_iteration.h"

namespace strata {
namespace {

class TimeExpandedDpPlanner final : public Planner {
 public:
  explicit TimeExpandedDpPlanner(const LearnerOptions&) {}

 protected:
  void do_solve(const PlanningProblem& problem, const PlanningBudget&, Rng&,
                PlanResult& result) const override {
    const TransitionSystem& ts = *problem.system;
    const int n = ts.num_states(), na = ts.num_actions();
    const std::size_t layer = static_cast<std::size_t>(n) * na;
    const int layers = result.q_layers, horizon = problem.max_steps;
    const std::vector<std::uint8_t> refused = refused_mask(problem);
    const auto to = ts.successor_states();
    const auto prob = ts.successor_probabilities();
    const auto rew = ts.successor_rewards();
    const StepPenalties* pen = problem.penalties;
    std::vector<double> v_next(n, 0.0), v(n, 0.0), q_k(layer, kUnavailableQ);
    for (int k = horizon - 1; k >= 0; --k) {
      for (StateId s = 0; s < n; ++s) {
        double best = -std::numeric_limits<double>::infinity();
        for (ActionId a : ts.available_actions(s)) {
          double qa = 0.0;
          for (std::int32_t i = ts.begin(s, a), e = ts.end(s, a); i < e; ++i) {
            const bool no = refused[to[i]] != 0;
            const StateId nx = no ? s : to[i];
            double r = no ? problem.blocked_reward : rew[i];
            if (pen) r -= pen->at(k + 1, nx);
            qa += prob[i] * (r + (ts.is_goal(nx) ? 0.0 : v_next[nx]));
          }
          q_k[static_cast<std::size_t>(s) * na + a] = qa;
          best = std::max(best, qa);
        }
        v[s] = ts.is_goal(s) || ts.available_actions(s).empty() ? 0.0 : best;
      }
      if (k <= layers - 1) {
        std::copy(q_k.begin(), q_k.end(),
                  result.q.begin() + static_cast<std::ptrdiff_t>(k * layer));
        // Layers past the horizon are never read; they repeat its last step.
        if (k == horizon - 1) {
          for (int l = k + 1; l < layers; ++l) {
            std::copy(q_k.begin(), q_k.end(),
                      result.q.begin() + static_cast<std::ptrdiff_t>(l * layer));
          }
        }
      }
      std::swap(v, v_next);
      result.value_iterations = horizon - k;
    }
  }

 private:
  std::string_view do_name() const override { return "time-expanded-dp"; }
  PlannerCapabilities do_capabilities() const override {
    return {.learns_from_episodes = false, .uses_time_penalties = true, .exact = true};
  }
};

}  // namespace

std::unique_ptr<Planner> make_time_expanded_dp(const LearnerOptions& options) {
  return std::make_unique<TimeExpandedDpPlanner>(options);
}

}  // namespace strata
