#include "strata/executive/simulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <sstream>
#include <string>

#include "strata/executive/trajectory_csv.h"

namespace strata {
namespace {

// A corridor where one person walks straight through the robot's slow circle.
const char* kCorridor = R"(name: corridor
map: {size: [10.0, 3.0], resolution: 0.1, border_walls: 0.1}
places: {end: {x: 9.0, y: 1.5, phi: 0}}
robot: {radius: 0.3, slow_radius: 1.0, start: {x: 5.0, y: 0.6, phi: 0}}
persons:
  - {name: walker, route: [[1.0, 1.5], [9.0, 1.5]], loop: false, speed: [1.0, 1.0],
     dwell: [0.0, 0.0], skip_probability: 0, turn_back_probability: 0, pace_change_mean_s: 0}
)";

std::string run_csv(const Scenario& s, std::uint64_t seed, int steps) {
  WorldSimulator sim(s, seed);
  std::ostringstream out;
  TrajectoryCsvWriter csv(out, sim);
  csv.write_row(sim);
  for (int k = 0; k < steps; ++k) {
    sim.step(RobotInput::Zero());
    csv.write_row(sim);
  }
  return out.str();
}

TEST(WorldSimulator, RobotEntersZ2WhileThePersonPassesAndStandsStill) {
  const Scenario s = load_scenario_text(kCorridor, "corridor.yaml");
  WorldSimulator sim(s, 1);
  EXPECT_EQ(sim.robot_location(), RobotLocation::kZ1);
  int z2_steps = 0;
  for (int k = 0; k < 120; ++k) {
    const Vec2 person_before = sim.person_positions()[0];
    sim.step(RobotInput::Zero());
    const bool near = (person_before - Vec2(5.0, 0.6)).norm() < 1.0;
    // The location after a step is decided by the guard at t_k (the persons' positions then).
    EXPECT_EQ(sim.robot_location(), near ? RobotLocation::kZ2 : RobotLocation::kZ1) << "step " << k;
    z2_steps += sim.robot_location() == RobotLocation::kZ2;
  }
  // The walker crosses the 2·sqrt(1 − 0.9²) ≈ 0.87 m chord at 1 m/s: 8 or 9 steps.
  EXPECT_GE(z2_steps, 8);
  EXPECT_LE(z2_steps, 9);
  EXPECT_EQ(sim.robot_pose().x, 5.0);
  EXPECT_EQ(sim.robot_pose().y, 0.6);
  EXPECT_DOUBLE_EQ(sim.time_s(), 12.0);
}

// The base follows a command only as fast as its acceleration limits let it:
// from rest, full speed comes after 1 s (1 m/s², the PMB2's), a stop too; with
// infinite limits it is at once (the paper's robot).
TEST(WorldSimulator, TheRobotAcceleratesAndBrakesAtItsLimits) {
  Scenario s = load_scenario_text(kCorridor, "corridor.yaml");
  s.persons.clear();
  s.robot.accel_limit_m_s2 = kPmb2AccelLimitMS2;
  s.robot.turn_accel_limit_rad_s2 = kPmb2TurnAccelLimitRadS2;
  WorldSimulator sim(s, 1);
  EXPECT_EQ(sim.robot_input(), RobotInput::Zero());
  const double dv = s.robot.accel_limit_m_s2 * sim.dt_s();
  for (int k = 1; k <= 12; ++k) {
    sim.step(RobotInput(1.0, 0.0));
    EXPECT_NEAR(sim.robot_input()[0], std::min(1.0, k * dv), 1e-12) << k;
  }
  const double x_before = sim.robot_pose().y;
  sim.step(RobotInput::Zero());  // a stop command: still 0.9 m/s for this step
  EXPECT_NEAR(sim.robot_input()[0], 1.0 - dv, 1e-12);
  EXPECT_NEAR(sim.robot_pose().y - x_before, (1.0 - dv) * sim.dt_s(), 1e-12);
  sim.step(RobotInput(0.0, 1.0));
  EXPECT_NEAR(sim.robot_input()[1], s.robot.turn_accel_limit_rad_s2 * sim.dt_s(), 1e-12);

  s.robot.accel_limit_m_s2 = s.robot.turn_accel_limit_rad_s2 =
      std::numeric_limits<double>::infinity();
  WorldSimulator paper(s, 1);
  paper.step(RobotInput(1.0, 0.5));
  EXPECT_EQ(paper.robot_input(), RobotInput(1.0, 0.5));
  paper.step(RobotInput(-5.0, 0.0));  // clamped to the bounds only
  EXPECT_EQ(paper.robot_input(), RobotInput(s.robot.speed_min_m_s, 0.0));
}

TEST(WorldSimulator, SameSeedGivesByteIdenticalCsvAndAnotherSeedDiffers) {
  const Scenario s = builtin_kitchen();
  const std::string a = run_csv(s, 7, 300);
  EXPECT_EQ(a, run_csv(s, 7, 300));
  EXPECT_NE(a, run_csv(s, 8, 300));
  EXPECT_EQ(a.substr(0, a.find('\n')),
            "t,robot_x,robot_y,robot_phi,robot_yaw,robot_location,anna_x,anna_y,anna_location,"
            "ben_x,ben_y,ben_location");
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 302);
}

