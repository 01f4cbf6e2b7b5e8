#include "strata/planning/model_learner.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "strata/core/rng.h"
#include "strata/planning/value_iteration.h"

namespace strata {

LearnedModel::LearnedModel(const TransitionSystem& ts, int layers, double alpha, double gamma)
    : ts_(&ts),
      num_states_(ts.num_states()),
      num_actions_(ts.num_actions()),
      layers_(layers),
      layer_size_(static_cast<std::size_t>(ts.num_states()) * ts.num_actions()),
      alpha_(alpha),
      gamma_(gamma),
      entries_(layer_size_ * static_cast<std::size_t>(layers)) {}

std::size_t LearnedModel::pair(int k, StateId s, ActionId a) const {
  const int l = k < layers_ - 1 ? k : layers_ - 1;
  return static_cast<std::size_t>(l) * layer_size_ + static_cast<std::size_t>(s) * num_actions_ +
         static_cast<std::size_t>(a);
}

bool LearnedModel::observe(std::size_t pair, StateId next, double reward, bool terminal) {
  ModelEntry& e = entries_[pair];
  const bool fresh = e.next == kNoState;
  e = {next, reward, terminal};
  if (fresh) observed_.push_back(pair);
  return fresh;
}

double LearnedModel::max_q(const std::vector<double>& q, int layer, StateId s) const {
  const auto avail = ts_->available_actions(s);
  if (avail.empty()) return 0.0;
  const double* qs = q.data() + static_cast<std::size_t>(layer) * layer_size_ +
                     static_cast<std::size_t>(s) * num_actions_;
  double best = qs[avail[0]];
  for (ActionId a : avail) best = std::max(best, qs[a]);
  return best;
}

double LearnedModel::td_error(const std::vector<double>& q, std::size_t pair) const {
  const ModelEntry& e = entries_[pair];
  const double target =
      e.terminal ? e.reward : e.reward + gamma_ * max_q(q, next_layer(layer_of_pair(pair)), e.next);
  return target - q[pair];
}

double LearnedModel::backup(std::vector<double>& q, std::size_t pair) const {
  const double d = td_error(q, pair);
  q[pair] += alpha_ * d;
  return d;
}

namespace {

// ε-greedy over the available actions of s in layer l, ties at random.
ActionId choose(const TransitionSystem& ts, const std::vector<double>& q, std::size_t row,
                StateId s, double epsilon, Rng& rng) {
  const auto avail = ts.available_actions(s);
  if (avail.empty()) return -1;
  if (epsilon > 0.0 && rng.uniform01() < epsilon) {
    return avail[rng.uniform_index(avail.size())];
  }
  const double* qs = q.data() + row;
  double best = qs[avail[0]];
  for (ActionId a : avail) best = std::max(best, qs[a]);
  int ties = 0;
  for (ActionId a : avail) ties += qs[a] == best;
  std::size_t pick = ties > 1 ? rng.uniform_index(static_cast<std::size_t>(ties)) : 0;
  for (ActionId a : avail) {
    if (qs[a] == best && pick-- == 0) return a;
  }
  return avail[0];
}

}  // namespace

void ModelBasedPlanner::do_solve(const PlanningProblem& problem, const PlanningBudget& budget,
                                 Rng& rng, PlanResult& result) const {
  const TransitionSystem& ts = *problem.system;
  const std::vector<std::uint8_t> refused = refused_mask(problem);
  LearnedModel model(ts, result.q_layers, options_.alpha, options_.gamma);
  const std::unique_ptr<ModelPlanning> planning = start(model);
  const StateId start_state = problem.start_state();
  const int cap = problem.episode_max_steps > 0 ? problem.episode_max_steps : problem.max_steps;
  const StepPenalties* pen = problem.penalties;
  const auto t0 = std::chrono::steady_clock::now();
  double epsilon = options_.epsilon;
  for (int e = 0; e < budget.max_episodes; ++e) {
    if (e > 0 && std::isfinite(budget.max_wall_time_s) &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >=
            budget.max_wall_time_s) {
      break;
    }
    EpisodeStats st;
    st.epsilon = epsilon;
    StateId s = start_state;
    int k = 0;
    if (ts.is_goal(s)) st.reached_goal = true;
    for (; k < cap && !st.reached_goal; ++k) {
      const std::size_t row = model.pair(k, s, 0);
      const ActionId a = choose(ts, result.q, row, s, epsilon, rng);
      if (a < 0) break;
      // One step of Σ as planner.h defines it.
      const auto entries = ts.packed_successors();
      std::int32_t i = ts.begin(s, a);
      const std::int32_t end = ts.end(s, a);
      if (end - i > 1) {
        const double u = rng.uniform01();
        while (i + 1 < end && entries[i].cumulative <= u) ++i;
      }
      StateId next = entries[i].to;
      double r = entries[i].reward;
      if (refused[next]) {
        next = s;
        r = problem.blocked_reward;
      }
      if (pen) r -= pen->at(k + 1, next);
      st.total_reward += r;
      const bool goal = ts.is_goal(next);
      const bool terminal = goal || ts.available_actions(next).empty();
      const std::size_t p = row + static_cast<std::size_t>(a);
      model.observe(p, next, goal ? r + options_.goal_reward : r, terminal);
      if (planning->backs_up_real_step()) model.backup(result.q, p);
      ++result.updates;
      planning->after_step(model, result.q, p, options_.planning_steps, rng);
      s = next;
      if (goal) st.reached_goal = true;
      if (terminal) {
        ++k;
        break;
      }
    }
    st.steps = k;
    if (budget.track_greedy_return) st.greedy_return = evaluate_greedy_return(problem, result.q);
    result.episodes.push_back(st);
    epsilon = std::max(epsilon * options_.epsilon_decay, options_.epsilon_min);
  }
}

}  // namespace strata
