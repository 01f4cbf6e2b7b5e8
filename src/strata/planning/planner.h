#pragma once
/// @file
/// The planning layer's learner contract (SPEC §1.2, STYLE "Planner"): one
/// `Planner` interface, a sorted registry by name, and the value types that
/// go in (problem, budget) and come out (PlanResult with status, plan,
/// Q-table and per-episode statistics).
///
/// Episode semantics shared by every planner: an episode starts in the
/// problem's start state at step 0 and takes one action per step; entering a
/// goal state ends it; entering a forbidden or blocked state is refused (the
/// state stays, reward `blocked_reward`); the reward of entering s' at step
/// k+1 is the transition's reward minus the time-indexed penalty
/// `penalties.at(k + 1, s')` (persons, SPEC §1.2); an episode is cut after
/// `max_steps` steps. A return is the undiscounted total reward of an episode;
/// γ only enters the learners' updates.

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "strata/planning/transition_system.h"

namespace strata {

class Rng;

/// Q value of an action that is not available in a state.
inline constexpr double kUnavailableQ = -std::numeric_limits<double>::infinity();

/// Time-indexed costs on states: `at(k, s)` is subtracted from the reward of
/// entering s at step k. Steps at or beyond `steps()` cost nothing.
class StepPenalties {
 public:
  StepPenalties() = default;
  StepPenalties(int steps, int num_states);
  int steps() const { return steps_; }
  int num_states() const { return num_states_; }
  double at(int k, StateId s) const {
    return k < steps_ ? values_[static_cast<std::size_t>(k) * num_states_ + s] : 0.0;
  }
  void add(int k, StateId s, double cost) {
    values_[static_cast<std::size_t>(k) * num_states_ + s] += cost;
  }
  /// Row k (num_states entries).
  const float* row(int k) const {
    return values_.data() + static_cast<std::size_t>(k) * num_states_;
  }
  bool empty() const { return steps_ == 0; }

 private:
  int steps_ = 0;
  int num_states_ = 0;
  std::vector<float> values_;
};

/// Q-tables are time-layered when a problem has person penalties, so that
/// the policy can depend on when a state is reached (the time-expanded Σ):
/// P + 1 layers of |S|·|A| entries for a penalty table of P steps, layer
/// min(k, P) used at step k (the last layer is stationary). Without penalties
/// there is one layer.
int q_layers(const StepPenalties* penalties);
struct PlanningProblem;
/// q_layers(problem.penalties), capped by problem.max_q_layers.
int q_layers(const PlanningProblem& problem);
inline std::size_t q_layer_offset(int k, int layers, int num_states, int num_actions) {
  const int layer = k < layers - 1 ? k : layers - 1;
  return static_cast<std::size_t>(layer) * num_states * num_actions;
}

/// What to plan: Σ (borrowed; it must outlive the solve), start, the extra
/// blocked states reported by the control layer, person penalties and the
/// initial Q-table.
struct PlanningProblem {
  const TransitionSystem* system = nullptr;
  StateId start = kNoState;                  ///< kNoState: the system's start
  std::vector<StateId> blocked{};            ///< treated like forbidden states
  const StepPenalties* penalties = nullptr;  ///< optional, borrowed
  double blocked_reward = -10.0;             ///< reward of a refused move
  int max_steps = 1000;                      ///< per episode, and horizon of reported returns
  /// Q-table to start learning from, s-major: |S|·|A| entries (copied into
  /// every time layer) or q_layers·|S|·|A|; empty = all zero.
  std::vector<double> initial_q{};
  /// The return of the greedy policy of a Q-table, used for the per-episode
  /// curve and the convergence episode. Empty: its expected return over Σ's
  /// outcomes (greedy_expected_return in value_iteration.h).
  std::function<double(std::span<const double> q)> greedy_evaluator{};
  /// Step cap of a learning episode when positive (else max_steps): learning
  /// from an uninformed Q needs long first episodes to reach the goal at all
  /// (the paper's first runs return about −800), while reported returns keep
  /// the max_steps horizon.
  int episode_max_steps = 0;
  /// Caps the time layers of Q when positive: 1 gives one stationary Q-table
  /// (the paper's), learned with the time-indexed penalties in the rewards.
  int max_q_layers = 0;

