// Experience that lasts across missions (issue 12): the delay map's
// estimate, the store round trip, and missions that read and write it.

#include "strata/executive/mission_experience.h"

#include <gtest/gtest.h>

#include <string>

#include "strata/core/error.h"
#include "strata/executive/mission.h"
#include "strata/executive/run_json.h"
#include "strata/executive/test/wall_clock.h"
#include "strata/knowledge/experience_store.h"
#include "strata/knowledge/knowledge_base.h"
#include "strata/planning/abstraction.h"
#include "strata/planning/planner.h"
#include "strata/scenario/scenario.h"

namespace strata {
namespace {

using test::strip_wall_times;

const std::string kPassage = std::string(STRATA_SOURCE_DIR) + "/tests/data/passage/passage.yaml";

MissionOptions passage_options(ExperienceStore* store, bool read_only = false) {
  MissionOptions o;
  o.executive.max_mission_s = 120.0;
  o.record_samples = false;
  o.experience = store;
  o.experience_read_only = read_only;
  return o;
}

// A point inside the passage scenario's map, and one a cell away.
Vec2 inside(const Scenario& sc, double dx = 0.0) {
  const GridOrigin& o = sc.grid.origin();
  return Vec2(o.x + 0.5 * sc.robot.slow_radius_m + dx, o.y + 0.5 * sc.robot.slow_radius_m);
}

TEST(MissionExperience, HeldFractionCostsTheExtraTimePerStep) {
  const Scenario sc = load_scenario_file(kPassage);
  MissionExperience e(nullptr, false, sc);
  const Vec2 p = inside(sc);
  EXPECT_EQ(e.cost_at(p), 0.0);
  // 10 s there, 5 s of it held; the prior is one unhindered primitive of T.
  for (int i = 0; i < 100; ++i) e.observe(p, 0.1, i % 2 == 0);
  const double f = 5.0 / (10.0 + sc.planning.primitive_time_s);
  EXPECT_NEAR(e.cost_at(p), f / (1.0 - f), 1e-9);
  EXPECT_EQ(e.cost_at(inside(sc, 1.5 * sc.robot.slow_radius_m)),
            0.0);  // the next cell knows nothing
  // Always held: the cost of a standing person, no more.
  for (int i = 0; i < 10000; ++i) e.observe(p, 0.1, true);
  EXPECT_DOUBLE_EQ(e.cost_at(p), sc.planning.person_penalty);
  EXPECT_NEAR(e.observed_s(), 1010.0, 1e-6);
}

TEST(MissionExperience, LearnedCostsEnterEveryStepOfThePenalties) {
  const Scenario sc = load_scenario_file(kPassage);
  const Abstraction a(sc.distance_field, sc.robot, AbstractionParams::from(sc.planning),
                      lattice_seeds(sc.robot_start, sc.places));
  MissionExperience e(nullptr, false, sc);
  StepPenalties none;
  e.add_costs(a, 5, none);
  EXPECT_TRUE(none.empty());  // nothing learned: no table
  const Vec2 p = a.state_center(0);
  for (int i = 0; i < 40; ++i) e.observe(p, 0.1, true);
  StepPenalties pen;
  e.add_costs(a, 5, pen);
  ASSERT_EQ(pen.steps(), 5);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(pen.at(k, 0), e.cost_at(p), 1e-6);
}

TEST(MissionExperience, StoreRoundTripAndCorruptBlob) {
  const Scenario sc = load_scenario_file(kPassage);
  ExperienceStore store(":memory:");
  {
    MissionExperience e(&store, true, sc);
    for (int i = 0; i < 30; ++i) e.observe(inside(sc), 0.1, i < 10);
    e.keep_q_table("k", 2, 3, std::vector<double>{-1, -2, -3, -4, -5, -6});
    e.save(nullptr);
  }
  MissionExperience again(&store, true, sc);
  EXPECT_NEAR(
      again.cost_at(inside(sc)),
      [&] {
        const double f = 1.0 / (3.0 + sc.planning.primitive_time_s);
        return f / (1.0 - f);
      }(),
      1e-9);
  EXPECT_EQ(again.q_table("k", 2, 3), (std::vector<double>{-1, -2, -3, -4, -5, -6}));
  EXPECT_TRUE(again.q_table("k", 3, 3).empty());  // another |S|: not this table
  EXPECT_EQ(again.tables_loaded(), 1);

  // A read-only mission's experience writes nothing.
  MissionExperience reader(&store, false, sc);
  for (int i = 0; i < 30; ++i) reader.observe(inside(sc), 0.1, true);
  reader.save(nullptr);
  EXPECT_NEAR(MissionExperience(&store, false, sc).cost_at(inside(sc)), again.cost_at(inside(sc)),
              1e-12);
}

TEST(MissionExperience, ACorruptDelayMapIsRefusedWithTheStoresPath) {
  const Scenario sc = load_scenario_file(kPassage);
  ExperienceStore store(":memory:");
  {
    MissionExperience e(&store, true, sc);
    e.save(nullptr);
  }
  ASSERT_EQ(store.count_blobs(kDelayMapKind), 1);
  // A truncated record in place of the one just written.
  store.exec("UPDATE blobs SET value = X'0102' WHERE kind = 'delay_map'");
  try {
    MissionExperience bad(&store, true, sc);
    FAIL() << "a corrupt delay map was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("corrupt delay map"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(store.path(), 0), 0u) << e.what();
  }
}

// The map of dynamics lasts: a mission starts from the stored sums, and two
// missions that wrote one store concurrently (both started from the same
// map) leave the sum of both of their observations in it.
TEST(MissionExperience, TheFlowMapIsKeptAndConcurrentWritersMergeByAddition) {
  const Scenario sc = load_scenario_file(kPassage);
  ExperienceStore store(":memory:");
  {
    MissionExperience first(&store, true, sc);
    EXPECT_TRUE(first.flow_map().empty());
    for (int i = 0; i < 5; ++i) first.observe_person(Vec2(1.5, 0.5), Vec2(1.2, 0.0), 0.1);
    first.add_person_observation_time(0.5);
    first.save(nullptr);
  }
  MissionExperience a(&store, true, sc), b(&store, true, sc);
  EXPECT_EQ(a.flow_map().count(Vec2(1.5, 0.5)), 5.0);
  for (int i = 0; i < 3; ++i) a.observe_person(Vec2(1.5, 0.5), Vec2(1.0, 0.0), 0.1);
  for (int i = 0; i < 2; ++i) b.observe_person(Vec2(1.5, 0.5), Vec2(-1.0, 0.0), 0.1);
  a.add_person_observation_time(0.3);
  b.add_person_observation_time(0.2);
  EXPECT_EQ(a.flow_map().count(Vec2(1.5, 0.5)), 8.0);
  a.save(nullptr);
  b.save(nullptr);
  const MissionExperience after(&store, false, sc);
  const FlowMap& m = after.flow_map();
  EXPECT_EQ(m.count(Vec2(1.5, 0.5)), 10.0);
  EXPECT_NEAR(m.observed_s(), 1.0, 1e-12);
  const std::vector<FlowDirection> d = m.dominant(Vec2(1.5, 0.5));
  ASSERT_EQ(d.size(), 2u);
  EXPECT_NEAR(d[0].share, 0.8, 1e-12);
  EXPECT_NEAR(d[0].speed_m_s, (5 * 1.2 + 3 * 1.0) / 8.0, 1e-12);
  EXPECT_NEAR(d[1].direction_rad, 3.14159265358979, 1e-9);
  // A read-only mission writes nothing.
  MissionExperience reader(&store, false, sc);
  reader.observe_person(Vec2(1.5, 0.5), Vec2(1.0, 0.0), 0.1);
  reader.save(nullptr);
  EXPECT_EQ(MissionExperience(&store, false, sc).flow_map().count(Vec2(1.5, 0.5)), 10.0);
  // A corrupt stored map is refused with the store's path.
  store.exec("UPDATE blobs SET value = X'464C4D50' WHERE kind = 'flow_map'");
  try {
    MissionExperience bad(&store, true, sc);
    FAIL() << "a corrupt flow map was read";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), store.path() + ": flow map: truncated header (4 bytes)");
  }
}

