// The scenario suite in scenarios/ (issue 13): every file validates and its
// mission runs, with its own persons and with social-force persons (a
// plaza's recorded crowd, issue 19, replays its tracks either way, so it runs
// once).

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "strata/executive/mission.h"
#include "strata/executive/planning_layer.h"
#include "strata/scenario/scenario.h"

namespace strata {
namespace {

// GCC 12 warns (-Warray-bounds, falsely) on a string literal appended to a
// temporary string here; a path avoids it.
std::string scenario_path(const std::string& name) {
  return (std::filesystem::path(STRATA_SOURCE_DIR) / "scenarios" / (name + ".yaml")).string();
}

class ScenarioSuite : public ::testing::TestWithParam<std::string> {};

TEST_P(ScenarioSuite, ValidatesAndItsMissionRuns) {
  Scenario sc = load_scenario_file(scenario_path(GetParam()));
  EXPECT_EQ(sc.name, GetParam());
  EXPECT_TRUE(sc.warnings.empty());
  ASSERT_FALSE(sc.tasks.empty());
  ASSERT_TRUE(!sc.persons.empty() || sc.crowd.has_value());
  PlanningLayer planning(sc);  // Σ once for both runs (the same map and robot)
  for (const char* model : {"", "social_force"}) {
    if (sc.persons.empty() && *model != '\0') continue;
    Scenario run = sc;
    if (*model != '\0') {
      for (PersonSpec& p : run.persons) p.model = model;
    }
    MissionOptions opt{.seed = 10001, .planning = &planning, .record_samples = false};
    // Half a minute of the mission: enough to drive and meet the persons.
    opt.executive.max_mission_s = 30.0;
    const MissionResult r = run_mission(run, opt);
    const MissionSummary& s = r.summary;
    EXPECT_GT(s.sim_time_s, 0.0) << model;
    EXPECT_LE(s.sim_time_s, 30.0 + 1e-9) << model;
    EXPECT_GT(s.distance_m, 0.1) << model;  // the robot set off
    EXPECT_EQ(s.deliveries_total, static_cast<int>(sc.tasks.size()));
    EXPECT_EQ(s.collisions_person, s.contacts_robot_on_person + s.contacts_person_on_robot);
    EXPECT_LE(s.intimate_intrusion_s, s.personal_intrusion_s + 1e-12);
    EXPECT_LE(s.freezing_s, s.sim_time_s + 1e-9);
    EXPECT_TRUE(std::isfinite(s.min_person_clearance_m));
  }
}

INSTANTIATE_TEST_SUITE_P(Scenarios, ScenarioSuite,
                         ::testing::Values("kitchen", "kitchen_busy", "kitchen_rush",
                                           "kitchen_workspot", "corridor", "depot", "plaza_hotel",
                                           "plaza_zara"));

// Every scenario file in scenarios/ is in the suite above (a new one must be
// added there, and so runs in the suite's tests).
TEST(ScenarioSuite, ListsEveryScenarioFile) {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(
           std::filesystem::path(STRATA_SOURCE_DIR) / "scenarios")) {
    if (e.path().extension() == ".yaml") files.push_back(e.path().stem().string());
  }
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"corridor", "depot", "kitchen", "kitchen_busy",
                                             "kitchen_rush", "kitchen_workspot", "plaza_hotel",
                                             "plaza_zara"}));
}

// The plazas' places lie on opposite sides of the recorded crowd's main flow:
// the straight line between them crosses the ways of most of its persons.
TEST(ScenarioSuite, ThePlazasPlacesLieOnOppositeSidesOfTheMainFlow) {
  for (const char* name : {"plaza_hotel", "plaza_zara"}) {
    const Scenario sc = load_scenario_file(scenario_path(name));
    ASSERT_TRUE(sc.crowd.has_value()) << name;
    ASSERT_EQ(sc.places.size(), 2u) << name;
    const Vec2 a = sc.places[0].approach.position(), b = sc.places[1].approach.position();
    const Vec2 n(-(b - a).y(), (b - a).x());  // normal of the line between the places
    int crossing = 0, tracks = 0;
    for (const PedestrianTrack* t : sc.crowd->selected()) {
      const Vec2 p = sc.crowd->transform.apply(t->positions.front());
      const Vec2 q = sc.crowd->transform.apply(t->positions.back());
      if ((q - p).norm() < 2.0) continue;  // standing, not walking through
      ++tracks;
      const bool sides = (p - a).dot(n) * (q - a).dot(n) < 0.0;  // across the line's side
      crossing += sides ? 1 : 0;
    }
    EXPECT_GT(crossing, tracks / 2) << name << ": " << crossing << " of " << tracks;
  }
}

// The workspot kitchen keeps its promise: a person's way passes within 0.8 m
// of a place's pose.
TEST(ScenarioSuite, TheWorkspotKitchenHasAWayWithin08MetresOfAWorkSpot) {
  const Scenario sc = load_scenario_file(scenario_path("kitchen_workspot"));
  double nearest = 1e9;
  for (const PersonSpec& p : sc.persons) {
    const std::size_t n = p.route.size();
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2 a = p.route[k], b = p.route[(k + 1) % n];
      for (const PlaceSpec& place : sc.places) {
        const Vec2 q = place.approach.position();
        const double t = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        nearest = std::min(nearest, (a + (b - a) * t - q).norm());
      }
    }
  }
  EXPECT_LT(nearest, 0.8);
}

// One source of the mode switch diagram: the built-in kitchen's. A scenario
// that needs another diagram writes its own; a copy of the kitchen's would
// drift from it unnoticed, so none is allowed, and the kitchen variants run
// the kitchen's diagram by having none.
TEST(ScenarioSuite, TheKitchensModeDiagramHasOneSource) {
  const Scenario kitchen = builtin_kitchen();
  ASSERT_TRUE(kitchen.adaptation.IsDefined());
  const std::string source = YAML::Dump(kitchen.adaptation);
  for (const auto& entry : std::filesystem::directory_iterator(
           std::filesystem::path(STRATA_SOURCE_DIR) / "scenarios")) {
    if (entry.path().extension() != ".yaml" || entry.path().stem() == "kitchen") continue;
    const Scenario sc = load_scenario_file(entry.path().string());
    if (!sc.adaptation.IsDefined() || sc.adaptation.IsNull()) continue;
    EXPECT_NE(YAML::Dump(sc.adaptation), source)
        << entry.path() << " copies the kitchen's diagram: drop its adaptation: block";
  }
  for (const char* variant : {"kitchen_busy", "kitchen_rush", "kitchen_workspot"}) {
    const Scenario sc = load_scenario_file(scenario_path(variant));
    EXPECT_FALSE(sc.adaptation.IsDefined() && !sc.adaptation.IsNull()) << variant;
  }
}

}  // namespace
}  // namespace strata
