// Whole-program tests of the `strata` binary: exit codes, the one-line error
// of every malformed file in tests/data/bad/, and byte-identical runs.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_harness.h"

namespace {

namespace fs = std::filesystem;

using strata::test::Outcome;
using strata::test::read_file;

std::string first_line(const std::string& text) {
  return text.substr(0, text.find('\n'));
}

class TempDir : public strata::test::ScratchDir {
 public:
  TempDir() : ScratchDir("strata_cli_test_") {}
};

// Runs `strata ARGS` in `cwd` (default: the source dir, so paths read as in the docs).
Outcome run_strata(const std::string& args, const fs::path& scratch,
                   const fs::path& cwd = STRATA_SOURCE_DIR) {
  return strata::test::run_strata(args, scratch, cwd);
}

const char* kBadDir = "tests/data/bad";

std::vector<std::string> bad_files() {
  std::vector<std::string> files;
  const fs::path dir = fs::path(STRATA_SOURCE_DIR) / kBadDir;
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") {
      files.push_back(entry.path().filename().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The subcommand a bad file is meant for, by its name's prefix.
std::string command_for(const std::string& file) {
  const std::string path = std::string(kBadDir) + "/" + file;
  if (file.rfind("map_", 0) == 0) return "map " + path;
  if (file.rfind("mdp_", 0) == 0) return "mdp " + path + " --learner value-iteration";
  return "validate " + path;
}

class BadFile : public ::testing::TestWithParam<std::string> {};

TEST_P(BadFile, FailsWithItsExpectedOneLineMessageAndExitCode2) {
  const std::string& file = GetParam();
  const std::string text = read_file(fs::path(STRATA_SOURCE_DIR) / kBadDir / file);
  const std::string header = first_line(text);
  const std::string tag = "# expect: ";
  ASSERT_EQ(header.rfind(tag, 0), 0u) << file << " must start with '" << tag << "<message>'";
  const std::string expected = header.substr(tag.size());
  ASSERT_FALSE(expected.empty()) << file;
  TempDir tmp;
  const Outcome o = run_strata(command_for(file), tmp.path());
  EXPECT_EQ(o.exit_code, 2) << "strata " << command_for(file) << "\nstderr: " << o.err;
  EXPECT_EQ(first_line(o.err), expected) << "strata " << command_for(file);
}

std::string param_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param.substr(0, info.param.size() - 5);  // without ".yaml"
  std::replace_if(
      name.begin(), name.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); },
      '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Cli, BadFile, ::testing::ValuesIn(bad_files()), param_name);

TEST(Cli, ThereAreAtLeast30BadFiles) {
  EXPECT_GE(bad_files().size(), 30u);
}

TEST(Cli, ValidateAcceptsTheShippedKitchen) {
  TempDir tmp;
  const Outcome o = run_strata("validate scenarios/kitchen.yaml", tmp.path());
  EXPECT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(o.out.rfind("ok: scenarios/kitchen.yaml: kitchen: map 8 x 6 m", 0), 0u) << o.out;
}

TEST(Cli, ValidateOfAMissingFileIsBadInput) {
  TempDir tmp;
  const Outcome o = run_strata("validate no/such/scenario.yaml", tmp.path());
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_EQ(first_line(o.err), "no/such/scenario.yaml: cannot open file");
}

TEST(Cli, VersionAndHelpExit0) {
  TempDir tmp;
  const Outcome version = run_strata("--version", tmp.path());
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out.rfind("strata ", 0), 0u) << version.out;
  const Outcome help = run_strata("--help", tmp.path());
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("validate"), std::string::npos);
  EXPECT_NE(help.out.find("run"), std::string::npos);
}

TEST(Cli, UnknownSubcommandExits2) {
  TempDir tmp;
  const Outcome o = run_strata("frobnicate", tmp.path());
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_FALSE(o.err.empty());
}

