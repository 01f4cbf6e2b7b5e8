// Dyna-Q (Sutton 1990; Sutton & Barto 2018, §8.2): Q-learning from real
// steps, and after each real step `planning_steps` one-step backups of pairs
// drawn uniformly from those the model has seen.

#include "strata/core/rng.h"
#include "strata/planning/learners.h"
#include "strata/planning/model_learner.h"

namespace strata {
namespace {

class DynaPlanning final : public ModelPlanning {
 public:
  void after_step(const LearnedModel& model, std::vector<double>& q, std::size_t, int steps,
                  Rng& rng) override {
    const std::vector<std::size_t>& seen = model.observed();
    for (int i = 0; i < steps; ++i) model.backup(q, seen[rng.uniform_index(seen.size())]);
  }
};

class DynaQPlanner final : public ModelBasedPlanner {
 public:
  using ModelBasedPlanner::ModelBasedPlanner;

 protected:
  std::unique_ptr<ModelPlanning> start(const LearnedModel&) const override {
    return std::make_unique<DynaPlanning>();
  }

 private:
  std::string_view do_name() const override { return "dyna-q"; }
};

}  // namespace

std::unique_ptr<Planner> make_dyna_q(const LearnerOptions& options) {
  return std::make_unique<DynaQPlanner>(options);
}

}  // namespace strata