// Two missions against one store: the second starts from what the first
// learned (its Q-tables, its knowledge base's situations); the same
// missions against a second empty store give the same runs and the same
// store; a read-only mission leaves the store as it was.
TEST(MissionExperience, MissionsReadAndWriteTheStoreDeterministically) {
  const Scenario sc = load_scenario_file(kPassage);
  const auto sequence = [&](ExperienceStore& store) {
    std::vector<std::string> runs;
    for (std::uint64_t seed : {1, 2}) {
      MissionOptions o = passage_options(&store);
      o.seed = seed;
      nlohmann::json j = run_json(run_mission(sc, o));
      strip_wall_times(j);
      runs.push_back(j.dump());
    }
    return runs;
  };
  ExperienceStore a(":memory:"), b(":memory:");
  const std::vector<std::string> ra = sequence(a);
  const std::vector<std::string> rb = sequence(b);
  EXPECT_EQ(ra, rb);
  const nlohmann::json second = nlohmann::json::parse(ra[1]);
  EXPECT_GT(second["summary"]["experience_tables_loaded"].get<int>(), 0);
  if (sc.knowledge_base.enabled) {
    EXPECT_GT(second["summary"]["experience_situations_loaded"].get<int>(), 0);
  }
  EXPECT_GT(second["summary"]["experience_observed_s"].get<double>(), 0.0);
  for (const char* kind : {"q_table", kDelayMapKind}) {
    EXPECT_EQ(a.count_blobs(kind), b.count_blobs(kind)) << kind;
  }
  const auto blob_a = a.get_blob(kMissionSituationsKind, sc.name);
  const auto blob_b = b.get_blob(kMissionSituationsKind, sc.name);
  EXPECT_EQ(blob_a, blob_b);

  // Read-only: the run reads, and the store stays as it was.
  const auto before = a.get_blob(kMissionSituationsKind, sc.name);
  const std::int64_t blobs = a.count_blobs();
  MissionOptions o = passage_options(&a, true);
  o.seed = 3;
  const MissionResult r = run_mission(sc, o);
  EXPECT_GT(r.summary.experience_tables_loaded, 0);
  EXPECT_EQ(a.count_blobs(), blobs);
  EXPECT_EQ(a.get_blob(kMissionSituationsKind, sc.name), before);
}

}  // namespace
}  // namespace strata
