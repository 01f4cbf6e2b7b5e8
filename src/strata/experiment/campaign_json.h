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

/// A scenario's `learning` block (issue 12): the last (up to) 10 missions of
/// the sequence run against the store (`rows`, seed order), against the same
/// seeds run once more each on an empty store (`fresh`): their mean mission
/// time, contacts, knowledge-base hit rate and planning episodes.
nlohmann::json learning_block(const nlohmann::json& rows, const nlohmann::json& fresh);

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