  StateId start_state() const { return start == kNoState && system ? system->start() : start; }
};

/// How much work a solve may do.
struct PlanningBudget {
  int max_episodes = 300;
  double max_wall_time_s = std::numeric_limits<double>::infinity();
  /// Convergence: see convergence_episode() in convergence.h.
  int convergence_window = 10;
  double convergence_tolerance = 0.02;
  /// Evaluate the greedy policy's return after every episode (needed for the
  /// convergence episode; the updates/s benchmark turns it off).
  bool track_greedy_return = true;
  /// Compute PlanResult::greedy_return at the end (a forward pass over Σ;
  /// replanning and benchmarks skip it).
  bool evaluate_final_return = true;
  /// Learners: if the learned greedy policy's expected return is below the
  /// initial table's (learning from a good initialisation can make it worse
  /// within a short budget, e.g. a time-layered Q that persons' penalties
  /// drive into exploring), return the initial table instead and say so in
  /// PlanResult::kept_initial. The learning curve is reported either way.
  bool keep_better_initial = true;
};

/// Learner parameters; every learner reads the ones it uses.
struct LearnerOptions {
  double alpha = 0.5;          ///< learning rate
  double gamma = 0.99;         ///< discount, 0 < γ ≤ 1
  double epsilon = 0.1;        ///< exploration probability of ε-greedy
  double epsilon_decay = 1.0;  ///< ε ← max(ε·decay, epsilon_min) after every episode
  double epsilon_min = 0.0;
  /// Eligibility-trace decay λ of the TD learners (0: one-step updates, the
  /// paper's SARSA; > 0: SARSA(λ) with replacing traces, Watkins' Q(λ)).
  double lambda = 0.0;
  /// Model backups per real step of the model-based learners (Dyna-Q, prioritized sweeping).
  int planning_steps = 50;
  /// Added to the learners' update target on entering a goal (shaping inside
  /// the learner; episode returns keep the problem's rewards). 0: the paper's.
  double goal_reward = 0.0;
  double vi_tolerance = 1e-10;  ///< value iteration stops below this max change
  int vi_max_iterations = 100000;
};

struct PlanningConfig;
/// The learner settings of a scenario's `planning:` block.
LearnerOptions learner_options(const PlanningConfig& config);

struct EpisodeStats {
  double total_reward = 0.0;  ///< the return of the (exploring) episode
  int steps = 0;
  bool reached_goal = false;
  double epsilon = 0.0;  ///< ε used in this episode
  /// Expected return of the greedy policy after this episode (NaN when not tracked).
  double greedy_return = std::numeric_limits<double>::quiet_NaN();
};

enum class PlanStatus { kOk, kNoPlan, kInvalidProblem };
const char* to_string(PlanStatus s);

struct PlanResult {
  PlanStatus status = PlanStatus::kInvalidProblem;
  std::string message;         ///< the reason when not ok
  std::vector<ActionId> plan;  ///< greedy actions from the start
  std::vector<StateId> path;   ///< states visited (most likely successors), plan.size()+1
  std::vector<double> q;       ///< q_layers·|S|·|A|, layer-major, then s-major
  int q_layers = 1;
  std::vector<EpisodeStats> episodes;
  int convergence_episode = -1;  ///< 1-based; -1 = not converged within the budget
  /// Expected return of the final greedy policy (see PlanningProblem::greedy_evaluator).
  double greedy_return = std::numeric_limits<double>::quiet_NaN();
  /// The same for the initial Q (before learning).
  double initial_greedy_return = std::numeric_limits<double>::quiet_NaN();
  /// The return along `path` (the plan's most likely outcome).
  double plan_return = std::numeric_limits<double>::quiet_NaN();
  /// The greedy walk loops for ever; plan and path stop where it repeats
  /// (greedy_path in value_iteration.h).
  bool plan_cycles = false;
  /// The learned table was worse than the initial one, which q holds instead
  /// (PlanningBudget::keep_better_initial).
  bool kept_initial = false;
  std::int64_t updates = 0;  ///< Q updates (steps) done
  int value_iterations = 0;  ///< sweeps, for value iteration
  double wall_time_s = 0.0;

  bool ok() const { return status == PlanStatus::kOk; }
};

/// What a planner can do, as data.
struct PlannerCapabilities {
  bool learns_from_episodes = true;  ///< false: computes the answer directly
  bool uses_time_penalties = true;   ///< false: plans for the static problem
  bool exact = false;                ///< returns the optimum of its problem
};

/// A planning algorithm. solve() checks the problem, times the call, computes
/// the greedy plan and the convergence episode; the hook does the learning.
class Planner {
 public:
  virtual ~Planner() = default;
  std::string_view name() const { return do_name(); }
  PlannerCapabilities capabilities() const { return do_capabilities(); }
  /// Never throws on a bad problem: returns kInvalidProblem with the reason.
  PlanResult solve(const PlanningProblem& problem, const PlanningBudget& budget, Rng& rng) const;
  /// Continues from `q` (sizes as initial_q): for replanning.
  PlanResult solve_from(const PlanningProblem& problem, std::vector<double> q,
                        const PlanningBudget& budget, Rng& rng) const;

 protected:
  /// The learning work: fills q (sized and initialised already) and episodes.
  virtual void do_solve(const PlanningProblem& problem, const PlanningBudget& budget, Rng& rng,
                        PlanResult& result) const = 0;

 private:
  virtual std::string_view do_name() const = 0;
  virtual PlannerCapabilities do_capabilities() const = 0;
};

using PlannerFactory = std::function<std::unique_ptr<Planner>(const LearnerOptions&)>;

struct PlannerInfo {
  std::string name;
  std::string description;
  PlannerFactory factory;
};

/// All planners, sorted by name.
const std::vector<PlannerInfo>& planner_registry();
std::vector<std::string> planner_names();
/// Throws InputError (field "learner") for an unknown name.
std::unique_ptr<Planner> make_planner(std::string_view name, const LearnerOptions& options = {});

}  // namespace strata
