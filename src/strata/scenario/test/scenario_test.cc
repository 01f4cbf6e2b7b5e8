#include "strata/scenario/scenario.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>
#include <typeinfo>
#include <vector>

#include "strata/core/rng.h"
#include "strata/world/connectivity.h"

namespace strata {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    load_scenario_text(yaml, "s.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// A small valid scenario that the tests below break one key at a time.
const char* kRoom = R"(name: room
map:
  size: [4.0, 3.0]
  resolution: 0.05
  shapes:
    - {name: block, type: rectangle, center: [2.0, 1.5], size: [0.4, 3.0]}
places:
  left: {x: 1.0, y: 1.5, phi: 0}
robot:
  start: {x: 0.7, y: 0.7, yaw: 0}
)";

TEST(Scenario, BuiltinKitchenLoads) {
  const Scenario s = builtin_kitchen();
  EXPECT_EQ(s.name, "kitchen");
  EXPECT_EQ(s.source, "<builtin kitchen>");
  EXPECT_EQ(s.grid.width(), 160);
  EXPECT_EQ(s.grid.height(), 120);
  EXPECT_EQ(s.persons.size(), 2u);
  ASSERT_NE(s.find_place("kitchenette"), nullptr);
  ASSERT_NE(s.find_place("table"), nullptr);
  ASSERT_NE(s.find_place("fridge"), nullptr);
  EXPECT_EQ(s.find_place("garage"), nullptr);
  for (const TaskSpec& t : s.tasks) {
    EXPECT_NE(s.find_place(t.from), nullptr);
    EXPECT_NE(s.find_place(t.to), nullptr);
  }
  EXPECT_DOUBLE_EQ(s.control.dt_s, 0.1);
  EXPECT_EQ(s.control.horizon, 10);
  EXPECT_EQ(scenario_summary(s).rfind("kitchen: map 8 x 6 m (160 x 120 cells, 0.05 m)", 0), 0u);
  // The border walls are real obstacles.
  EXPECT_EQ(s.grid.state_at(Vec2(0.02, 3.0)), CellState::kOccupied);
  EXPECT_EQ(s.grid.state_at(Vec2(3.5, 2.8)), CellState::kOccupied);  // the table
  EXPECT_EQ(s.grid.state_at(Vec2(3.5, 4.2)), CellState::kFree);
}

// A key that does nothing in a mission is listed where it is written.
TEST(Scenario, DurationOfAScenarioWithTasksIsListedAsUnused) {
  const Scenario kitchen = builtin_kitchen();
  ASSERT_EQ(kitchen.unused.size(), 1u);
  EXPECT_EQ(kitchen.unused[0].rfind("<builtin kitchen>:11:13: duration_s: unused by a mission", 0),
            0u)
      << kitchen.unused[0];
  // Without tasks duration_s is the limit, so it is not unused.
  const Scenario room = load_scenario_text(std::string(kRoom) + "duration_s: 30\n", "s.yaml");
  EXPECT_TRUE(room.unused.empty());
  EXPECT_EQ(scenario_summary(room).substr(scenario_summary(room).size() - 15), ", 0 tasks, 30 s");
  // ... but a mission limit in the executive block is.
  const Scenario limit =
      load_scenario_text(std::string(kRoom) + "executive: {max_mission_s: 30}\n", "s.yaml");
  ASSERT_EQ(limit.unused.size(), 1u);
  EXPECT_EQ(limit.unused[0].rfind("s.yaml:11:28: executive.max_mission_s: unused", 0), 0u)
      << limit.unused[0];
  EXPECT_TRUE(limit.executive.IsMap());
  EXPECT_EQ(error_of(std::string(kRoom) + "executive: 3\n")
                .rfind("s.yaml:11:12: executive: expected a map, got ", 0),
            0u);
}

// Map sizes print with the decimals of the resolution: a depot-sized grid
// (604 x 307 cells at 0.05 m) is 30.2 x 15.35 m, not 30.200000000000003 x
// 15.350000000000001 m.
TEST(Scenario, SummaryPrintsMapSizesWithoutFloatNoise) {
  Scenario s = load_scenario_text(kRoom, "s.yaml");
  s.grid = OccupancyGrid(604, 307, 0.05);
  ASSERT_NE(s.grid.width_m(), 30.2);
  EXPECT_EQ(scenario_summary(s).rfind("room: map 30.2 x 15.35 m (604 x 307 cells, 0.05 m)", 0), 0u)
      << scenario_summary(s);
}

TEST(Scenario, FileLoadsTheSameAsTheEmbeddedText) {
  const Scenario a = load_scenario_file(std::string(STRATA_SOURCE_DIR) + "/scenarios/kitchen.yaml");
  const Scenario b = builtin_kitchen();
  EXPECT_EQ(a.grid.cells(), b.grid.cells());
  EXPECT_EQ(a.places.size(), b.places.size());
}

TEST(Scenario, HeadingsAsPhiOrYaw) {
  const Scenario s = load_scenario_text(kRoom, "s.yaml");
  EXPECT_DOUBLE_EQ(s.robot_start.phi, std::numbers::pi / 2);  // yaw 0 faces +x
  EXPECT_DOUBLE_EQ(s.find_place("left")->approach.phi, 0.0);
  EXPECT_DOUBLE_EQ(s.duration_s, 60.0);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.shapes.size(), 5u);  // four border walls and the block
}