TEST(Cli, RunWritesTheDefaultFolderAndTheSameSeedGivesTheSameBytes) {
  TempDir tmp;
  const Outcome first = run_strata("run", tmp.path(), tmp.path());
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const fs::path csv = tmp.path() / "runs" / "kitchen-1" / "trajectory.csv";
  ASSERT_TRUE(fs::exists(csv)) << first.out;
  const std::string a = read_file(csv);
  // At least the scenario's 60 s at Δt = 0.1 s: rows t_0 .. t_600 and the header.
  EXPECT_GE(std::count(a.begin(), a.end(), '\n'), 602);
  EXPECT_EQ(first_line(a),
            "t,robot_x,robot_y,robot_phi,robot_yaw,robot_location,anna_x,anna_y,anna_location,"
            "ben_x,ben_y,ben_location");

  const Outcome again = run_strata(
      "run scenarios/kitchen.yaml --seed 1 --out '" + (tmp.path() / "again").string() + "'",
      tmp.path());
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(read_file(tmp.path() / "again" / "trajectory.csv"), a);

  const Outcome other = run_strata(
      "run --seed 2 --no-figures --out '" + (tmp.path() / "other").string() + "'", tmp.path());
  ASSERT_EQ(other.exit_code, 0) << other.err;
  EXPECT_NE(read_file(tmp.path() / "other" / "trajectory.csv"), a);
  // --no-figures leaves out the PNGs only.
  EXPECT_TRUE(fs::exists(tmp.path() / "other" / "run.json"));
  EXPECT_FALSE(fs::exists(tmp.path() / "other" / "trajectory.png"));
  EXPECT_TRUE(fs::exists(tmp.path() / "runs" / "kitchen-1" / "trajectory.png"));
}

TEST(Cli, AFullDiskIsAWriteFailureNotASuccess) {
  TempDir tmp;
  const Outcome o = run_strata(
      "plan kitchen --from kitchenette --to table --no-experience --episodes 2 --curve /dev/full",
      tmp.path());
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_EQ(first_line(o.err), "/dev/full: --curve: write failed");
}

TEST(Cli, NegativeSeedsAreBadInputNotWrappedAround) {
  TempDir tmp;
  for (const char* args : {"run --seed -1", "campaign --first-seed -1 --seeds 1",
                           "plan kitchen --from kitchenette --to table --seed -1"}) {
    const Outcome o = run_strata(args, tmp.path());
    EXPECT_EQ(o.exit_code, 2) << args;
    EXPECT_NE(first_line(o.err).find("must be a non-negative integer, got '-1'"), std::string::npos)
        << args << ": " << o.err;
  }
  const Outcome wrap =
      run_strata("campaign --first-seed 18446744073709551615 --seeds 2", tmp.path());
  EXPECT_EQ(wrap.exit_code, 2);
  EXPECT_EQ(first_line(wrap.err), "--first-seed: the seeds would wrap around past 2^64 - 1");
}

TEST(Cli, RunOfABadScenarioIsBadInput) {
  TempDir tmp;
  const Outcome o = run_strata(
      "run tests/data/bad/unknown_key.yaml --out '" + tmp.path().string() + "'", tmp.path());
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_EQ(
      first_line(o.err),
      "tests/data/bad/unknown_key.yaml:15:3: robot.radiu: unknown key (did you mean 'radius'?)");
}

