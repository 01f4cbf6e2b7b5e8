#pragma once
/// @file
/// When has a learner converged, and its learning curve as CSV (SPEC §1.2,
/// the paper's Fig. 4).
///
/// Definition: let g_e be the expected return of the greedy policy after
/// episode e (g_0 before the first episode), g_N the final one, and m_e the
/// mean of g over the last `window` episodes up to e (fewer at the start,
/// g_0 included). The convergence episode is the smallest e in [0, N] such
/// that |m_j − g_N| ≤ tolerance·max(|g_N|, 1) for every j ≥ e; it counts only
/// if the learner kept that for at least `window` episodes (N − e ≥ window, or
/// e = 0: the initial policy is already as good as the final one); otherwise
/// the learner has not converged within its budget (−1). It is reported,
/// never assumed.

#include <iosfwd>
#include <span>

#include "strata/planning/planner.h"

namespace strata {

/// `initial_greedy_return` is g_0; episodes hold g_1..g_N (NaN entries make
/// the answer −1).
int convergence_episode(double initial_greedy_return, std::span<const EpisodeStats> episodes,
                        int window, double tolerance);

/// Convergence against the optimum (issue 12): the first episode e (g_0 the
/// initial policy, g_e after episode e) such that g_e .. g_{e+window−1} all
/// lie within tolerance·max(|optimal|, 1) of `optimal`; −1 if no such run of
/// `window` episodes exists within the budget.
int episodes_to_optimum(double initial_greedy_return, std::span<const EpisodeStats> episodes,
                        double optimal, int window, double tolerance);

/// The paper's Fig. 4 measure: the first run r (1-based, r ≥ window) at which
/// the mean exploring return of runs r−window+1 .. r is at least `factor`
/// times the optimal return (returns are negative: within factor·|optimal|);
/// −1 if none.
int explore_converge_episode(std::span<const EpisodeStats> episodes, double optimal, int window,
                             double factor);

/// CSV with header `episode,return,steps,reached_goal,epsilon,greedy_return`,
/// one row per episode (1-based).
void write_learning_curve_csv(std::ostream& out, std::span<const EpisodeStats> episodes);

}  // namespace strata
