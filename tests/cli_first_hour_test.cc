// What a new user meets in the first hour (issue 18), through the built
// binary: logs on stderr only, sizes without float noise, scenario keys that
// do nothing reported, the executive block of a scenario file, PNG maps.

#include <gtest/gtest.h>
#include <png.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_harness.h"

namespace {

namespace fs = std::filesystem;

using strata::test::Outcome;
using strata::test::read_file;

class Scratch : public strata::test::ScratchDir {
 public:
  Scratch() : ScratchDir("strata_first_hour_") {}
  // Runs in the source folder, so paths read as in the README.
  Outcome strata(const std::string& args, const std::string& env = "") const {
    return strata::test::run_strata(args, path(), STRATA_SOURCE_DIR, env);
  }
};

std::string quoted(const fs::path& p) {
  return "'" + p.string() + "'";
}

int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// ---- logs -------------------------------------------------------------------

// The passage: a plan, an infeasible MPC solve, a replan, wait, resume, a
// delivery; every kind of line there is.
const std::string kPassage =
    "run tests/data/passage/passage.yaml --set executive.max_mission_s=120 --no-figures --json";

TEST(Logs, DebugLogsGoToStderrAndJsonOutputStaysValid) {
  const Scratch tmp;
  for (const std::string& args :
       {"--log-level debug " + kPassage + " --out " + quoted(tmp / "a"),
        kPassage + " --out " + quoted(tmp / "b") + " --log-level debug"}) {
    SCOPED_TRACE(args);
    const Outcome o = tmp.strata(args);
    ASSERT_EQ(o.exit_code, 0) << o.err;
    nlohmann::json j;
    ASSERT_NO_THROW(j = nlohmann::json::parse(o.out)) << o.out.substr(0, 400);
    EXPECT_EQ(j.at("deliveries_done").get<int>(), 1);
    EXPECT_EQ(o.out.find("[info]"), std::string::npos);
    // info: the mission, its legs, mode switches, plans and replans with trigger.
    EXPECT_NE(o.err.find("[info] passage seed 7: 1 tasks, at most 120 s simulated"),
              std::string::npos)
        << o.err.substr(0, 2000);
    EXPECT_NE(o.err.find(": leg 1 starts: to shelf to pick the box"), std::string::npos);
    EXPECT_NE(o.err.find(": leg 1 ends at shelf after "), std::string::npos);
    EXPECT_NE(o.err.find(": leg 2 starts: to desk to place the box"), std::string::npos);
    EXPECT_NE(o.err.find(": leg 2 ends at desk after "), std::string::npos);
    EXPECT_NE(o.err.find(": plan (new_goal) to shelf: "), std::string::npos);
    EXPECT_NE(o.err.find(": replan (mpc_infeasible) to "), std::string::npos);
    EXPECT_NE(o.err.find(": mode drive -> wait (!plan_feasible)"), std::string::npos);
    EXPECT_NE(o.err.find("[info] passage seed 7: ended at t "), std::string::npos);
    // debug: every failed MPC solve with its cause.
    EXPECT_NE(o.err.find("[debug] passage seed 7: t "), std::string::npos);
    EXPECT_NE(o.err.find(" mpc (native) infeasible: "), std::string::npos);
    const int infeasible_solves = j.at("infeasible_solves").get<int>();
    EXPECT_GT(infeasible_solves, 0);
    EXPECT_GE(count_of(o.err, ") infeasible: "), infeasible_solves);
  }
}

TEST(Logs, DefaultLevelIsQuietAndInfoHasNoDebugLines) {
  const Scratch tmp;
  const Outcome quiet = tmp.strata(kPassage + " --out " + quoted(tmp / "q"));
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  // Only the line that says which experience store the run used.
  EXPECT_EQ(quiet.err, "experience: :memory:\n");
  const Outcome info =
      tmp.strata(kPassage + " --out " + quoted(tmp / "i"), "STRATA_LOG_LEVEL=info");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.err.find("[info]"), std::string::npos);
  EXPECT_EQ(info.err.find("[debug]"), std::string::npos);
  nlohmann::json parsed;
  EXPECT_NO_THROW(parsed = nlohmann::json::parse(info.out));
  EXPECT_TRUE(parsed.is_object());
}

// ---- sizes ------------------------------------------------------------------