TEST(Scenario, ReportsProblemsOnOneLineWithPosition) {
  std::string bad = kRoom;
  bad.replace(bad.find("robot:\n"), 7, "robot:\n  radiu: 0.3\n");
  EXPECT_EQ(error_of(bad), "s.yaml:10:3: robot.radiu: unknown key (did you mean 'radius'?)");

  bad = kRoom;
  bad.replace(bad.find("left: {x: 1.0"), 13, "left: {x: 3.0");
  EXPECT_EQ(error_of(bad),
            "s.yaml:8:9: places.left: unreachable from the robot's start (0.70, 0.70): no free "
            "path for a disc of radius 0.3 m");

  bad = kRoom;
  bad.replace(bad.find("x: 0.7"), 6, "x: 2.0");
  EXPECT_EQ(
      error_of(bad).rfind("s.yaml:10:10: robot.start: the robot's start (radius 0.3 m) at (2.00, "
                          "0.70) overlaps an obstacle",
                          0),
      0u);

  bad = std::string(kRoom) + "tasks:\n  - {object: cup, from: left, to: lft}\n";
  EXPECT_EQ(error_of(bad), "s.yaml:12:35: tasks[0].to: unknown place 'lft' (did you mean 'left'?)");

  bad = kRoom;
  bad.replace(bad.find("size: [4.0, 3.0]\n  resolution: 0.05"), 35,
              "size: [900, 800]\n  resolution: 0.01");
  EXPECT_EQ(error_of(bad),
            "s.yaml:3:9: map.size: 90000 x 80000 cells at resolution 0.01 m exceed the "
            "cap (20000 per side, 67108864 in all)");
}

// The acceleration limits: a PMB2 base by default, a positive number, or
// .inf for the paper's robot that changes its input at once.
TEST(Scenario, RobotAccelerationLimits) {
  const Scenario plain = load_scenario_text(kRoom, "s.yaml");
  // The default is the paper's robot (hybrid/robot.h says why).
  EXPECT_TRUE(std::isinf(plain.robot.accel_limit_m_s2));
  EXPECT_TRUE(std::isinf(plain.robot.turn_accel_limit_rad_s2));
  std::string text = kRoom;
  text.replace(text.find("robot:\n"), 7, "robot:\n  accel_limit: 0.5\n  turn_accel_limit: .inf\n");
  const Scenario s = load_scenario_text(text, "s.yaml");
  EXPECT_DOUBLE_EQ(s.robot.accel_limit_m_s2, 0.5);
  EXPECT_TRUE(std::isinf(s.robot.turn_accel_limit_rad_s2));
  EXPECT_TRUE(s.robot.has_rate_limit());
  for (const char* bad : {"0", "-1.5", "-.inf", ".nan", "\".inf\"", "fast"}) {
    text = kRoom;
    text.replace(text.find("robot:\n"), 7, std::string("robot:\n  accel_limit: ") + bad + "\n");
    const std::string e = error_of(text);
    EXPECT_EQ(e.rfind("s.yaml:10:16: robot.accel_limit: ", 0), 0u) << bad << ": " << e;
  }
}