TEST(WorldSimulator, SensingAddsNoiseWithoutChangingTheWalk) {
  const Scenario s = builtin_kitchen();
  WorldSimulator quiet(s, 3), sensed(s, 3);
  double max_err = 0.0;
  for (int k = 0; k < 200; ++k) {
    const auto truth = sensed.person_positions();
    const auto seen = sensed.sense_person_positions();
    for (std::size_t i = 0; i < truth.size(); ++i)
      max_err = std::max(max_err, (seen[i] - truth[i]).norm());
    quiet.step(RobotInput::Zero());
    sensed.step(RobotInput::Zero());
    ASSERT_EQ(quiet.person_positions(), sensed.person_positions());
  }
  EXPECT_GT(max_err, 0.0);
  EXPECT_LT(max_err, 10 * s.measurement_noise_m);
}

// Two persons whose routes start on the robot's start and on each other.
const char* kCrowdedStart = R"(name: crowded
map: {size: [10.0, 4.0], resolution: 0.1, border_walls: 0.1}
places: {end: {x: 9.0, y: 2.0, phi: 0}}
robot: {radius: 0.3, start: {x: 2.0, y: 2.0, phi: 0}}
persons:
  - {name: a, route: [[2.0, 2.0], [8.0, 2.0]], model: social_force}
  - {name: b, route: [[2.1, 2.0], [8.0, 3.0], [8.0, 1.0]]}
)";

TEST(WorldSimulator, NoMissionBeginsWithAContactStartsOnTheRobotAreDrawnAgain) {
  const Scenario s = load_scenario_text(kCrowdedStart, "crowded.yaml");
  std::vector<Vec2> first_a;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    WorldSimulator sim(s, seed);
    const std::vector<Vec2> p = sim.person_positions();
    const Vec2 robot = sim.robot_pose().position();
    // Clear by one step at both bodies' top speeds, so the first tick is no contact.
    EXPECT_GE((p[0] - robot).norm(), 0.55 + (1.0 + 1.0) * 0.1) << seed;
    EXPECT_GE((p[1] - robot).norm(), 0.55 + (1.0 + 1.0) * 0.1) << seed;
    EXPECT_GE((p[0] - p[1]).norm(), 0.5 + (1.0 + 1.0) * 0.1) << seed;
    first_a.push_back(p[0]);
    // On the route: the segment from (2, 2) to (8, 2).
    EXPECT_NEAR(p[0].y(), 2.0, 1e-9);
    sim.step(RobotInput::Zero());
    for (const Vec2& q : sim.person_positions()) {
      EXPECT_GE((q - robot).norm(), 0.55) << seed;
    }
  }
  // The redrawn start differs between seeds, and is the same for a seed.
  EXPECT_NE(first_a.front(), first_a.back());
  EXPECT_EQ(WorldSimulator(s, 1).person_positions(), WorldSimulator(s, 1).person_positions());
}

// Issue 19: the recorded crowd of tests/data/crowd/square.csv (person 1
// 0 .. 4 s, person 2 2 .. 6 s, person 7 4.8 .. 8 s of the recording), shifted
// by (1, 1), with a social-force walker; the robot stands 0.6 m from where
// person 7 appears.
std::string square_crowd(const std::string& start) {
  std::ostringstream text;  // (a string sum here trips GCC 12's -Warray-bounds)
  text << R"(name: square
map: {size: [8.0, 6.0], resolution: 0.05, border_walls: 0.1}
places: {end: {x: 1.0, y: 5.0, phi: 0}}
robot: {radius: 0.3, slow_radius: 1.0, start: {x: 6.5, y: 4.6, phi: 0}}
persons:
  - {name: sam, route: [[1.0, 5.3], [3.0, 5.3]], model: social_force}
crowd:
  tracks: )"
       << STRATA_SOURCE_DIR << "/tests/data/crowd/square.csv\n  transform: {x: 1.0, y: 1.0}\n"
       << start;
  return text.str();
}

