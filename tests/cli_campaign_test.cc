// `strata campaign` over several scenarios and threads, sharded and merged
// (issue 13), and the scenario suite in scenarios/.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_harness.h"
#include "strata/core/rng.h"
#include "strata/experiment/campaign_json.h"
#include "strata/knowledge/experience_store.h"

namespace {

namespace fs = std::filesystem;

using strata::test::Outcome;

class TempDir : public strata::test::ScratchDir {
 public:
  TempDir() : ScratchDir("strata_cli_campaign_test_") {}
};

Outcome run_strata(const std::string& args, const fs::path& scratch) {
  return strata::test::run_strata(args, scratch, STRATA_SOURCE_DIR);
}

// The JSON without its wall times, the only values measured rather than
// computed.
nlohmann::json without_wall_times(nlohmann::json j) {
  if (j.is_object()) {
    j.erase("wall_time_s");
    for (auto& [key, value] : j.items()) value = without_wall_times(value);
  } else if (j.is_array()) {
    for (auto& value : j) value = without_wall_times(value);
  }
  return j;
}

// Missions cut at a minute (a timeout then counts), to keep the test short.
const char* kTwoScenarios =
    "campaign scenarios/kitchen.yaml scenarios/corridor.yaml --seeds 3 "
    "--first-seed 10001 --json --no-experience --set executive.max_mission_s=60";

TEST(CampaignCli, ResultsAreIdenticalForAnyNumberOfJobs) {
  TempDir tmp;
  const Outcome one = run_strata(std::string(kTwoScenarios) + " --jobs 1", tmp.path());
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const Outcome two = run_strata(std::string(kTwoScenarios) + " --jobs 2", tmp.path());
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const nlohmann::json a = nlohmann::json::parse(one.out);
  const nlohmann::json b = nlohmann::json::parse(two.out);
  EXPECT_EQ(without_wall_times(a), without_wall_times(b));

  ASSERT_EQ(a["scenarios"].size(), 2u);
  EXPECT_EQ(a["scenarios"][0]["name"], "kitchen");
  EXPECT_EQ(a["scenarios"][1]["name"], "corridor");
  EXPECT_EQ(a["scenarios"][1]["file"], "scenarios/corridor.yaml");
  EXPECT_EQ(a["scenarios"][0]["person_model"], "route");
  // The totals are over both blocks, and kept at the top level.
  int successes = 0, robot_on = 0, person_on = 0, collisions = 0;
  double freezing = 0.0, mission_time = 0.0;
  for (const nlohmann::json& s : a["scenarios"]) {
    ASSERT_EQ(s["per_seed"].size(), 3u);
    for (const nlohmann::json& r : s["per_seed"]) {
      successes += r["success"].get<bool>() ? 1 : 0;
      robot_on += r["contacts_robot_on_person"].get<int>();
      person_on += r["contacts_person_on_robot"].get<int>();
      collisions += r["collisions"].get<int>();
      freezing += r["freezing_s"].get<double>();
      mission_time += r["sim_time_s"].get<double>();
      EXPECT_EQ(r["collisions"].get<int>(), r["contacts_robot_on_person"].get<int>() +
                                                r["contacts_person_on_robot"].get<int>() +
                                                r["collisions_static"].get<int>());
      EXPECT_LE(r["intimate_intrusion_s"].get<double>(), r["personal_intrusion_s"].get<double>());
    }
  }
  EXPECT_DOUBLE_EQ(a["totals"]["success_rate"].get<double>(), successes / 6.0);
  EXPECT_EQ(a["totals"]["contacts_robot_on_person"].get<int>(), robot_on);
  EXPECT_EQ(a["totals"]["contacts_person_on_robot"].get<int>(), person_on);
  EXPECT_EQ(a["collisions"].get<int>(), collisions);
  EXPECT_EQ(a["episodes"].get<int>(), 6);
  EXPECT_NEAR(a["freezing_fraction"].get<double>(), freezing / mission_time, 1e-12);
  EXPECT_EQ(a["per_seed"].size(), 6u);
  EXPECT_EQ(a["per_seed"][3]["scenario"], "corridor");
}

TEST(CampaignCli, ShardsMergeIntoExactlyTheUnshardedCampaign) {
  TempDir tmp;
  const std::string base =
      "campaign scenarios/kitchen.yaml scenarios/kitchen_busy.yaml --seeds 5 "
      "--first-seed 10011 --json --jobs 2 --person-model social_force --no-experience "
      "--set executive.max_mission_s=45";
  const Outcome whole = run_strata(base, tmp.path());
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  std::string files;
  // Three shards of five seeds (2, 1, 2 seeds), given out of order.
  for (int i : {3, 1, 2}) {
    const Outcome part = run_strata(base + " --shard " + std::to_string(i) + "/3", tmp.path());
    ASSERT_EQ(part.exit_code, 0) << part.err;
    const fs::path f = tmp.path() / ("shard-" + std::to_string(i) + ".json");
    std::ofstream(f) << part.out;
    files += " '" + f.string() + "'";
  }
  const Outcome merged = run_strata("campaign-merge" + files, tmp.path());
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  const nlohmann::json w = nlohmann::json::parse(whole.out);
  EXPECT_EQ(without_wall_times(nlohmann::json::parse(merged.out)), without_wall_times(w));
  EXPECT_EQ(w["scenarios"][1]["person_model"], "social_force");

  // A missing shard is named.
  const fs::path one = tmp.path() / "shard-1.json";
  const Outcome missing = run_strata("campaign-merge '" + one.string() + "'", tmp.path());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("shards missing of 3: 2, 3"), std::string::npos) << missing.err;
}