TEST(Scenario, MissingFileAndMapFile) {
  try {
    load_scenario_file("no/such/file.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "no/such/file.yaml: cannot open file");
  }
  const std::string ros =
      "name: r\nmap: {map_yaml: nowhere.yaml}\nplaces: {a: {x: 1, y: 1, phi: 0}}\n"
      "robot: {start: {x: 1, y: 1, phi: 0}}\n";
  EXPECT_EQ(error_of(ros), "s.yaml:2:17: map.map_yaml: map file not found: 'nowhere.yaml'");
}

}  // namespace
}  // namespace strata

namespace strata {
namespace {

// Mutated versions of the kitchen either load or fail with an InputError;
// no other exception (a yaml-cpp one, say) may leak out of the loader.
TEST(Scenario, MutatedFilesLoadOrThrowInputErrorOnly) {
  const std::string original(builtin_kitchen_yaml());
  const std::vector<std::string> junk = {".nan",
                                         "-1",
                                         "[",
                                         "]",
                                         "{a: b}",
                                         "1e308",
                                         "''",
                                         "0",
                                         "[1, 2, 3]",
                                         ":",
                                         "- x",
                                         "~",
                                         "!!str 4",
                                         "&a",
                                         "*a",
                                         "-.inf",
                                         "99999999999999999999",
                                         "\"",
                                         "\t"};
  Rng rng(2024);
  int loaded = 0, rejected = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::string text = original;
    const int edits = 1 + static_cast<int>(rng.uniform_index(3));
    for (int e = 0; e < edits; ++e) {
      const std::size_t pos = rng.uniform_index(text.size());
      switch (rng.uniform_index(3)) {
        case 0:  // delete a few characters
          text.erase(pos, 1 + rng.uniform_index(8));
          break;
        case 1:  // insert junk
          text.insert(pos, junk[rng.uniform_index(junk.size())]);
          break;
        default: {  // replace a value token after a ':'
          const std::size_t colon = text.find(": ", pos);
          if (colon == std::string::npos) break;
          const std::size_t end = text.find_first_of(",}\n", colon + 2);
          text.replace(colon + 2, end == std::string::npos ? 0 : end - colon - 2,
                       junk[rng.uniform_index(junk.size())]);
        }
      }
    }
    try {
      load_scenario_text(text, "fuzz.yaml");
      ++loaded;
    } catch (const InputError& e) {
      ++rejected;
      const std::string what = e.what();
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      EXPECT_EQ(what.rfind("fuzz.yaml:", 0), 0u) << what;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "unexpected " << typeid(e).name() << ": " << e.what() << "\n--- input:\n"
                    << text;
    }
  }
  EXPECT_GT(rejected, 200);
  EXPECT_GT(loaded, 0);
}

}  // namespace
}  // namespace strata