// `run --fault` (issue 16): a bad fault is bad input; good ones are traced
// and listed in run.json and the summary.
TEST(Cli, RunFaultIsTracedAndABadOneIsBadInput) {
  TempDir tmp;
  const Outcome bad =
      run_strata("run --fault slow_tick@5:2:0.5 --out '" + tmp.path().string() + "'", tmp.path());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(first_line(bad.err),
            "--fault: slow_tick: factor must be a number in (1, 100], got '0.5'");
  const Outcome o = run_strata(
      "run --fault sensor_dropout@3:1 --fault nan_measurement@5 --json "
      "--no-figures --set executive.max_mission_s=8 --out '" +
          tmp.path().string() + "'",
      tmp.path());
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const nlohmann::json summary = nlohmann::json::parse(o.out);
  EXPECT_EQ(summary["faults"], nlohmann::json::array({"sensor_dropout@3:1", "nan_measurement@5"}));
  const nlohmann::json run = nlohmann::json::parse(read_file(tmp.path() / "run.json"));
  ASSERT_EQ(run["faults"].size(), 2u);
  EXPECT_EQ(run["faults"][0]["kind"], "sensor_dropout");
  EXPECT_DOUBLE_EQ(run["faults"][0]["start_s"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(run["faults"][0]["end_s"].get<double>(), 4.0);
  int starts = 0;
  for (const nlohmann::json& e : run["events"]) starts += e["kind"] == "fault_start" ? 1 : 0;
  EXPECT_EQ(starts, 2);
}

TEST(Cli, PlanSetOverridesAPlanningParameterAndRejectsAnUnknownKey) {
  TempDir tmp;
  const std::string base =
      "plan kitchen --from kitchenette --to table --no-experience --json "
      "--curve '' --set planning.episodes=3 --set planning.alpha=0.5";
  const Outcome o = run_strata(base, tmp.path());
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find("\"episodes\": 3,"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("\"policy\": \""), std::string::npos) << o.out;

  const Outcome bad = run_strata(base + " --set planning.alfa=0.5", tmp.path());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(first_line(bad.err).find("planning.alfa"), std::string::npos) << bad.err;

  // Checked across fields once every --set is applied, in either order.
  const Outcome steps = run_strata(
      base + " --set planning.integration_dt_s=0.0001 --set planning.primitive_time_s=60",
      tmp.path());
  EXPECT_EQ(steps.exit_code, 2);
  EXPECT_EQ(first_line(steps.err),
            "--set: planning.integration_dt_s: 600000 integration steps per primitive "
            "(planning.primitive_time_s / planning.integration_dt_s), more than 10000");
  const Outcome fine = run_strata(
      base +
          " --set planning.integration_dt_s=0.0001 --set planning.primitive_time_s=1 --set "
          "planning.speed_factor_m_s=0.35 --set planning.turn_rate_factor_rad_s=6.283185307",
      tmp.path());
  EXPECT_EQ(fine.exit_code, 0) << fine.err;
}

TEST(Cli, CampaignJsonListsEveryEpisodeAndItsCountsAddUp) {
  TempDir tmp;
  // Without a store every episode is its own mission (with one, each learns
  // from those before it).
  const Outcome o =
      run_strata("campaign --seeds 2 --first-seed 5 --json --no-experience", tmp.path());
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  ASSERT_EQ(j["per_seed"].size(), 2u);
  int successes = 0, blameless = 0, collisions = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    const nlohmann::json& row = j["per_seed"][i];
    EXPECT_EQ(row["seed"], 5 + i);
    successes += row["success"].get<bool>() ? 1 : 0;
    blameless += row["blameless"].get<bool>() ? 1 : 0;
    collisions += row["collisions"].get<int>();
    // A success has no contact at all, so nothing to blame the robot for;
    // a contact while the robot moved is never blameless.
    if (row["success"].get<bool>()) {
      EXPECT_TRUE(row["blameless"].get<bool>());
    }
    if (row["collisions_robot_moving"].get<int>() > 0) {
      EXPECT_FALSE(row["blameless"].get<bool>());
    }
  }
  EXPECT_DOUBLE_EQ(j["success_rate"].get<double>(), successes / 2.0);
  EXPECT_DOUBLE_EQ(j["blameless_success_rate"].get<double>(), blameless / 2.0);
  EXPECT_EQ(j["scenario_seed"], 1);  // the built-in kitchen's seed
  EXPECT_EQ(j["collisions"].get<int>(), collisions);

  // An episode re-run alone is the same mission, and --out writes its run folder.
  const Outcome one =
      run_strata("campaign --seeds 1 --first-seed 6 --json --no-experience --out '" +
                     (tmp.path() / "c").string() + "'",
                 tmp.path());
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(nlohmann::json::parse(one.out)["per_seed"][0], j["per_seed"][1]);
  EXPECT_TRUE(fs::exists(tmp.path() / "c" / "kitchen" / "seed-6" / "run.json"));
  EXPECT_GT(fs::file_size(tmp.path() / "c" / "kitchen" / "seed-6" / "trajectory.csv"), 1000u);
}

}  // namespace

namespace {

// Issue 12: the lattice's keys, the persons' labels, the experience store in
// the XDG data folder (a temporary one: tests never write the user's), and
// no file written that --curve does not ask for.
TEST(Cli, PlanReportsTheLatticeAndKeepsExperienceInTheDataFolder) {
  TempDir tmp;
  const fs::path data = tmp.path() / "data";
  const fs::path cwd = tmp.path() / "work";
  fs::create_directories(cwd);
  const std::string env = "XDG_DATA_HOME='" + data.string() + "' STRATA_EXPERIENCE=";
  const std::string base = "plan kitchen --from kitchenette --to table --json --episodes 3";
  const Outcome o = strata::test::run_strata(base + " --persons none", tmp.path(), cwd, env);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j["abstraction"], "lattice");
  EXPECT_EQ(j["deterministic"], true);
  EXPECT_EQ(j["persons"], "none");
  EXPECT_GE(j["states"].get<int>(), 800);
  EXPECT_LE(j["states"].get<int>(), 1500);
  EXPECT_EQ(j["learning_curve"].size(), 3u);
  EXPECT_EQ(j["greedy_curve"].size(), 3u);
  EXPECT_TRUE(j.contains("explore_converge_episode"));
  EXPECT_GE(j["grounding_error_max_m"].get<double>(), 0.0);
  const fs::path store = data / "strata" / "experience.sqlite";
  EXPECT_EQ(j["experience"], store.string());
  EXPECT_TRUE(fs::exists(store));
  EXPECT_NE(o.err.find("experience: " + store.string()), std::string::npos) << o.err;
  EXPECT_TRUE(fs::is_empty(cwd)) << "strata plan wrote into the working folder";

