// Missions among a recorded crowd (issue 19): persons that exist for part of
// a mission, drawn nowhere while away, and the seed's moment of the crowd.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "strata/executive/mission.h"
#include "strata/executive/planning_layer.h"
#include "strata/executive/run_json.h"
#include "strata/executive/test/wall_clock.h"

namespace strata {
namespace {

std::string source_path(const std::string& rel) {
  return (std::filesystem::path(STRATA_SOURCE_DIR) / rel).string();
}

using test::strip_wall_times;

TEST(CrowdMission, AbsentPersonsAreInTheSamplesAsNowhereAndTheRunJsonNamesTheStart) {
  const Scenario sc = load_scenario_file(source_path("tests/data/crowd/square.yaml"));
  ASSERT_TRUE(sc.crowd.has_value());
  const MissionResult r = run_mission(sc);
  ASSERT_FALSE(r.person_names.empty());
  ASSERT_TRUE(std::isfinite(r.crowd_start_s));
  // The tracks of the run's four seconds, by name; every sample's entry is
  // finite exactly while the track covers the sample's time.
  const CrowdSpec& crowd = *sc.crowd;
  int away = 0, present = 0;
  for (std::size_t i = 0; i < r.person_names.size(); ++i) {
    const std::string& name = r.person_names[i];
    const int id = std::stoi(name.substr(name.rfind('_') + 1));
    const PedestrianTrack& t = crowd.tracks.tracks[crowd.tracks.index_of(id)];
    const double first = t.first_frame() * 0.4 - r.crowd_start_s;
    const double last = t.last_frame() * 0.4 - r.crowd_start_s;
    for (const TickSample& s : r.samples) {
      ASSERT_EQ(s.persons.size(), r.person_names.size());
      const bool inside = s.time_s >= first - 1e-6 && s.time_s <= last + 1e-6;
      EXPECT_EQ(s.persons[i].allFinite(), inside) << name << " at " << s.time_s;
      ++(inside ? present : away);
    }
  }
  EXPECT_GT(away, 0);
  EXPECT_GT(present, 0);
  const nlohmann::json j = run_json(r);
  EXPECT_EQ(j["persons"].get<std::vector<std::string>>(), r.person_names);
  EXPECT_DOUBLE_EQ(j["crowd_start_s"].get<double>(), r.crowd_start_s);
}

TEST(CrowdMission, SameSeedSameRunAnotherSeedAnotherMomentOfTheCrowd) {
  const Scenario sc = load_scenario_file(source_path("tests/data/crowd/square.yaml"));
  PlanningLayer planning(sc);
  const auto run = [&](std::uint64_t seed) {
    MissionOptions o{.seed = seed, .planning = &planning};
    o.executive.max_mission_s = 4.0;
    nlohmann::json j = run_json(run_mission(sc, o));
    strip_wall_times(j);
    return j;
  };
  const nlohmann::json a = run(11), b = run(11), c = run(12);
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_NE(a["crowd_start_s"], c["crowd_start_s"]);
}

// A plaza of the suite: the robot sets off among the recorded crowd, which
// is there in numbers (ETH hotel: 5.6 persons at once on average).
TEST(CrowdMission, APlazaMissionRunsAmongTheRecordedCrowd) {
  const Scenario sc = load_scenario_file(source_path("scenarios/plaza_hotel.yaml"));
  ASSERT_TRUE(sc.crowd.has_value());
  EXPECT_TRUE(sc.persons.empty());
  MissionOptions o{.seed = 10007};
  o.executive.max_mission_s = 20.0;
  const MissionResult r = run_mission(sc, o);
  const MissionSummary& s = r.summary;
  EXPECT_GT(s.distance_m, 0.5);
  EXPECT_NEAR(s.sim_time_s, 20.0, 1e-9);
  std::size_t most = 0;
  for (const TickSample& t : r.samples) {
    most = std::max<std::size_t>(most, std::count_if(t.persons.begin(), t.persons.end(),
                                                     [](const Vec2& p) { return p.allFinite(); }));
  }
  EXPECT_GE(most, 3u);
  EXPECT_GT(r.person_names.size(), most);  // some come, some go
  EXPECT_EQ(s.collisions_person, s.contacts_robot_on_person + s.contacts_person_on_robot);
  EXPECT_GT(s.mpc_solves, 0);
}

}  // namespace
}  // namespace strata