namespace strata {
namespace {

// A scenario on a ROS map_server map: a 4 m x 3 m room (0.1 m cells) with a
// wall at x = 2 m that has a door unless `closed`.
std::filesystem::path write_ros_room(const std::filesystem::path& dir, bool closed) {
  std::filesystem::create_directories(dir / "maps");
  std::ofstream pgm(dir / "maps" / "room.pgm");
  pgm << "P2\n# a room\n40 30\n255\n";
  for (int row = 0; row < 30; ++row) {  // row 0 is the top of the image
    for (int col = 0; col < 40; ++col) {
      const bool border = row == 0 || row == 29 || col == 0 || col == 39;
      const bool wall = col == 20 && (closed || row < 10 || row > 20);
      const bool unexplored = col >= 30 && row >= 25;  // the lower right corner
      pgm << ((border || wall) ? 0 : unexplored ? 205 : 254) << (col == 39 ? "\n" : " ");
    }
  }
  std::ofstream(dir / "maps" / "room.yaml")
      << "image: room.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
         "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const std::filesystem::path scenario = dir / "scenario.yaml";
  std::ofstream(scenario) << "name: ros_room\nmap: {map_yaml: maps/room.yaml}\n"
                             "places:\n  far: {x: 3.2, y: 1.5, phi: 0}\n"
                             "robot: {radius: 0.25, start: {x: 0.8, y: 1.5, phi: 0}}\n";
  return scenario;
}

TEST(Scenario, RosMapIsResolvedRelativeToTheScenarioFile) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("strata_scenario_ros_" + std::to_string(::getpid()));
  const std::filesystem::path open_room = write_ros_room(dir / "open", false);
  const Scenario s = load_scenario_file(open_room.string());
  EXPECT_EQ(s.grid.width(), 40);
  EXPECT_EQ(s.grid.height(), 30);
  EXPECT_EQ(s.grid.state_at(Vec2(2.05, 0.5)), CellState::kOccupied);
  EXPECT_EQ(s.grid.state_at(Vec2(2.05, 1.5)), CellState::kFree);
  EXPECT_TRUE(s.shapes.empty());
  EXPECT_NE(s.map_yaml_path.find("maps/room.yaml"), std::string::npos);
  EXPECT_TRUE(s.warnings.empty());

  EXPECT_EQ(s.grid.state_at(Vec2(3.5, 0.2)), CellState::kUnknown);

  // A map_server key the loader does not know is ignored, as map_server
  // does, and said: `mod: scale` would otherwise read the map as trinary.
  {
    std::ofstream(dir / "open" / "maps" / "room.yaml", std::ios::app) << "mod: scale\n";
    const Scenario typo = load_scenario_file(open_room.string());
    ASSERT_EQ(typo.warnings.size(), 1u);
    EXPECT_NE(typo.warnings[0].find("mod: not a map_server key, ignored (did you mean 'mode'?)"),
              std::string::npos)
        << typo.warnings[0];
  }

  std::string text;
  {
    std::ifstream in(open_room);
    std::getline(in, text, '\0');
  }
  const std::string::size_type at = text.find("x: 3.2, y: 1.5");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 14, "x: 3.5, y: 0.2");
  std::ofstream(open_room) << text;
  try {
    load_scenario_file(open_room.string());
    ADD_FAILURE() << "a place in unknown space was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              open_room.string() +
                  ":4:8: places.far: the robot at (3.50, 0.20) lies in unknown (unexplored) space "
                  "of the map");
  }

  const std::filesystem::path closed_room = write_ros_room(dir / "closed", true);
  try {
    load_scenario_file(closed_room.string());
    ADD_FAILURE() << "the place behind the closed wall was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), closed_room.string() +
                                         ":4:8: places.far: unreachable from the robot's start "
                                         "(0.80, 1.50): no free path for a disc of radius 0.25 m");
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace strata

namespace strata {
namespace {

// The kitchen keeps its passages at least 1.2 m wide: a disc of radius 0.6 m
// gets from the dock to a point just behind every approach pose (backed off
// 0.35 m from the furniture the pose faces).
TEST(Scenario, KitchenPassagesAreAtLeast1_2mWide) {
  const Scenario s = builtin_kitchen();
  const PlaceSpec* dock = s.find_place("dock");
  ASSERT_NE(dock, nullptr);
  const ReachableSet wide = reachable_cells(s.distance_field, dock->approach.position(), 0.6);
  ASSERT_TRUE(wide.start_fits());
  for (const PlaceSpec& p : s.places) {
    const Vec2 facing(std::sin(p.approach.phi), std::cos(p.approach.phi));
    const Vec2 behind = p.approach.position() - 0.35 * facing;
    EXPECT_TRUE(wide.contains(behind)) << p.name << " at " << behind.transpose();
  }
}

}  // namespace
}  // namespace strata