// The plazas (issue 19) run in campaigns like the rest of the suite: each
// seed is its own moment of the recorded crowd, for any number of jobs.
TEST(CampaignCli, ThePlazasRunWithTheirRecordedCrowds) {
  TempDir tmp;
  const std::string base =
      "campaign scenarios/plaza_hotel.yaml scenarios/plaza_zara.yaml --seeds 2 "
      "--first-seed 10001 --json --no-experience --set executive.max_mission_s=15";
  const Outcome one = run_strata(base + " --jobs 1", tmp.path());
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const Outcome two = run_strata(base + " --jobs 2", tmp.path());
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const nlohmann::json a = nlohmann::json::parse(one.out);
  EXPECT_EQ(without_wall_times(a), without_wall_times(nlohmann::json::parse(two.out)));
  ASSERT_EQ(a["scenarios"].size(), 2u);
  for (const nlohmann::json& s : a["scenarios"]) {
    EXPECT_EQ(s["person_model"], "recorded");
    ASSERT_EQ(s["per_seed"].size(), 2u);
    // Two moments of the crowd: the nearest person came at another distance.
    EXPECT_NE(s["per_seed"][0]["min_clearance_m"], s["per_seed"][1]["min_clearance_m"])
        << s["name"];
    for (const nlohmann::json& r : s["per_seed"]) {
      EXPECT_NEAR(r["sim_time_s"].get<double>(), 15.0, 1e-9);
      EXPECT_GT(r["path_length_m"].get<double>(), 0.5);
    }
  }
  // `--person-model` leaves the crowd's recorded persons as they are.
  const Outcome sf = run_strata(
      "campaign scenarios/plaza_zara.yaml --seeds 1 --first-seed 10001 --json --no-experience "
      "--set executive.max_mission_s=15 --person-model social_force",
      tmp.path());
  ASSERT_EQ(sf.exit_code, 0) << sf.err;
  const nlohmann::json b = nlohmann::json::parse(sf.out);
  EXPECT_EQ(b["scenarios"][0]["person_model"], "recorded");
  EXPECT_EQ(without_wall_times(b["scenarios"][0]["per_seed"][0]),
            without_wall_times(a["scenarios"][1]["per_seed"][0]));
}

