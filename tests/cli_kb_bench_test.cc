// Whole-program tests of `strata bench mpc` (the JSON contract of issue 4)
// and `strata kb stats|clear|export FILE` on experience stores in a temp dir.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_harness.h"
#include "strata/knowledge/experience_store.h"
#include "strata/knowledge/knowledge_store.h"

namespace {

namespace fs = std::filesystem;

using strata::test::Outcome;
using strata::test::read_file;

int line_count(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// A scratch folder per test that is also the working directory of `strata`
// (a default store would land there, never in the source tree).
class Scratch : public strata::test::ScratchDir {
 public:
  Scratch() : ScratchDir("strata_kb_cli_") {}
  const fs::path& dir() const { return path(); }
  Outcome strata(const std::string& args, const std::string& env = "") const {
    return strata::test::run_strata(args, path(), path(), env);
  }
};

std::string quoted(const fs::path& p) {
  return "'" + p.string() + "'";
}

// ---- bench mpc ------------------------------------------------------------

TEST(BenchMpcCli, JsonHasEveryKeyOfTheIssueAndNoViolations) {
  const Scratch tmp;
  // The knowledge-base figures come from closed-loop missions: one scenario
  // of the suite, one seed (short enough for a test).
  const Outcome r = tmp.strata("bench mpc --problems 3 --seed 1 --json --missions 1 --suite '" +
                               std::string(STRATA_SOURCE_DIR) + "/scenarios/corridor.yaml'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(r.out)) << r.out;
  EXPECT_EQ(j.at("problems").get<int>(), 3);
  for (const char* solver : {"native", "mppi", "ipopt"}) {
    SCOPED_TRACE(solver);
    ASSERT_TRUE(j.at("solvers").contains(solver));
    const nlohmann::json& s = j["solvers"][solver];
    for (const char* key : {"median_us", "p99_us", "feasible_rate", "violations", "cost_gap_median",
                            "cost_gap_p95", "within_1pct_rate"}) {
      ASSERT_TRUE(s.contains(key)) << key;
      EXPECT_TRUE(s[key].is_number()) << key;
    }
    EXPECT_EQ(s["violations"].get<int>(), 0);
    EXPECT_GT(s["median_us"].get<double>(), 0.0);
    EXPECT_LE(s["median_us"].get<double>(), s["p99_us"].get<double>());
    EXPECT_GE(s["feasible_rate"].get<double>(), 0.0);
    EXPECT_LE(s["feasible_rate"].get<double>(), 1.0);
  }
  const nlohmann::json& kb = j.at("kb");
  for (const char* size : {"1000", "10000", "100000"}) {
    ASSERT_TRUE(kb.at("lookup_us").contains(size)) << size;
    EXPECT_GT(kb["lookup_us"][size].get<double>(), 0.0) << size;
  }
  for (const char* key : {"hit_rate", "iterations_kb", "iterations_shift"}) {
    ASSERT_TRUE(kb.contains(key)) << key;
    EXPECT_TRUE(kb[key].is_number()) << key;
  }
  EXPECT_GE(kb["hit_rate"].get<double>(), 0.0);
  EXPECT_LE(kb["hit_rate"].get<double>(), 1.0);
  // The missions do not depend on --problems, and iteration counts do not
  // depend on timing: the knowledge base's advantage is reproducible.
  EXPECT_LT(kb["iterations_kb"].get<double>(), kb["iterations_shift"].get<double>());
  EXPECT_EQ(kb["suite_missions"].get<int>(), 1);
  EXPECT_GT(kb["control_ms_per_mission_kb"].get<double>(), 0.0);
  EXPECT_GT(kb["control_ms_per_mission_no_kb"].get<double>(), 0.0);
  // Warm and cold IPOPT on the closed-loop sequence, and the ratio of the issue.
  for (const char* solver : {"native", "ipopt_warm", "ipopt_cold"}) {
    ASSERT_TRUE(j.at("sequence").contains(solver)) << solver;
    EXPECT_EQ(j["sequence"][solver]["rate_violations"].get<int>(), 0) << solver;
  }
  EXPECT_GT(j.at("native_over_ipopt_warm_median_time").get<double>(), 0.0);
}

TEST(BenchMpcCli, BadArgumentsExit2WithOneLine) {
  const Scratch tmp;
  const Outcome zero = tmp.strata("bench mpc --problems 0 --json");
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_EQ(line_count(zero.err), 1) << zero.err;
  EXPECT_NE(zero.err.find("--problems"), std::string::npos) << zero.err;
  const Outcome solver = tmp.strata("bench mpc --problems 1 --solvers native,nosuch");
  EXPECT_EQ(solver.exit_code, 2);
  EXPECT_EQ(line_count(solver.err), 1) << solver.err;
}

// ---- kb stats | clear | export --------------------------------------------

strata::Situation situation(int i) {
  strata::Situation s;
  s.id = static_cast<std::uint64_t>(100 + i);
  s.robot = {1.0 + 0.5 * i, 2.0, 0.1 * i};
  strata::PersonSnapshot p;
  p.position = {3.0, 1.0 + i};
  p.velocity = {0.5, -0.25};
  s.persons.push_back(p);
  for (int k = 0; k < 10; ++k) {
    s.reference.emplace_back(0.1 * k, 0.0, 0.0);
    s.inputs.emplace_back(0.4, 0.05 * k);
  }
  s.cost = 0.25 * (i + 1);
  return s;
}

// Writes `n` situations into the store at `path` through the library.
void seed_store(const fs::path& path, int n) {
  strata::ExperienceStore store(path.string());
  strata::KnowledgeStore ks(store);
  std::vector<strata::Situation> all;
  for (int i = 0; i < n; ++i) all.push_back(situation(i));
  ks.append(all);
}

nlohmann::json stats_of(const Scratch& tmp, const std::string& args, const std::string& env = "") {
  const Outcome r = tmp.strata(args, env);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j;
  EXPECT_NO_THROW(j = nlohmann::json::parse(r.out)) << r.out;
  return j;
}

TEST(KbCli, StatsOfAnEmptyStoreByOptionAndByEnvironment) {
  const Scratch tmp;
  const fs::path by_option = tmp / "option" / "experience.sqlite";
  seed_store(by_option, 0);
  nlohmann::json j = stats_of(tmp, "kb --store " + quoted(by_option) + " stats --json");
  EXPECT_EQ(j.at("situations").get<int>(), 0);
  EXPECT_EQ(j.at("store").get<std::string>(), by_option.string());

  // --experience (the name `plan` uses), also after the subcommand.
  const fs::path by_alias = tmp / "alias.sqlite";
  seed_store(by_alias, 1);
  j = stats_of(tmp, "kb stats --json --experience " + quoted(by_alias));
  EXPECT_EQ(j.at("store").get<std::string>(), by_alias.string());
  EXPECT_EQ(j.at("situations").get<int>(), 1);

  const fs::path by_env = tmp / "env.sqlite";
  seed_store(by_env, 0);
  j = stats_of(tmp, "kb stats --json", "STRATA_EXPERIENCE=" + quoted(by_env));
  EXPECT_EQ(j.at("situations").get<int>(), 0);
  EXPECT_EQ(j.at("store").get<std::string>(), by_env.string());
  EXPECT_FALSE(fs::exists(tmp / ".strata")) << "the default store must not be used";
}

// Reading a store never creates one: a mistyped --store is reported, not
// answered with an empty store that is then left behind.
TEST(KbCli, AMissingStoreIsReportedAsMissingAndNotCreated) {
  const Scratch tmp;
  const fs::path missing = tmp / "no" / "such" / "store.sqlite";
  for (const std::string& sub : std::vector<std::string>{"stats", "stats --json", "clear",
                                                         "export " + quoted(tmp / "x.json")}) {
    SCOPED_TRACE(sub);
    const Outcome r = tmp.strata("kb --store " + quoted(missing) + " " + sub);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(line_count(r.err), 1) << r.err;
    EXPECT_EQ(r.err, missing.string() +
                         ": experience store missing (nothing was stored here; --store names "
                         "the file)\n");
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  EXPECT_FALSE(fs::exists(tmp / "no")) << "no folder may be created";
  EXPECT_FALSE(fs::exists(tmp / "x.json"));
  // By environment, too.
  const fs::path env_missing = tmp / "env.sqlite";
  const Outcome r = tmp.strata("kb stats", "STRATA_EXPERIENCE=" + quoted(env_missing));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("experience store missing"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(env_missing));
  EXPECT_FALSE(fs::exists(tmp / ".strata"));
}

TEST(KbCli, ExportWritesTheStoredSituationsAndClearEmptiesTheStore) {
  const Scratch tmp;
  const fs::path store = tmp / "kb.sqlite";
  seed_store(store, 5);
  const std::string at = "kb --store " + quoted(store) + " ";
  nlohmann::json st = stats_of(tmp, at + "stats --json");
  EXPECT_EQ(st.at("situations").get<int>(), 5);
  EXPECT_EQ(st.at("oldest_id").get<int>(), 100);
  EXPECT_EQ(st.at("newest_id").get<int>(), 104);

  const fs::path file = tmp / "export.json";
  const Outcome ex = tmp.strata(at + "export " + quoted(file));
  ASSERT_EQ(ex.exit_code, 0) << ex.err;
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(read_file(file)));
  ASSERT_EQ(j.at("situations").size(), 5u);
  for (int i = 0; i < 5; ++i) {
    const strata::Situation want = situation(i);
    const nlohmann::json& s = j["situations"][static_cast<std::size_t>(i)];
    EXPECT_EQ(s.at("id").get<std::uint64_t>(), want.id);
    EXPECT_DOUBLE_EQ(s.at("robot")[0].get<double>(), want.robot[0]);
    EXPECT_DOUBLE_EQ(s.at("robot")[2].get<double>(), want.robot[2]);
    EXPECT_DOUBLE_EQ(s.at("cost").get<double>(), want.cost);
    ASSERT_EQ(s.at("inputs").size(), want.inputs.size());
    EXPECT_DOUBLE_EQ(s["inputs"][3][1].get<double>(), want.inputs[3][1]);
    ASSERT_EQ(s.at("persons").size(), 1u);
    EXPECT_DOUBLE_EQ(s["persons"][0]["position"][1].get<double>(), want.persons[0].position[1]);
    EXPECT_EQ(s.at("reference_relative").size(), want.reference.size());
  }

  const Outcome clear = tmp.strata(at + "clear");
  ASSERT_EQ(clear.exit_code, 0) << clear.err;
  EXPECT_NE(clear.out.find("removed 5"), std::string::npos) << clear.out;
  st = stats_of(tmp, at + "stats --json");
  EXPECT_EQ(st.at("situations").get<int>(), 0);
  ASSERT_EQ(tmp.strata(at + "export " + quoted(file)).exit_code, 0);
  EXPECT_TRUE(nlohmann::json::parse(read_file(file)).at("situations").empty());
}

TEST(KbCli, UnwritableExportPathExits2WithOneLine) {
  const Scratch tmp;
  const fs::path store = tmp / "kb.sqlite";
  seed_store(store, 2);
  const std::string at = "kb --store " + quoted(store) + " export ";
  for (const fs::path& bad : {tmp / "no" / "such" / "dir" / "out.json", tmp.dir()}) {
    SCOPED_TRACE(bad.string());
    const Outcome r = tmp.strata(at + quoted(bad));
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(line_count(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(bad.string()), std::string::npos) << r.err;
  }
}

TEST(KbCli, CorruptStoreFileExits2WithOneLine) {
  const Scratch tmp;
  const fs::path store = tmp / "garbage.sqlite";
  {
    std::ofstream out(store, std::ios::binary);
    for (int i = 0; i < 64; ++i) out << "this is not an SQLite database ";
  }
  for (const std::string& sub :
       std::vector<std::string>{"stats", "clear", "export " + quoted(tmp / "out.json")}) {
    SCOPED_TRACE(sub);
    const Outcome r = tmp.strata("kb --store " + quoted(store) + " " + sub);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(line_count(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(store.string()), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(tmp / "out.json"));
}

TEST(KbCli, CorruptSituationRecordExits2WithOneLine) {
  const Scratch tmp;
  const fs::path store = tmp / "kb.sqlite";
  seed_store(store, 3);
  {
    strata::ExperienceStore s(store.string());
    s.exec("UPDATE kb_situations SET record = x'0102' WHERE id = 101");
  }
  for (const std::string& sub :
       std::vector<std::string>{"stats", "export " + quoted(tmp / "out.json")}) {
    SCOPED_TRACE(sub);
    const Outcome r = tmp.strata("kb --store " + quoted(store) + " " + sub);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(line_count(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(store.string()), std::string::npos) << r.err;
  }
}

}  // namespace
