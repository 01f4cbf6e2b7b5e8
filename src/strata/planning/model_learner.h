#pragma once
/// @file
/// The shared part of the model-based learners (Dyna-Q, prioritized
/// sweeping): ε-greedy Q-learning episodes with the episode semantics of
/// planner.h, a learned model of every (time layer, state, action) pair
/// tried so far (its last observed successor and reward), and a hook that
/// spends `planning_steps` simulated updates of that model after every real
/// step. The hook is what the two learners differ in.

#include <cstdint>
#include <memory>
#include <vector>

#include "strata/planning/planner.h"

namespace strata {

/// What the model knows of one pair of the layered Q-table.
struct ModelEntry {
  StateId next = kNoState;  ///< kNoState: not tried yet
  double reward = 0.0;
  bool terminal = false;  ///< the successor ends the episode (a goal, or no action there)
};

/// The model and the one-step backup both learners apply to it.
class LearnedModel {
 public:
  LearnedModel(const TransitionSystem& ts, int layers, double alpha, double gamma);
  int num_states() const { return num_states_; }
  int num_actions() const { return num_actions_; }
  int layers() const { return layers_; }
  std::size_t layer_size() const { return layer_size_; }
  /// Index of (k's layer, s, a) in the layered Q-table.
  std::size_t pair(int k, StateId s, ActionId a) const;
  int layer_of_pair(std::size_t pair) const { return static_cast<int>(pair / layer_size_); }
  StateId state_of_pair(std::size_t pair) const {
    return static_cast<StateId>((pair % layer_size_) / num_actions_);
  }
  /// The layer after `layer` (the last one is stationary).
  int next_layer(int layer) const { return layer + 1 < layers_ ? layer + 1 : layer; }
  const ModelEntry& entry(std::size_t pair) const { return entries_[pair]; }
  /// Records an observation; returns true if the pair was new.
  bool observe(std::size_t pair, StateId next, double reward, bool terminal);
  /// The pairs observed so far, in the order they were first observed.
  const std::vector<std::size_t>& observed() const { return observed_; }
  /// max_b Q(layer, s, b) over the available actions (0 when none).
  double max_q(const std::vector<double>& q, int layer, StateId s) const;
  /// The backup's TD error at a modelled pair: target − Q(pair).
  double td_error(const std::vector<double>& q, std::size_t pair) const;
  /// Q(pair) += α·td_error; returns the error.
  double backup(std::vector<double>& q, std::size_t pair) const;

 private:
  const TransitionSystem* ts_;
  int num_states_, num_actions_, layers_;
  std::size_t layer_size_;
  double alpha_, gamma_;
  std::vector<ModelEntry> entries_;
  std::vector<std::size_t> observed_;
};

/// The planning part of one solve (it may keep state, e.g. a priority queue).
class ModelPlanning {
 public:
  virtual ~ModelPlanning() = default;
  /// Called after the real step that updated `pair` (its model entry is set):
  /// spends up to `steps` model updates on q.
  virtual void after_step(const LearnedModel& model, std::vector<double>& q, std::size_t pair,
                          int steps, Rng& rng) = 0;
  /// Whether the real step's pair is backed up before after_step (Dyna-Q);
  /// prioritized sweeping leaves it to its queue.
  virtual bool backs_up_real_step() const { return true; }
};

/// A learner that learns from real steps and spends planning updates on its
/// model after each.
class ModelBasedPlanner : public Planner {
 public:
  explicit ModelBasedPlanner(const LearnerOptions& options) : options_(options) {}

 protected:
  void do_solve(const PlanningProblem& problem, const PlanningBudget& budget, Rng& rng,
                PlanResult& result) const final;
  /// The planning state of one solve.
  virtual std::unique_ptr<ModelPlanning> start(const LearnedModel& model) const = 0;
  const LearnerOptions& options() const { return options_; }

 private:
  PlannerCapabilities do_capabilities() const override {
    return {.learns_from_episodes = true, .uses_time_penalties = true, .exact = false};
  }
  LearnerOptions options_;
};

}  // namespace strata