// With a writable experience store each scenario's missions run in seed
// order and learn from the ones before; each block gets `learning`, and the
// same seeds against an empty store give the same results and the same store.
TEST(CampaignCli, AWritableStoreRunsInSeedOrderAndReportsLearning) {
  TempDir tmp;
  const auto campaign = [&](const std::string& store, const std::string& jobs) {
    return run_strata(
        "campaign scenarios/kitchen.yaml scenarios/corridor.yaml --seeds 3 --first-seed 10001 "
        "--json --set executive.max_mission_s=40 --jobs " +
            jobs + " --experience '" + (tmp.path() / store).string() + "'",
        tmp.path());
  };
  const Outcome one = campaign("a.sqlite", "1");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_NE(one.err.find("experience: " + (tmp.path() / "a.sqlite").string()), std::string::npos)
      << one.err;
  const Outcome two = campaign("b.sqlite", "2");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const nlohmann::json a = nlohmann::json::parse(one.out);
  EXPECT_EQ(without_wall_times(a), without_wall_times(nlohmann::json::parse(two.out)));
  for (const nlohmann::json& s : a["scenarios"]) {
    ASSERT_TRUE(s.contains("learning")) << s["name"];
    const nlohmann::json& l = s["learning"];
    EXPECT_EQ(l["missions"], 3);
    EXPECT_EQ(l["last10_seeds"], nlohmann::json::array({10001, 10002, 10003}));
    for (const char* key :
         {"mean_mission_time_last10_s", "mean_mission_time_last10_fresh_s", "contacts_last10",
          "contacts_last10_fresh", "kb_hit_rate_last10", "kb_hit_rate_last10_fresh",
          "planning_episodes_last10", "planning_episodes_last10_fresh"}) {
      EXPECT_TRUE(l.contains(key)) << key;
    }
    // The first mission had an empty store too: it is its own fresh run.
    const nlohmann::json& first = s["per_seed"][0];
    EXPECT_GT(first["planning_episodes"].get<int>(), 0);
    // The paired measure: every seed fresh as well, the mean difference
    // inside its bootstrap interval.
    for (const char* key :
         {"paired_time_diff_s", "paired_time_diff_ci95_s", "mean_mission_time_fresh_s",
          "success_with", "success_fresh", "contacts_with", "contacts_fresh", "fresh_sim_time_s"}) {
      EXPECT_TRUE(l.contains(key)) << key;
    }
    ASSERT_EQ(l["fresh_sim_time_s"].size(), 3u);
    EXPECT_EQ(l["fresh_sim_time_s"][0], first["sim_time_s"]);
    double diff = 0.0;
    for (std::size_t i = 0; i < 3; ++i) {
      diff += s["per_seed"][i]["sim_time_s"].get<double>() - l["fresh_sim_time_s"][i].get<double>();
    }
    const double mean_diff = l["paired_time_diff_s"].get<double>();
    EXPECT_NEAR(mean_diff, diff / 3.0, 1e-9);
    EXPECT_NEAR(
        l["mean_mission_time_with_s"].get<double>() - l["mean_mission_time_fresh_s"].get<double>(),
        mean_diff, 1e-9);
    EXPECT_NEAR(l["mean_mission_time_with_s"].get<double>(), s["mean_mission_time_s"].get<double>(),
                1e-9);
    const nlohmann::json& ci = l["paired_time_diff_ci95_s"];
    ASSERT_EQ(ci.size(), 2u);
    EXPECT_LE(ci[0].get<double>(), mean_diff);
    EXPECT_GE(ci[1].get<double>(), mean_diff);
    EXPECT_EQ(l["success_with"], s["success_rate"]);
    for (const char* key : {"success_with", "success_fresh"}) {
      EXPECT_GE(l[key].get<double>(), 0.0) << key;
      EXPECT_LE(l[key].get<double>(), 1.0) << key;
    }
    EXPECT_EQ(l["contacts_with"].get<int>(),
              s["contacts_robot_on_person"].get<int>() + s["contacts_person_on_robot"].get<int>());
    EXPECT_EQ(l["contacts_fresh"].get<int>(), l["contacts_robot_on_person_fresh"].get<int>() +
                                                  l["contacts_person_on_robot_fresh"].get<int>());
  }
  // The same store out: both files hold the same experience.
  strata::ExperienceStore sa((tmp.path() / "a.sqlite").string()),
      sb((tmp.path() / "b.sqlite").string());
  EXPECT_GT(sa.count_blobs("q_table"), 0);
  EXPECT_EQ(sa.count_blobs(), sb.count_blobs());
  for (const char* scenario : {"kitchen", "corridor"}) {
    EXPECT_EQ(sa.get_blob("kb_scenario", scenario), sb.get_blob("kb_scenario", scenario))
        << scenario;
  }

  // A shard cannot write a store; read-only it may.
  const Outcome shard = run_strata(
      "campaign --seeds 2 --shard 1/2 --experience '" + (tmp.path() / "a.sqlite").string() + "'",
      tmp.path());
  EXPECT_EQ(shard.exit_code, 2);
  EXPECT_NE(shard.err.find("--shard: a shard cannot write the experience store"), std::string::npos)
      << shard.err;
}