// A map the size of the depot (604 x 307 pixels at 0.05 m: 30.2 x 15.35 m,
// in double 30.200000000000003 x 15.350000000000001), free inside a wall.
void write_depot_like(const fs::path& dir) {
  fs::create_directories(dir);
  {
    std::ofstream pgm(dir / "depot_like.pgm", std::ios::binary);
    pgm << "P5\n604 307\n255\n";
    for (int y = 0; y < 307; ++y) {
      for (int x = 0; x < 604; ++x) {
        const bool wall = x < 2 || y < 2 || x >= 602 || y >= 305;
        pgm.put(static_cast<char>(wall ? 0 : 254));
      }
    }
  }
  std::ofstream(dir / "depot_like.yaml")
      << "image: depot_like.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
         "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  std::ofstream(dir / "scenario.yaml")
      << "name: depot_like\nmap: {map_yaml: depot_like.yaml}\n"
         "places:\n  a: {x: 3.0, y: 3.0, phi: 0}\n  b: {x: 27.0, y: 12.0, phi: 0}\n"
         "robot: {radius: 0.3, start: {x: 2.0, y: 2.0, phi: 0}}\n"
         "tasks:\n  - {object: box, from: a, to: b}\n"
         "planning: {cell_size_m: 1.0}\n";
}

TEST(Sizes, ValidateAndMapPrintTheDepotSizeWithTheResolutionsDecimals) {
  const Scratch tmp;
  write_depot_like(tmp / "depot");
  const Outcome v = tmp.strata("validate " + quoted(tmp / "depot" / "scenario.yaml"));
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_NE(v.out.find(": depot_like: map 30.2 x 15.35 m (604 x 307 cells, 0.05 m)"),
            std::string::npos)
      << v.out;
  const Outcome m = tmp.strata("map " + quoted(tmp / "depot" / "depot_like.yaml"));
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_NE(m.out.find("grid      604 x 307 cells at 0.05 m = 30.2 m x 15.35 m\n"),
            std::string::npos)
      << m.out;
  const Outcome j = tmp.strata("map --json " + quoted(tmp / "depot" / "depot_like.yaml"));
  ASSERT_EQ(j.exit_code, 0) << j.err;
  EXPECT_NE(j.out.find("\"width_m\": 30.2,"), std::string::npos) << j.out;
  EXPECT_NE(j.out.find("\"height_m\": 15.35,"), std::string::npos) << j.out;
  for (const Outcome* o : {&v, &m, &j}) {
    EXPECT_EQ(o->out.find("0000000"), std::string::npos) << o->out;
  }
}

TEST(Sizes, TheSharedDepotMapPrintsItsSizeWithoutFloatNoise) {
  const fs::path depot = fs::path(STRATA_SOURCE_DIR) / ".." / "shared" / "maps" / "depot.yaml";
  if (!fs::exists(depot)) GTEST_SKIP() << depot << " not found (no ../shared next to the clone)";
  const Scratch tmp;
  const Outcome m = tmp.strata("map " + quoted(depot));
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_NE(m.out.find("= 30.2 m x 15.35 m\n"), std::string::npos) << m.out;
}

// ---- keys without effect, the executive block -------------------------------

TEST(UnusedKeys, ValidateReportsDurationOfAMissionAsUnused) {
  const Scratch tmp;
  const Outcome o = tmp.strata("validate scenarios/kitchen.yaml");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(o.out.rfind("ok: scenarios/kitchen.yaml: kitchen: map 8 x 6 m", 0), 0u) << o.out;
  EXPECT_NE(o.out.find(", 6 tasks, at most 900 s (executive.max_mission_s)\n"), std::string::npos)
      << o.out;
  const std::string want =
      "[warning] scenarios/kitchen.yaml:11:13: duration_s: unused by a mission (run, campaign): "
      "a scenario with tasks runs until they are done or executive.max_mission_s has passed; "
      "duration_s limits a scenario without tasks\n";
  EXPECT_EQ(o.err, want);
}

// A copy of the passage without the lines that start with `drop` (a key of
// the top level must not repeat) and with `extra` appended; `extra_line` is
// the line number `extra` starts on.
fs::path passage_with(const Scratch& tmp, const std::string& extra,
                      const std::vector<std::string>& drop = {}, int* extra_line = nullptr) {
  std::string text = read_file(fs::path(STRATA_SOURCE_DIR) / "tests/data/passage/passage.yaml");
  for (const std::string& d : drop) {
    const auto at = text.find("\n" + d);
    EXPECT_NE(at, std::string::npos) << d;
    if (at != std::string::npos) text.erase(at + 1, text.find('\n', at + 1) - at);
  }
  if (extra_line != nullptr) *extra_line = count_of(text, "\n") + 1;
  const fs::path p = tmp / "passage.yaml";
  std::ofstream(p) << text << extra;
  return p;
}