TEST(WorldSimulatorCrowd, RecordedPersonsComeAndGoWithTheirTracks) {
  const Scenario s = load_scenario_text(square_crowd("  start_s: 2.0\n"), "square.yaml");
  WorldSimulator sim(s, 1, 10.0);
  ASSERT_EQ(sim.persons().size(), 4u);
  EXPECT_EQ(sim.persons()[1].params().name, "square_1");
  EXPECT_EQ(sim.persons()[3].params().name, "square_7");
  EXPECT_DOUBLE_EQ(sim.crowd_start_s(), 2.0);
  // Person 7 waits away where it will appear, 0.6 m from the robot: no z2.
  EXPECT_EQ(sim.robot_location(), RobotLocation::kZ1);
  std::vector<double> first(4, -1.0), last(4, -1.0);
  for (int k = 0; k <= 60; ++k) {
    const double t = sim.time_s();
    const std::vector<Vec2> sensed = sim.sense_person_positions();
    for (std::size_t i = 0; i < 4; ++i) {
      const PersonAutomaton& p = sim.persons()[i];
      EXPECT_EQ(sensed[i].allFinite(), p.present()) << i << " at " << t;
      if (!p.present()) continue;
      if (first[i] < 0) first[i] = t;
      last[i] = t;
      if (i > 0) {
        EXPECT_LT((p.position() - p.params().recording.position_at(t)).norm(), 1e-9);
      }
    }
    if (k < 60) sim.step(RobotInput::Zero());
  }
  EXPECT_EQ(first[0], 0.0);  // the walker is always there
  EXPECT_NEAR(last[0], 6.0, 1e-9);
  EXPECT_EQ(first[1], 0.0);  // 2.0 s into person 1's track
  EXPECT_NEAR(last[1], 2.0, 1e-9);
  EXPECT_EQ(first[2], 0.0);  // person 2 starts with the run
  EXPECT_NEAR(last[2], 4.0, 1e-9);
  EXPECT_NEAR(first[3], 2.8, 1e-9);  // person 7 appears 4.8 − 2.0 s in
  EXPECT_NEAR(last[3], 6.0, 1e-9);   // and leaves at 8.0 − 2.0 s
}

TEST(WorldSimulatorCrowd, AnAbsentPersonIsNoBodyToTheRobotsGuard) {
  const Scenario s =
      load_scenario_text(square_crowd("  start_s: 2.0\n  ids: [7]\n"), "square.yaml");
  WorldSimulator sim(s, 1, 10.0);
  ASSERT_EQ(sim.persons().size(), 2u);
  for (int k = 0; k < 40; ++k) {
    const bool present = sim.persons()[1].present();
    const double gap = (sim.persons()[1].position() - sim.robot_pose().position()).norm();
    sim.step(RobotInput::Zero());
    EXPECT_EQ(sim.robot_location(), present && gap < 1.0 ? RobotLocation::kZ2 : RobotLocation::kZ1)
        << k;
  }
}

TEST(WorldSimulatorCrowd, TheSeedDrawsTheStartWithinTheRecordingAndFixesTheRun) {
  const Scenario s = load_scenario_text(square_crowd(""), "square.yaml");
  std::vector<double> starts;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const double t0 = WorldSimulator(s, seed, 4.0).crowd_start_s();
    // The recording lasts 8 s: a run of 4 s starts within its first 4 s.
    EXPECT_GE(t0, 0.0);
    EXPECT_LE(t0, 4.0);
    EXPECT_EQ(std::find(starts.begin(), starts.end(), t0), starts.end()) << seed;
    starts.push_back(t0);
  }
  const auto csv = [&](std::uint64_t seed) {
    WorldSimulator sim(s, seed, 4.0);
    std::ostringstream out;
    TrajectoryCsvWriter w(out, sim);
    for (int k = 0; k < 40; ++k) {
      w.write_row(sim);
      sim.step(RobotInput(0.3, 0.1));
    }
    return out.str();
  };
  EXPECT_EQ(csv(5), csv(5));
  EXPECT_NE(csv(5), csv(6));
  // An absent person's row has no position.
  const std::string rows = csv(5);
  EXPECT_NE(rows.find(",,,away"), std::string::npos);
}

}  // namespace
}  // namespace strata
