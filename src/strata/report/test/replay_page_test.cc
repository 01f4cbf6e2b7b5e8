// The replay page's data (quantised, delta-coded, columnar) decodes back to
// the mission's values; the page is self-contained; the campaign report
// accepts both forms of the campaign JSON and links only replays that exist.

#include "strata/report/replay_page.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "strata/core/error.h"
#include "strata/report/campaign_report.h"
#include "strata/report/replay_assets.h"
#include "strata/scenario/scenario.h"

namespace strata {
namespace {

// The decoder of replay.js, for the test: running sums of a delta series,
// null resetting it.
std::vector<double> undelta(const nlohmann::json& a, double unit) {
  std::vector<double> out;
  long long prev = 0;
  bool has = false;
  for (const nlohmann::json& v : a) {
    if (v.is_null()) {
      out.push_back(std::nan(""));
      has = false;
      continue;
    }
    prev = has ? prev + v.get<long long>() : v.get<long long>();
    has = true;
    out.push_back(static_cast<double>(prev) * unit);
  }
  return out;
}

MissionResult sample_mission() {
  MissionResult r;
  r.scenario = "kitchen </script><!-- x";
  r.seed = 7;
  r.person_names = {"anna", "ben"};
  r.person_radii = {0.25, 0.3};
  r.robot_radius_m = 0.3;
  r.modes = {"drive", "handle", "wait", "yield", "done"};
  for (int k = 0; k < 5; ++k) {
    TickSample s;
    s.time_s = 0.1 * k;
    s.robot = {1.0 + 0.123 * k, 2.0 - 0.0456 * k, 0.5 - 0.7 * k};
    s.persons = {Vec2(3.0 + 0.01 * k, 1.0), Vec2(4.0, 1.5 - 0.2 * k)};
    if (k == 3) s.persons[1] = Vec2(std::nan(""), std::nan(""));  // out of the scene
    s.mode = k < 3 ? "drive" : "handle";
    s.location = k == 2 ? RobotLocation::kZ2 : RobotLocation::kZ1;
    r.samples.push_back(s);
  }
  MpcSolveRecord m{.time_s = 0.2,
                   .component = "mpc",
                   .solver = "native",
                   .status = "infeasible",
                   .cause = "person",
                   .cause_person = 1,
                   .solve_time_us = 42.37,
                   .iterations = 9,
                   .cost = 1.25,
                   .kb = "warm",
                   .used_fallback = true,
                   .horizon = {}};
  m.horizon.predicted = {Vec2(1.2, 1.9), Vec2(1.3, 1.85), Vec2(1.41, 1.8)};
  m.horizon.reference = {Vec2(1.3, 1.9), Vec2(1.4, 1.9)};
  m.horizon.forbidden = {{.person = 1, .radius_m = 0.7, .centres = {Vec2(4, 1.3), Vec2(4, 1.1)}}};
  r.trace.mpc.push_back(m);
  PlanRecord p;
  p.time_s = 0.0;
  p.trigger = "new_goal";
  p.goal = "table";
  p.status = "ok";
  p.reference = {{1, 2, 0}, {1.1, 2.05, 0.1}};
  p.plan_poses = {{1, 2, 0}, {1.5, 2.5, 0.3}};
  r.trace.plans.push_back(p);
  ForecastRecord f{.time_s = 0.1, .step_s = 0.1, .hypotheses = {}};
  std::vector<Vec2> way;
  for (int j = 0; j <= 30; ++j) way.emplace_back(3.0 + 0.05 * j, 1.0);
  f.hypotheses.push_back({.person = 0, .walking = true, .primary = true, .positions = way});
  r.trace.forecasts.push_back(f);
  r.trace.mode_switches.push_back({.time_s = 0.3,
                                   .from = "drive",
                                   .to = "handle",
                                   .predicate = "goal_reached",
                                   .declared_in = "drive",
                                   .priority = 0,
                                   .values = {{"goal_reached", 1.0}}});
  r.trace.event(0.2, "replan", "mpc_infeasible");
  return r;
}

TEST(ReplayPage, DataDecodesToTheMissionsValues) {
  const Scenario sc = builtin_kitchen();
  const MissionResult r = sample_mission();
  const nlohmann::json d = nlohmann::json::parse(replay_data_json(sc, r));
  const double pos = d["units"]["position_m"].get<double>();
  const double ang = d["units"]["angle_rad"].get<double>();
  const double ms = d["units"]["time_s"].get<double>();
  ASSERT_EQ(d["ticks"]["n"], 5);
  const std::vector<double> t = undelta(d["ticks"]["t"], ms);
  const std::vector<double> x = undelta(d["ticks"]["x"], pos);
  const std::vector<double> y = undelta(d["ticks"]["y"], pos);
  const std::vector<double> phi = undelta(d["ticks"]["phi"], ang);
  for (int k = 0; k < 5; ++k) {
    const TickSample& s = r.samples[static_cast<std::size_t>(k)];
    EXPECT_NEAR(t[k], s.time_s, 0.0005);
    EXPECT_NEAR(x[k], s.robot.x, 0.005);
    EXPECT_NEAR(y[k], s.robot.y, 0.005);
    EXPECT_NEAR(phi[k], s.robot.phi, 0.0005);
  }
  EXPECT_EQ(d["ticks"]["z2"], "00100");
  // Mode spans: drive from tick 0, handle from tick 3 (indices into modes).
  EXPECT_EQ(d["ticks"]["mode_spans"], nlohmann::json::parse("[0,0,3,1]"));
  EXPECT_EQ(d["modes"][0], "drive");
  // A person out of the scene is null there and absolute after it.
  const std::vector<double> by = undelta(d["ticks"]["persons"][1]["y"], pos);
  EXPECT_NEAR(by[2], 1.1, 0.005);
  EXPECT_TRUE(std::isnan(by[3]));
  EXPECT_NEAR(by[4], 0.7, 0.005);

  const nlohmann::json& m = d["mpc"];
  EXPECT_EQ(m["statuses"][m["status"][0].get<int>()], "infeasible");
  EXPECT_EQ(m["kbs"][m["kb"][0].get<int>()], "warm");
  EXPECT_EQ(m["us_tenths"][0], 424);
  EXPECT_EQ(m["iterations"][0], 9);
  EXPECT_EQ(m["fallback"][0], 1);
  EXPECT_EQ(m["predicted"]["n"][0], 3);
  EXPECT_NEAR(undelta(m["predicted"]["x"], pos)[2], 1.41, 0.005);
  EXPECT_EQ(m["forbidden_person"][0], 1);
  EXPECT_EQ(m["forbidden_radius"][0], 70);
  EXPECT_NEAR(undelta(m["forbidden"]["y"], pos)[1], 1.1, 0.005);

  EXPECT_EQ(d["plans"]["sigma"]["n"][0], 2);
  EXPECT_NEAR(undelta(d["plans"]["sigma"]["x"], pos)[1], 1.5, 0.005);
  // Forecasts: 31 positions every 0.1 s thinned to one every 0.5 s: 7 points,
  // the last one the forecast's end.
  EXPECT_EQ(d["forecasts"]["points"]["n"][0], 7);
  EXPECT_NEAR(d["forecasts"]["point_step_s"].get<double>(), 0.5, 1e-9);
  EXPECT_NEAR(undelta(d["forecasts"]["points"]["x"], pos).back(), 4.5, 0.005);
  EXPECT_EQ(d["forecasts"]["flags"][0], 3);
  EXPECT_EQ(d["switches"][0][3], "goal_reached");
  // The map: run lengths cover every cell.
  long long cells = 0;
  for (std::size_t i = 1; i < d["map"]["rle"].size(); i += 2)
    cells += d["map"]["rle"][i].get<long long>();
  EXPECT_EQ(cells, static_cast<long long>(sc.grid.size()));
}

TEST(ReplayPage, PageIsSelfContainedAndItsDataCannotCloseTheScript) {
  const Scenario sc = builtin_kitchen();
  const std::string page = replay_page_html(sc, sample_mission());
  EXPECT_EQ(page.find("/*STRATA_"), std::string::npos);
  EXPECT_EQ(page.find("</script><!--"), std::string::npos);  // the scenario's name is escaped
  EXPECT_NE(page.find("kitchen \\u003c/script>"), std::string::npos);
  EXPECT_NE(page.find(std::string("<title>kitchen &lt;/script&gt;&lt;!-- x seed") + " 7"), std::string::npos);
  // Nothing is loaded from elsewhere.
  EXPECT_EQ(page.find("src="), std::string::npos);
  EXPECT_EQ(page.find("http://"), std::string::npos);
  EXPECT_EQ(page.find("https://"), std::string::npos);
  EXPECT_NE(page.find("window.strataReplay"), std::string::npos);
}

TEST(ReplayPage, FillPageNeedsEveryMarkerOnce) {
  EXPECT_EQ(fill_page("a X b Y c", {{"Y", "2"}, {"X", "1"}}), "a 1 b 2 c");
  EXPECT_THROW(fill_page("a X b X", {{"X", "1"}}), std::logic_error);
  EXPECT_THROW(fill_page("a b", {{"X", "1"}}), std::logic_error);
  EXPECT_EQ(script_safe_json(R"({"a":"</script>"})"), R"({"a":"\u003c/script>"})");
  EXPECT_EQ(escape_html("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
}

class CampaignReport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        std::filesystem::temp_directory_path() /
        ("strata_report_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  void touch(const std::filesystem::path& rel) {
    std::filesystem::create_directories((dir_ / rel).parent_path());
    std::ofstream(dir_ / rel) << "<!doctype html>";
  }
  // The data object embedded in the page.
  static nlohmann::json data_of(const std::string& page) {
    const std::string open = "<script type=\"application/json\" id=\"strata-data\">";
    const std::size_t a = page.find(open);
    const std::size_t b = page.find("</script>", a);
    return nlohmann::json::parse(page.substr(a + open.size(), b - a - open.size()));
  }
  std::filesystem::path dir_;
};

TEST_F(CampaignReport, TodaysFormLinksSeedFolders) {
  touch("seed-1/replay.html");
  const nlohmann::json c = nlohmann::json::parse(R"({"episodes": 2, "success_rate": 0.5,
      "per_seed": [{"seed": 1, "success": true, "min_clearance_m": 0.4},
                   {"seed": 2, "success": false, "min_clearance_m": -0.02}]})");
  write_campaign_report(dir_, c);
  std::ifstream in(dir_ / "report.html");
  const std::string page((std::istreambuf_iterator<char>(in)), {});
  const nlohmann::json d = data_of(page);
  ASSERT_EQ(d["scenarios"].size(), 1u);
  EXPECT_EQ(d["scenarios"][0]["metrics"]["success_rate"], 0.5);
  EXPECT_FALSE(d["scenarios"][0]["metrics"].contains("per_seed"));
  EXPECT_EQ(d["scenarios"][0]["per_seed"][0]["href"], "seed-1/replay.html");
  EXPECT_EQ(d["scenarios"][0]["per_seed"][1]["href"], "");  // no run folder: no link
}

TEST_F(CampaignReport, ScenariosFormLinksScenarioFolders) {
  touch("kitchen/seed-3/replay.html");
  touch("corridor/seed-3/replay.html");
  const nlohmann::json c = nlohmann::json::parse(R"({"success_rate": 0.5,
      "scenarios": [
        {"name": "kitchen", "file": "scenarios/kitchen.yaml", "person_model": "route",
         "success_rate": 1.0, "per_seed": [{"seed": 3, "success": true}]},
        {"name": "corridor", "file": "scenarios/corridor.yaml", "success_rate": 0.0,
         "per_seed": [{"seed": 3, "success": false}]}],
      "totals": {"success_rate": 0.5, "episodes": 2}})");
  const nlohmann::json d = data_of(campaign_report_html(dir_, c));
  ASSERT_EQ(d["scenarios"].size(), 2u);
  EXPECT_EQ(d["scenarios"][0]["per_seed"][0]["href"], "kitchen/seed-3/replay.html");
  EXPECT_EQ(d["scenarios"][1]["per_seed"][0]["href"], "corridor/seed-3/replay.html");
  EXPECT_EQ(d["scenarios"][0]["person_model"], "route");
  EXPECT_EQ(d["totals"]["episodes"], 2);
}

TEST_F(CampaignReport, RejectsJsonWithoutMissions) {
  EXPECT_THROW(campaign_report_html(dir_, nlohmann::json::object()), InputError);
}

}  // namespace
}  // namespace strata
