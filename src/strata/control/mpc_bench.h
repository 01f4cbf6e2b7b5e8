#pragma once
/// @file
/// The MPC benchmark behind `strata bench mpc`: random problems from a map
/// and reference paths (robot poses along the paths, persons near them with
/// random velocities), every solver on the same problems, and the knowledge
/// base replay of a mission. The map and the paths are inputs, so the control
/// layer does not depend on the planning or scenario layers; the CLI passes
/// the kitchen and the planning layer's reference trajectories.

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "strata/control/mpc_problem.h"
#include "strata/control/person_prediction.h"
#include "strata/core/rng.h"
#include "strata/knowledge/knowledge_base.h"
#include "strata/knowledge/knowledge_config.h"
#include "strata/world/pedestrian_tracks.h"

namespace strata {

struct MpcBenchSetup {
  const DistanceField* map = nullptr;  ///< borrowed
  RobotParams robot;
  ControlConfig control;
  KnowledgeConfig knowledge;
  /// Reference trajectories sampled every Δt (each at least 2 entries).
  std::vector<std::vector<RobotState>> paths;
  double measurement_noise_m = 0.02;
  double person_radius_m = 0.25;
  int persons = 2;
};

/// N problems: a path and a point on it, the robot near it (position ±0.1 m,
/// heading ±0.15 rad std-dev, clear of obstacles), the next H path samples as
/// reference, persons 0.5–3 m ahead near the path (standing with probability
/// 0.2, else walking at up to 1 m/s in a random direction) with constant-
/// velocity predictions, never overlapping the robot at t_k.
std::vector<MpcProblem> random_mpc_problems(const MpcBenchSetup& setup, int n, Rng& rng);

struct SolverBenchStats {
  std::string name;
  double median_us = 0.0;  ///< of the solve's thread CPU time (robust to a shared machine)
  double p99_us = 0.0;
  double median_wall_us = 0.0;  ///< of the wall-clock time
  double p99_wall_us = 0.0;
  double feasible_rate = 0.0;
  /// Answers the solver reported feasible whose motion, checked independently
  /// at kCheckSubsteps points per Δt over the horizon, brings the robot's disc
  /// into a person's (at the person's true position, not the forecast) or
  /// into a wall (the distance field).
  int violations = 0;
  int self_check_violations = 0;  ///< feasible claims refuted by exact simulation (evaluate)
  int fallback_contacts = 0;      ///< the same check on answers that were the braking fallback
  int rate_violations = 0;        ///< answers outside the input or input-rate bounds
  int first_step_contacts = 0;    ///< sequences: contacts within the executed step only
  double cost_gap_median = 0.0;   ///< (J − J_ipopt)/max(J_ipopt, 1e-6), problems both solved
  double cost_gap_p95 = 0.0;
  double within_1pct_rate = 0.0;
  int both_solved = 0;
  double mean_iterations = 0.0;
  /// Sampling solvers (mppi): rollouts per iteration, the configured update
  /// rounds, and the median over the problems of the solve's thread CPU time
  /// per sample, step and iteration done (0 for the other solvers).
  int samples = 0;
  int iterations = 0;
  double ns_per_sample_step = 0.0;
};

/// Lookup times (thread CPU time, µs) of the k-d tree for two kinds of query: a stored
/// situation seen again with measurement noise (the regime of a knowledge base
/// that is reused: a similar situation exists), and a fresh random situation
/// (often nothing within max_distance, the worst case of an exact search).
///
/// How: the query set is run once, timed as a whole (its mean per query is
/// the *first pass*: the tree's nodes and points are not yet in the caches,
/// as after the data generation evicted them), then kLookupPasses more times in
/// batches of kLookupBatch queries, each batch timed; the figure is the median
/// over the batches of the mean time per query (robust to preemption on a
/// shared machine; a per-query clock read would cost as much as the lookup).
struct KbLookupTimes {
  double revisit_us = 0.0;             ///< median over batches, steady state
  double revisit_first_pass_us = 0.0;  ///< mean over the first (cold) pass
  double revisit_found = 0.0;          ///< share of queries with a neighbour within max_distance
  double novel_us = 0.0;
  double novel_first_pass_us = 0.0;
  double novel_found = 0.0;
};
inline constexpr int kLookupPasses = 3;
inline constexpr int kLookupBatch = 32;

/// A knowledge base of `entries` situations drawn like the bench problems
/// (no inputs: the lookup does not read them), and query keys of both kinds:
/// `revisit` — every (entries/queries)-th stored situation with measurement
/// noise on the robot's and the persons' positions and the heading,
/// `novel` — fresh random problems.
struct KbLookupFixture {
  std::unique_ptr<KnowledgeBase> kb;
  std::vector<SituationKey> revisit;
  std::vector<SituationKey> novel;
};
KbLookupFixture make_kb_lookup_fixture(const MpcBenchSetup& setup, int entries, int queries,
                                       Rng& rng);

struct KbBenchStats {
  KbLookupTimes lookup_1000;
  KbLookupTimes lookup_10000;
  KbLookupTimes lookup_100000;
  int mission_problems = 0;
  double hit_rate = 0.0;
  double warm_rate = 0.0;
  double iterations_kb = 0.0;     ///< mean native iterations with the KB (hit = 0), 2nd pass
  double iterations_shift = 0.0;  ///< same problems, shifted previous solution only
  double feasible_rate_kb = 0.0;
  double cost_kb = 0.0;     ///< mean J with the KB
  double cost_shift = 0.0;  ///< mean J with the shift
};

struct MpcBenchReport {
  int problems = 0;
  std::vector<SolverBenchStats> solvers;
  KbBenchStats kb;
  double native_over_ipopt_median = 0.0;  ///< median time ratio
  /// Closed-loop sequences (a mission's ticks): "native", "ipopt_warm"
  /// (from its shifted previous answer and multipliers; the cost reference),
  /// "ipopt_cold" (from the reference feed-forward).
  int sequence_problems = 0;
  std::vector<SolverBenchStats> sequence;
  double native_over_ipopt_warm_median = 0.0;  ///< native / warm IPOPT, median thread CPU time
  double native_over_ipopt_cold_sequence_median = 0.0;
};

/// Sub-steps per Δt of the independent contact check.
inline constexpr int kCheckSubsteps = 10;

/// The independent check: does the motion of `states` (the automaton's
/// straight steps, sampled at kCheckSubsteps points each, over the first
/// `steps` steps) bring the robot's disc into a person's disc at
/// truth(i, t) (person i, t seconds after t_k; radii[i]) or into a wall (the
/// problem's distance field)? Uses neither the forecasts nor the margins.
bool independent_contact(const MpcProblem& p, std::span<const RobotState> states, int steps,
                         const std::function<Vec2(int, double)>& truth,
                         std::span<const double> radii);

/// Runs `solvers` (registry names; "ipopt" is added as the reference if
/// missing) on `problems` random problems and the knowledge-base replay. If
/// `experience` is given, the replay uses it (with whatever it holds, e.g.
/// loaded from the experience store) and leaves what it learned in it.
MpcBenchReport run_mpc_bench(const MpcBenchSetup& setup, int problems, std::uint64_t seed,
                             std::span<const std::string> solvers,
                             KnowledgeBase* experience = nullptr);

/// Crowd problems from recorded pedestrians (`strata bench mpc --persons`):
/// the robot at a random spot of a recorded scene with a random heading, its
/// reference straight ahead at full speed, and `persons` persons of the
/// recording around it, each forecast by PersonForecaster from its last
/// `observed_frames` frames and entered as one disc per hypothesis of weight
/// ≥ hypothesis_min_weight. A scene has at most some 20 persons at once; more
/// are taken from other moments of the same scene (every `overlay_stride`
/// frames on), overlaid on the same place, as a denser crowd of the same
/// flows. No map: the scenes are open plazas. Never a disc overlapping the
/// robot at t_k (the robot's spot is drawn again).
struct CrowdBenchSetup {
  RobotParams robot;
  ControlConfig control;
  std::vector<const PedestrianTracks*> scenes;  ///< borrowed
  ForecastConfig forecast;
  /// The MPC constrains the hypotheses of at least this weight: a walker's
  /// constant-velocity and along-way ones (together 60 % of its probability);
  /// the veer, slow-down and stop ones are left to the braking check.
  double hypothesis_min_weight = 0.15;
  double person_radius_m = 0.25;
  int observed_frames = 8;
  int overlay_stride = 97;  ///< frames between overlaid moments (39 s at 0.4 s)
};

std::vector<MpcProblem> crowd_mpc_problems(const CrowdBenchSetup& setup, int persons, int n,
                                           Rng& rng);

struct CrowdBenchStats {
  int persons = 0;
  int problems = 0;
  double discs_mean = 0.0;       ///< discs (hypotheses) per problem before the spatial query
  double discs_kept_mean = 0.0;  ///< after keep_reachable_discs
  /// Thread CPU time of keep_reachable_discs + the native solve, µs.
  double median_us = 0.0;
  double p99_us = 0.0;
  double median_wall_us = 0.0;  ///< wall clock of the same
  double p99_wall_us = 0.0;
  /// The native solve of the same problems with every disc, for comparison.
  double median_all_discs_us = 0.0;
  double p99_all_discs_us = 0.0;
  double feasible_rate = 0.0;
  int mismatches = 0;  ///< problems whose solution differs (> 1e-6 in J) with and without the query
};

/// The native solver on `problems` crowd problems of `persons` persons.
CrowdBenchStats run_crowd_bench(const CrowdBenchSetup& setup, int persons, int problems,
                                std::uint64_t seed);

/// k-d tree lookup times (µs) in a base of `entries` situations drawn like
/// the bench problems, over `queries` queries of each kind (see KbLookupTimes).
KbLookupTimes measure_kb_lookup_us(const MpcBenchSetup& setup, int entries, int queries, Rng& rng);

}  // namespace strata