TEST(UnusedKeys, TheExecutiveBlockOfAScenarioSetsTheMissionLimit) {
  const Scratch tmp;
  const fs::path file = passage_with(tmp, "executive:\n  max_mission_s: 20\n", {"duration_s"});
  const Outcome v = tmp.strata("validate " + quoted(file));
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_EQ(v.err, "");  // no duration_s any more: nothing unused
  EXPECT_NE(v.out.find(", 1 tasks, at most 20 s (executive.max_mission_s)"), std::string::npos)
      << v.out;
  const Outcome r =
      tmp.strata("run " + quoted(file) + " --json --no-figures --out " + quoted(tmp / "r"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_LE(j.at("sim_time_s").get<double>(), 20.0 + 1e-9);
  EXPECT_EQ(j.at("deliveries_done").get<int>(), 0);  // the passage takes longer than 20 s
  // --set still wins over the file.
  const Outcome s = tmp.strata("run " + quoted(file) +
                               " --json --no-figures --set executive.max_mission_s=120 --out " +
                               quoted(tmp / "s"));
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(nlohmann::json::parse(s.out).at("deliveries_done").get<int>(), 1);
}

TEST(UnusedKeys, ABadExecutiveBlockIsOneLineWithItsPosition) {
  const Scratch tmp;
  int line = 0;
  const fs::path file = passage_with(tmp, "executive:\n  max_mision_s: 20\n", {}, &line);
  const Outcome v = tmp.strata("validate " + quoted(file));
  EXPECT_EQ(v.exit_code, 2);
  EXPECT_EQ(v.err, file.string() + ":" + std::to_string(line + 1) +
                       ":3: executive.max_mision_s: unknown key (did you mean 'max_mission_s'?)\n");
  const fs::path range = passage_with(tmp, "executive: {max_mission_s: -1}\n", {}, &line);
  const Outcome r = tmp.strata("run " + quoted(range));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind(
                range.string() + ":" + std::to_string(line) + ":28: executive.max_mission_s: ", 0),
            0u)
      << r.err;
}

TEST(UnusedKeys, AScenarioWithoutTasksUsesDurationNotTheMissionLimit) {
  const Scratch tmp;
  int line = 0;
  const fs::path file =
      passage_with(tmp, "executive: {max_mission_s: 30}\n", {"tasks:", "  - {object: box"}, &line);
  const Outcome v = tmp.strata("validate " + quoted(file));
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_NE(v.out.find(", 0 tasks, 120 s\n"), std::string::npos) << v.out;
  EXPECT_EQ(v.err, "[warning] " + file.string() + ":" + std::to_string(line) +
                       ":28: executive.max_mission_s: unused: a scenario without tasks runs for "
                       "duration_s; max_mission_s limits a mission\n");
}

// ---- PNG maps ---------------------------------------------------------------

TEST(PngMaps, MapReadsAnRgbaPngAndSaysSo) {
  const Scratch tmp;
  std::vector<std::uint8_t> px;
  for (int i = 0; i < 6; ++i) {
    const std::uint8_t v = i < 3 ? 0 : 254;
    px.insert(px.end(), {v, v, v, 255});
  }
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = 3;
  image.height = 2;
  image.format = PNG_FORMAT_RGBA;
  const std::string png = (tmp / "m.png").string();
  ASSERT_NE(png_image_write_to_file(&image, png.c_str(), 0, px.data(), 0, nullptr), 0);
  std::ofstream(tmp / "m.yaml") << "image: m.png\nresolution: 0.05\norigin: [0, 0, 0]\n"
                                   "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const Outcome t = tmp.strata("map " + quoted(tmp / "m.yaml"));
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("image     " + png + " (PNG RGBA, maxval 255)"), std::string::npos) << t.out;
  const Outcome j = tmp.strata("map --json " + quoted(tmp / "m.yaml"));
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const nlohmann::json m = nlohmann::json::parse(j.out);
  EXPECT_EQ(m.at("image_format"), "PNG");
  EXPECT_EQ(m.at("image_color"), "RGBA");
  EXPECT_EQ(m.at("occupied").get<int>(), 3);
  EXPECT_EQ(m.at("free").get<int>(), 3);
}

}  // namespace
