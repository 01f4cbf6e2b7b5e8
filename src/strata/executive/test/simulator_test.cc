#include "strata/executive/simulator.h"

#include <gtest/gtest.h>

#include <algorithm>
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

}  // namespace
}  // namespace strata