TEST(CampaignCli, BadPersonModelAndShardAreInputErrors) {
  TempDir tmp;
  const Outcome model = run_strata("campaign --seeds 1 --person-model teleport", tmp.path());
  EXPECT_EQ(model.exit_code, 2);
  EXPECT_NE(model.err.find("--person-model: unknown person model 'teleport' (one of: route, "
                           "social_force, stop_and_go)"),
            std::string::npos)
      << model.err;
  for (const char* shard : {"0/2", "3/2", "1-2", "1/0"}) {
    const Outcome o = run_strata(std::string("campaign --seeds 2 --shard ") + shard, tmp.path());
    EXPECT_EQ(o.exit_code, 2) << shard;
    EXPECT_NE(o.err.find("--shard: must be I/N"), std::string::npos) << o.err;
  }
}

}  // namespace

// --faults random (issue 16): one fault per mission from its seed, the same
// for any number of jobs, listed in the rows and summed by kind.
TEST(CampaignCli, RandomFaultsAreDrawnFromTheSeedsAndSummarised) {
  TempDir tmp;
  const std::string base =
      "campaign scenarios/kitchen.yaml --seeds 4 --first-seed 10001 --json --no-experience "
      "--faults random --set executive.max_mission_s=61";
  const Outcome one = run_strata(base + " --jobs 1", tmp.path());
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const Outcome two = run_strata(base + " --jobs 2", tmp.path());
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const nlohmann::json a = nlohmann::json::parse(one.out);
  EXPECT_EQ(without_wall_times(a), without_wall_times(nlohmann::json::parse(two.out)));
  int missions = 0, successes = 0;
  for (const nlohmann::json& r : a["per_seed"]) {
    ASSERT_TRUE(r.contains("faults")) << r.dump();
    ASSERT_EQ(r["faults"].size(), 1u);
    const std::string kind = r["faults"][0].get<std::string>();
    ++missions;
    successes += r["success"].get<bool>() ? 1 : 0;
    EXPECT_TRUE(a["faults"]["by_kind"].contains(kind.substr(0, kind.find('@')))) << kind;
  }
  EXPECT_EQ(a["faults"]["missions"].get<int>(), missions);
  EXPECT_EQ(a["faults"]["successes"].get<int>(), successes);
  EXPECT_EQ(a["totals"]["faults"], a["faults"]);

  // Without the flag there is neither.
  const Outcome plain = run_strata(
      "campaign scenarios/kitchen.yaml --seeds 1 --first-seed 10001 --json --no-experience "
      "--set executive.max_mission_s=20",
      tmp.path());
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const nlohmann::json p = nlohmann::json::parse(plain.out);
  EXPECT_FALSE(p.contains("faults"));
  EXPECT_FALSE(p["per_seed"][0].contains("faults"));

  const Outcome bad = run_strata("campaign --seeds 1 --faults sometimes", tmp.path());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--faults: must be 'random', got 'sometimes'"), std::string::npos)
      << bad.err;
}

