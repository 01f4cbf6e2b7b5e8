#pragma once
/// @file
/// Exact solutions and evaluations on Σ with the episode semantics of
/// planner.h: value iteration (the optimal reference and the paper's static
/// initialisation of Q), the finite-horizon optimum over the time-expanded Σ
/// (states (s, k) with the person penalties of step k), and the expected
/// return of a greedy policy.

#include <span>
#include <vector>

#include "strata/planning/planner.h"

namespace strata {

struct ValueIterationResult {
  std::vector<double> values;  ///< V*(s); 0 in goal states
  std::vector<double> q;       ///< Q*(s, a), s-major; kUnavailableQ where a is not available
  int iterations = 0;
  bool converged = false;  ///< max change fell below the tolerance
};

/// Gauss–Seidel value iteration of the stationary problem (person penalties
/// ignored): V(s) = max_a Σ p·(r + γ·V(s')), V = 0 in goals; blocked and
/// forbidden successors are replaced by (s, blocked_reward); a state without
/// actions has V = 0 (the episode ends there). On a deterministic Σ whose
/// moves all have the same negative reward and whose hits and refusals earn
/// no more (the lattice), the sweeps start from the breadth-first shortest
/// paths, which are then the exact solution, and one sweep confirms them.
/// Precondition: valid problem.
ValueIterationResult value_iteration(const PlanningProblem& problem, double gamma,
                                     double tolerance = 1e-10, int max_iterations = 100000);

/// value_iteration with the sweeps started from V = 0 always: the reference
/// the shortest-path start is tested against.
ValueIterationResult value_iteration_by_sweeps(const PlanningProblem& problem, double gamma,
                                               double tolerance = 1e-10,
                                               int max_iterations = 100000);

/// The fixed point of the ε-greedy policy on the stationary problem (person
/// penalties ignored): Q(s,a) = Σ p·(r + γ·V(s')), V(s) = (1−ε)·max_b Q(s,b)
/// + ε·mean_b Q(s,b) over the available actions, V = 0 in goals, iterated
/// from Q* until the largest change is below `tolerance`. This is the table
/// SARSA and expected SARSA with a constant ε hold in expectation, so learning
/// from it does not move the values of the states it visits.
/// Precondition: valid problem.
ValueIterationResult soft_value_iteration(const PlanningProblem& problem, double gamma,
                                          double epsilon, double tolerance = 1e-9,
                                          int max_iterations = 100000);

/// The optimum of the problem as an episode sees it: the largest expected
/// undiscounted return within max_steps steps over all (time-dependent)
/// policies, penalties included, by backward induction over (s, k), step k
/// over the states within k steps of the start only (no other state can be
/// there then). Without penalties on a deterministic unit-cost Σ (see
/// value_iteration) it is the shortest path's return when a goal lies within
/// max_steps: every step earns at most the step reward, so no policy does
/// better than reaching a goal in the fewest steps.
double optimal_expected_return(const PlanningProblem& problem);

/// optimal_expected_return by backward induction over every (s, k): the
/// reference its shortcuts are tested against.
double optimal_expected_return_by_induction(const PlanningProblem& problem);

/// Expected undiscounted return within max_steps of the greedy policy of `q`
/// (argmax over available actions, ties split evenly as the learners break
/// them at random), penalties included.
double greedy_expected_return(const PlanningProblem& problem, std::span<const double> q);

/// The greedy policy of `q` from the start, following each action's most
/// likely successor, until a goal or max_steps. `path` gets plan.size() + 1 states.
/// Returns true if it ends in a goal.
/// `total_reward` (optional) gets the return along the path over max_steps,
/// penalties included. Once the walk is in the stationary time layer it is
/// deterministic, so a state seen again there means it loops for ever: plan
/// and path then stop at that state (`cycles`, optional, is set), and the
/// return still counts every step up to max_steps.
bool greedy_path(const PlanningProblem& problem, std::span<const double> q,
                 std::vector<ActionId>* plan, std::vector<StateId>* path,
                 double* total_reward = nullptr, bool* cycles = nullptr);

/// The return along greedy_path (cut after max_steps if it loops).
double greedy_path_return(const PlanningProblem& problem, std::span<const double> q);

/// problem.greedy_evaluator(q) if set, else greedy_expected_return.
double evaluate_greedy_return(const PlanningProblem& problem, std::span<const double> q);

/// The greedy action of s under q, or -1 if none is available.
ActionId greedy_action(const TransitionSystem& system, std::span<const double> q, StateId s);

/// Merged mask of forbidden and blocked states (1 = refused), |S| entries.
std::vector<std::uint8_t> refused_mask(const PlanningProblem& problem);

}  // namespace strata
