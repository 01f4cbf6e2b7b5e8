#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "strata/cli/commands.h"
#include "strata/core/error.h"
#include "strata/executive/simulator.h"
#include "strata/executive/trajectory_csv.h"
#include "strata/scenario/scenario.h"

namespace strata::cli {
namespace {

struct RunOptions {
  std::string scenario;  // empty: the built-in kitchen
  std::optional<std::uint64_t> seed;
  std::string out_dir;  // empty: runs/<scenario>-<seed>
};

int run(const RunOptions& opt) {
  const Scenario scenario =
      opt.scenario.empty() ? builtin_kitchen() : load_scenario_file(opt.scenario);
  const std::uint64_t seed = opt.seed.value_or(scenario.seed);
  const std::filesystem::path out_dir =
      opt.out_dir.empty()
          ? std::filesystem::path("runs") / fmt::format("{}-{}", scenario.name, seed)
          : std::filesystem::path(opt.out_dir);
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec)
    throw InputError({out_dir.string(), 0, 0}, "--out", "cannot create folder: " + ec.message());
  const std::filesystem::path csv_path = out_dir / "trajectory.csv";
  std::ofstream file(csv_path, std::ios::binary | std::ios::trunc);
  if (!file) throw InputError({csv_path.string(), 0, 0}, "--out", "cannot write file");

  // The layers above the world are not wired in yet: the robot stands still
  // at its start while the persons walk.
  WorldSimulator sim(scenario, seed);
  TrajectoryCsvWriter csv(file, sim);
  const auto steps = static_cast<std::int64_t>(std::llround(scenario.duration_s / sim.dt_s()));
  std::vector<double> walked(sim.persons().size(), 0.0);
  double closest = std::numeric_limits<double>::infinity();
  std::int64_t z2_steps = 0;
  csv.write_row(sim);
  for (std::int64_t k = 0; k < steps; ++k) {
    const std::vector<Vec2> before = sim.person_positions();
    sim.step(RobotInput::Zero());
    csv.write_row(sim);
    const std::vector<Vec2> after = sim.person_positions();
    for (std::size_t i = 0; i < after.size(); ++i) {
      walked[i] += (after[i] - before[i]).norm();
      const double gap = (after[i] - sim.robot_pose().position()).norm() -
                         scenario.persons[i].radius_m - scenario.robot.radius_m;
      closest = std::min(closest, gap);
    }
    z2_steps += sim.robot_location() == RobotLocation::kZ2;
  }
  file.close();
  if (!file) throw InputError({csv_path.string(), 0, 0}, "--out", "write failed");

  std::cout << fmt::format("{} (seed {}): simulated {} s in {} steps of {} s\n", scenario.name,
                           seed, scenario.duration_s, steps, sim.dt_s());
  std::cout << fmt::format(
      "  robot: stands at ({:.2f}, {:.2f}), in z2 (a person within {} m) for "
      "{} of {} steps\n",
      sim.robot_pose().x, sim.robot_pose().y, scenario.robot.slow_radius_m, z2_steps, steps);
  for (std::size_t i = 0; i < walked.size(); ++i) {
    std::cout << fmt::format("  person {}: walked {:.1f} m\n", scenario.persons[i].name, walked[i]);
  }
  if (!walked.empty()) {
    std::cout << fmt::format("  smallest robot-person gap: {:.2f} m\n", closest);
  }
  std::cout << fmt::format("  wrote {}\n", csv_path.string());
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Simulate a scenario (default: the built-in kitchen) and write trajectory.csv");
  cmd->add_option("SCENARIO", opt->scenario, "scenario YAML file (default: the built-in kitchen)");
  cmd->add_option_function<std::uint64_t>(
      "--seed", [opt](std::uint64_t s) { opt->seed = s; }, "override the scenario's seed");
  cmd->add_option("--out", opt->out_dir, "output folder (default: runs/<scenario>-<seed>/)");
  cmd->callback([opt, &exit_code] { exit_code = run(*opt); });
}

}  // namespace strata::cli
