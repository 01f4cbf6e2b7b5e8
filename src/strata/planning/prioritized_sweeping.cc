// Prioritized sweeping (Moore & Atkeson 1993; Sutton & Barto 2018, §8.4):
// after each real step the pair's TD error is its priority; up to
// `planning_steps` backups then go to the pairs of largest priority, and a
// backup queues the model's predecessors of the pair's state with their own
// TD errors, so value changes spread backwards from where they happened.

#include <cmath>
#include <queue>
#include <utility>

#include "strata/planning/learners.h"
#include "strata/planning/model_learner.h"

namespace strata {
namespace {

// Smaller TD errors are not queued: backups below it change no greedy
// choice of a table whose rewards are whole steps.
constexpr double kPriorityThreshold = 1e-6;

class Sweeping final : public ModelPlanning {
 public:
  explicit Sweeping(const LearnedModel& model)
      : predecessors_(static_cast<std::size_t>(model.layers()) * model.num_states()),
        queued_(static_cast<std::size_t>(model.layers()) * model.layer_size(), 0.0) {}

  bool backs_up_real_step() const override { return false; }

  void after_step(const LearnedModel& model, std::vector<double>& q, std::size_t pair, int steps,
                  Rng&) override {
    const ModelEntry& e = model.entry(pair);
    // Predecessors by (layer, state) of the successor: the pairs whose
    // backup reads that state's values.
    if (!e.terminal) {
      const std::size_t key =
          static_cast<std::size_t>(model.next_layer(model.layer_of_pair(pair))) *
              model.num_states() +
          static_cast<std::size_t>(e.next);
      std::vector<std::size_t>& pre = predecessors_[key];
      bool known = false;
      for (std::size_t p : pre) known = known || p == pair;
      if (!known) pre.push_back(pair);
    }
    push(pair, std::abs(model.td_error(q, pair)));
    for (int i = 0; i < steps && !queue_.empty(); ++i) {
      const auto [priority, p] = queue_.top();
      queue_.pop();
      if (priority != queued_[p]) continue;  // superseded by a later push
      queued_[p] = 0.0;
      model.backup(q, p);
      const std::size_t key =
          static_cast<std::size_t>(model.layer_of_pair(p)) * model.num_states() +
          static_cast<std::size_t>(model.state_of_pair(p));
      for (std::size_t pre : predecessors_[key]) {
        const ModelEntry& pe = model.entry(pre);
        // A stochastic pair's model holds its last outcome only.
        if (pe.terminal || pe.next != model.state_of_pair(p)) continue;
        push(pre, std::abs(model.td_error(q, pre)));
      }
    }
  }

 private:
  void push(std::size_t pair, double priority) {
    if (priority <= kPriorityThreshold || priority <= queued_[pair]) return;
    queued_[pair] = priority;
    queue_.emplace(priority, pair);
  }

  std::vector<std::vector<std::size_t>> predecessors_;
  std::vector<double> queued_;  // the priority a pair is queued with, 0 if none
  // Ties by pair index: deterministic.
  std::priority_queue<std::pair<double, std::size_t>> queue_;
};

class PrioritizedSweepingPlanner final : public ModelBasedPlanner {
 public:
  using ModelBasedPlanner::ModelBasedPlanner;

 protected:
  std::unique_ptr<ModelPlanning> start(const LearnedModel& model) const override {
    return std::make_unique<Sweeping>(model);
  }

 private:
  std::string_view do_name() const override { return "prioritized-sweeping"; }
};

}  // namespace

std::unique_ptr<Planner> make_prioritized_sweeping(const LearnerOptions& options) {
  return std::make_unique<PrioritizedSweepingPlanner>(options);
}

}  // namespace strata