namespace strata {
namespace {

// Issue 19: a crowd: block, its tracks relative to the scenario file.
TEST(ScenarioCrowd, TheBlockLoadsTheTracksTransformAndSelection) {
  const std::string dir = std::string(STRATA_SOURCE_DIR) + "/tests/data/crowd";
  const Scenario all = load_scenario_file(dir + "/square.yaml");
  ASSERT_TRUE(all.crowd.has_value());
  const CrowdSpec& c = *all.crowd;
  EXPECT_EQ(c.tracks.tracks.size(), 3u);
  EXPECT_EQ(c.selected().size(), 3u);
  EXPECT_DOUBLE_EQ(c.tracks.frame_s, 0.4);
  EXPECT_DOUBLE_EQ(c.first_s(), 0.0);
  EXPECT_DOUBLE_EQ(c.last_s(), 8.0);
  EXPECT_FALSE(c.start_s.has_value());
  EXPECT_EQ(c.person_name(7), "square_7");
  EXPECT_EQ(c.transform.apply(Vec2(0.5, 1.0)), Vec2(1.5, 2.0));
  EXPECT_NE(scenario_summary(all).find("a crowd of 3 recorded persons (8.0 s)"), std::string::npos);

  std::ifstream in(dir + "/square.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "  transform: {x: 1.0, y: 1.0, theta: 0.0}\n";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(),
               "  transform: {x: 6.0, y: 0.0, theta: 1.5707963267948966}\n"
               "  start_s: 2.4\n  ids: [7, 2]\n  radius: 0.3\n");
  text.replace(text.find("tracks: square.csv"), 18, "tracks: " + dir + "/square.csv");
  const Scenario some = load_scenario_text(text, "some.yaml");
  const CrowdSpec& s = *some.crowd;
  EXPECT_EQ(s.start_s, 2.4);
  EXPECT_EQ(s.ids, (std::vector<int>{7, 2}));
  ASSERT_EQ(s.selected().size(), 2u);
  EXPECT_EQ(s.selected()[0]->id, 2);  // in id order
  EXPECT_DOUBLE_EQ(s.radius_m, 0.3);
  // A quarter turn: the scene's (1, 0) is the world's (6, 1).
  EXPECT_LT((s.transform.apply(Vec2(1.0, 0.0)) - Vec2(6.0, 1.0)).norm(), 1e-12);

  // The replay from 2.4 s: the tracks of [2.4, 2.4 + 3] s in the run's time.
  const std::vector<PersonParams> p = crowd_persons(s, 2.4, 3.0);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].name, "square_2");
  EXPECT_EQ(p[0].model, kRecordedPersonModel);
  EXPECT_DOUBLE_EQ(p[0].radius_m, 0.3);
  EXPECT_NEAR(p[0].recording.times_s.front(), 2.0 - 2.4, 1e-12);
  EXPECT_NEAR(p[1].recording.times_s.front(), 4.8 - 2.4, 1e-12);
  EXPECT_NEAR(p[0].speed_max_m_s, 3.0 / 4.0, 1e-9);      // 3 m in 4 s, standing at the end
  EXPECT_TRUE(crowd_persons(s, 2.4, 2.0).size() == 1u);  // person 7 comes after 4.4 s
  // The file's start is every run's; without it the draw stays in the recording.
  EXPECT_EQ(draw_crowd_start_s(s, 3.0, Rng(1)), 2.4);
  const double drawn = draw_crowd_start_s(c, 3.0, Rng(1));
  EXPECT_GE(drawn, 0.0);
  EXPECT_LE(drawn, 5.0);
  EXPECT_EQ(drawn, draw_crowd_start_s(c, 3.0, Rng(1)));
  EXPECT_NE(drawn, draw_crowd_start_s(c, 3.0, Rng(2)));
}

}  // namespace
}  // namespace strata