  // Read-only: the store is read, and nothing is written.
  const auto before = fs::last_write_time(store);
  const Outcome ro = strata::test::run_strata(base + " --persons oracle --experience-read-only",
                                              tmp.path(), cwd, env);
  ASSERT_EQ(ro.exit_code, 0) << ro.err;
  EXPECT_EQ(nlohmann::json::parse(ro.out)["persons"], "oracle");
  EXPECT_EQ(fs::last_write_time(store), before);

  // `predicted` is the old name of `oracle` and says so; tracked is the default.
  const Outcome old =
      strata::test::run_strata(base + " --persons predicted --no-experience", tmp.path(), cwd, env);
  ASSERT_EQ(old.exit_code, 0) << old.err;
  EXPECT_EQ(nlohmann::json::parse(old.out)["persons"], "oracle");
  EXPECT_NE(old.err.find("--persons predicted"), std::string::npos) << old.err;
  const Outcome tracked = strata::test::run_strata(base + " --no-experience", tmp.path(), cwd, env);
  ASSERT_EQ(tracked.exit_code, 0) << tracked.err;
  EXPECT_EQ(nlohmann::json::parse(tracked.out)["persons"], "tracked");
  EXPECT_TRUE(fs::is_empty(cwd));
}

}  // namespace

namespace {

// `run --json` reports the mission's CPU time next to its wall time: a
// mission runs on one thread, so it is positive and not above the wall time.
TEST(Cli, RunJsonReportsTheMissionsCpuTime) {
  TempDir tmp;
  const Outcome o = run_strata(
      "run --json --no-figures --no-experience --out '" + (tmp.path() / "run").string() + "'",
      tmp.path());
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  ASSERT_TRUE(j.contains("cpu_time_s")) << o.out;
  const double cpu = j["cpu_time_s"].get<double>(), wall = j["wall_time_s"].get<double>();
  EXPECT_GT(cpu, 0.0);
  // Both clocks are read at the same two points; 1 ms covers their reading order.
  EXPECT_LE(cpu, wall + 1e-3);
  const nlohmann::json run = nlohmann::json::parse(read_file(tmp.path() / "run" / "run.json"));
  EXPECT_TRUE(run["summary"].contains("cpu_time_s"));
}

// The recorded-crowd bench needs no clone: from an empty folder it reads the
// recordings from the installed data or, for a build tree's binary, from the
// source tree; a track file given that does not exist is named.
TEST(Cli, BenchMpcCrowdRunsFromAnyFolder) {
  TempDir tmp;
  const fs::path cwd = tmp.path() / "elsewhere";
  fs::create_directories(cwd);
  const Outcome o = run_strata(
      "bench mpc --persons 2 --problems 3 --missions 0 --solvers native --json", tmp.path(), cwd);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  ASSERT_EQ(j["crowd"].size(), 1u);
  EXPECT_EQ(j["crowd"][0]["persons"], 2);
  EXPECT_EQ(j["crowd"][0]["problems"], 3);
  ASSERT_EQ(j["crowd_tracks"].size(), 2u);
  for (const auto& t : j["crowd_tracks"]) {
    const fs::path p = t.get<std::string>();
    EXPECT_TRUE(p.is_absolute()) << p;
    EXPECT_TRUE(fs::is_regular_file(p)) << p;
  }
  EXPECT_EQ(fs::path(j["crowd_tracks"][0].get<std::string>()).filename(), "eth_hotel.csv");
  EXPECT_TRUE(fs::is_empty(cwd));

  const Outcome bad = run_strata(
      "bench mpc --persons 2 --problems 3 --missions 0 --tracks nowhere.csv", tmp.path(), cwd);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("nowhere.csv"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
}

}  // namespace