namespace {

// The learning block's interval, on vectors whose bootstrap can be worked
// out by hand.
TEST(Bootstrap, AConstantVectorHasAPointInterval) {
  strata::Rng rng(3);
  const auto [lo, hi] = strata::bootstrap_mean_interval({2.5, 2.5, 2.5, 2.5}, 10000, 0.95, rng);
  EXPECT_EQ(lo, 2.5);
  EXPECT_EQ(hi, 2.5);
}

// {0, 1}: a resample's mean is 0, 1/2 or 1 with probabilities 1/4, 1/2, 1/4;
// 2.5 % and 97.5 % fall inside the outer atoms, so the interval is [0, 1].
TEST(Bootstrap, TwoValuesGiveTheirRange) {
  strata::Rng rng(1);
  const auto [lo, hi] = strata::bootstrap_mean_interval({0.0, 1.0}, 10000, 0.95, rng);
  EXPECT_EQ(lo, 0.0);
  EXPECT_EQ(hi, 1.0);
}

// Four resamples of {1, 2, 4} at level 0.5, step by step: the draws in
// order, the means sorted, the ⌈0.25·4⌉ = 1st and ⌈0.75·4⌉ = 3rd smallest.
TEST(Bootstrap, MatchesTheResamplingWorkedOutStepByStep) {
  const std::vector<double> x{1.0, 2.0, 4.0};
  strata::Rng draws(7);
  std::vector<double> means;
  for (int b = 0; b < 4; ++b) {
    double s = 0.0;
    for (int i = 0; i < 3; ++i) s += x[draws.uniform_index(3)];
    means.push_back(s / 3.0);
  }
  std::sort(means.begin(), means.end());
  strata::Rng rng(7);
  const auto [lo, hi] = strata::bootstrap_mean_interval(x, 4, 0.5, rng);
  EXPECT_EQ(lo, means[0]);
  EXPECT_EQ(hi, means[2]);
}

// For 40 values the bootstrap distribution of the mean is close to normal
// with the standard error σ/√n (σ the population standard deviation): the
// 95 % interval is the mean ± 1.96 σ/√n within a few per cent of its width.
TEST(Bootstrap, FortyValuesGiveTheNormalIntervalOfTheMean) {
  std::vector<double> x;
  for (int i = 0; i < 40; ++i) x.push_back(-2.0 + 0.1 * i + ((i * 7) % 5) * 0.3);
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= 40.0;
  double var = 0.0;
  for (double v : x) var += (v - mean) * (v - mean);
  const double se = std::sqrt(var / 40.0) / std::sqrt(40.0);
  strata::Rng rng(11);
  const auto [lo, hi] = strata::bootstrap_mean_interval(x, 10000, 0.95, rng);
  EXPECT_LT(lo, mean);
  EXPECT_GT(hi, mean);
  EXPECT_NEAR(lo, mean - 1.96 * se, 0.05 * (2 * 1.96 * se));
  EXPECT_NEAR(hi, mean + 1.96 * se, 0.05 * (2 * 1.96 * se));
  // Seeded: the same draws give the same interval.
  strata::Rng again(11);
  EXPECT_EQ(strata::bootstrap_mean_interval(x, 10000, 0.95, again), std::make_pair(lo, hi));
}

// Two missions by hand: with the store 10 s and 8 s, fresh 12 s and 9 s.
TEST(Bootstrap, TheLearningBlockPairsTheSeeds) {
  const auto row = [](int seed, double t, bool ok, int on_person, int on_robot) {
    return nlohmann::json{{"seed", seed},
                          {"sim_time_s", t},
                          {"success", ok},
                          {"contacts_robot_on_person", on_person},
                          {"contacts_person_on_robot", on_robot},
                          {"kb_hits", 0},
                          {"kb_lookups", 0},
                          {"planning_episodes", 1}};
  };
  const nlohmann::json with = {row(1, 10.0, true, 0, 0), row(2, 8.0, true, 0, 1)};
  const nlohmann::json fresh = {row(1, 12.0, false, 1, 0), row(2, 9.0, true, 2, 1)};
  const nlohmann::json l = strata::learning_block(with, fresh, 5);
  EXPECT_DOUBLE_EQ(l["paired_time_diff_s"].get<double>(), -1.5);
  // Resampled means of {-2, -1}: -2, -1.5 or -1, so the interval is [-2, -1].
  EXPECT_EQ(l["paired_time_diff_ci95_s"], nlohmann::json::array({-2.0, -1.0}));
  EXPECT_DOUBLE_EQ(l["mean_mission_time_fresh_s"].get<double>(), 10.5);
  EXPECT_DOUBLE_EQ(l["success_with"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(l["success_fresh"].get<double>(), 0.5);
  EXPECT_EQ(l["contacts_with"], 1);
  EXPECT_EQ(l["contacts_fresh"], 4);
  EXPECT_EQ(l["missions"], 2);
  EXPECT_EQ(l["last10_seeds"], nlohmann::json::array({1, 2}));
  EXPECT_DOUBLE_EQ(l["mean_mission_time_last10_fresh_s"].get<double>(), 10.5);
  // Fresh runs of other seeds, or fewer of them, are not a pairing.
  EXPECT_THROW(strata::learning_block(with, {fresh[1], fresh[0]}, 5), std::invalid_argument);
  EXPECT_THROW(strata::learning_block(with, {fresh[0]}, 5), std::invalid_argument);
}

}  // namespace
