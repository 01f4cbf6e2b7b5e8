#pragma once
// The JSON of `strata campaign` and `strata campaign-merge`: one block per
// scenario with its per-seed rows and the metrics over them, then the totals
// over all scenarios (also kept at the top level, the first round's keys).
// Every aggregate is computed from the per-seed rows in seed order, so that
// shards merge into exactly the JSON of the unsharded campaign; only the
// wall times (measured, not computed) differ from run to run.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "strata/core/rng.h"
#include "strata/executive/mission.h"

namespace strata {

/// The per-seed row of one mission.
nlohmann::json mission_row(std::uint64_t seed, const MissionSummary& s);

/// One scenario's part of a campaign.
struct ScenarioBlock {
  std::string name;
  std::string file;
  std::string person_model;  ///< the --person-model override, or the file's models ("+" joined)
  std::uint64_t scenario_seed = 0;
  nlohmann::json rows = nlohmann::json::array();  ///< mission_row()s in seed order
  double wall_time_s = 0.0;                       ///< the missions' summed wall time
  /// With a writable experience store: learning_block(); null otherwise.
  nlohmann::json learning = nullptr;
};

struct CampaignMeta {
  int seeds = 0;  ///< seeds per scenario of the whole campaign
  std::uint64_t first_seed = 1;
  std::optional<std::pair<int, int>> shard{};  ///< (I, N), 1 ≤ I ≤ N, when a shard
};

/// The metrics over `rows` (mission_row()s): rates, sums, the mean
/// time_to_complete_s over missions that did every delivery, the smallest
/// and 5th-percentile clearance.
nlohmann::json aggregate_rows(const nlohmann::json& rows);

/// A scenario's `learning` block: the missions of the sequence run against
/// the store (`rows`, seed order) and the same seeds each run once more on an
/// empty store (`fresh`, the same seeds in the same order).
/// - The paired measure over all of them: `paired_time_diff_s`, the mean of
///   (sim_time_s with the store − fresh) per seed (negative: the store made
///   missions shorter), its 95 % percentile-bootstrap interval
///   `paired_time_diff_ci95_s` ([lo, hi], kBootstrapResamples resamples drawn
///   from Rng(bootstrap_seed)), the fresh runs' `fresh_sim_time_s` per seed
///   (pairing with per_seed's sim_time_s), `mean_mission_time_with_s`,
///   `mean_mission_time_fresh_s`, `success_with`, `success_fresh` (rates),
///   `contacts_with`, `contacts_fresh` (robot_on_person + person_on_robot;
///   each kind also on its own, `contacts_<kind>_with` and `_fresh`).
/// - The last (up to) 10 missions (issue 12's keys, `*_last10*`): mean mission
///   time, contacts, knowledge-base hit rate and planning episodes.
/// Throws std::invalid_argument when `fresh` does not pair with `rows`.
nlohmann::json learning_block(const nlohmann::json& rows, const nlohmann::json& fresh,
                              std::uint64_t bootstrap_seed);

/// Resamples of the learning block's bootstrap interval (issue 26: 10 000,
/// enough that the 2.5 % and 97.5 % quantiles move by well under a tenth of
/// the interval's width from one seed to another).
inline constexpr int kBootstrapResamples = 10000;

/// The percentile bootstrap interval of the mean of `x` at `level` (e.g.
/// 0.95): `resamples` times, the mean of x.size() values drawn from x with
/// replacement (index by rng.uniform_index(x.size()), in order); the means
/// sorted, lo and hi are their nearest-rank quantiles (1 − level)/2 and
/// (1 + level)/2 (the ⌈q·B⌉-th smallest of B). x empty: {NaN, NaN}.
std::pair<double, double> bootstrap_mean_interval(const std::vector<double>& x, int resamples,
                                                  double level, Rng& rng);

/// The campaign's JSON (see the file comment).
nlohmann::json campaign_json(const std::vector<ScenarioBlock>& blocks, const CampaignMeta& meta);

/// The seeds [begin, end) (offsets from first_seed) of shard I of N over
/// `seeds` seeds: contiguous, sizes differing by at most one.
std::pair<int, int> shard_range(int seeds, int index, int count);

/// Merges the JSONs of all N shards of one campaign (any order) into the
/// unsharded campaign's JSON. Throws InputError (naming `names[i]`) when the
/// shards do not belong together or one is missing or repeated.
nlohmann::json merge_campaigns(const std::vector<nlohmann::json>& shards,
                               const std::vector<std::string>& names);

}  // namespace strata
