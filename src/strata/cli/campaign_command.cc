// `strata campaign`: N seeded missions of a scenario with randomised persons
// (routes, speeds, dwell), and the safety numbers over all of them.

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "strata/cli/commands.h"
#include "strata/cli/mission_output.h"
#include "strata/core/error.h"
#include "strata/core/rng.h"
#include "strata/executive/mission.h"
#include "strata/executive/planning_layer.h"
#include "strata/report/campaign_report.h"

namespace strata::cli {
namespace {

struct CampaignOptions {
  std::string scenario;
  int seeds = 10;
  std::uint64_t first_seed = 1;
  std::vector<std::string> settings;
  bool json = false;
  std::string out_dir;  ///< non-empty: every episode's run folder, DIR/seed-N
};

// The scenario of one episode: every waypoint moved by up to 0.3 m in each
// axis (kept where the person's disc stays clear of obstacles), the route
// started at a random waypoint, walking speeds and dwell ranges scaled by
// factors in [0.8, 1.25].
Scenario randomise(const Scenario& base, Rng rng) {
  Scenario sc = base;
  for (PersonSpec& p : sc.persons) {
    for (Vec2& w : p.route) {
      const Vec2 moved = w + Vec2(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3));
      if (sc.distance_field.distance(moved) > p.radius_m + 0.05 &&
          sc.distance_field.distance(w) > p.radius_m) {
        w = moved;
      }
    }
    if (p.loop && p.route.size() > 1) {
      const auto k = rng.uniform_index(p.route.size());
      std::rotate(p.route.begin(), p.route.begin() + static_cast<std::ptrdiff_t>(k), p.route.end());
    }
    const double speed = rng.uniform(0.8, 1.25);
    p.speed_min_m_s *= speed;
    p.speed_max_m_s *= speed;
    const double dwell = rng.uniform(0.8, 1.25);
    p.dwell_min_s *= dwell;
    p.dwell_max_s *= dwell;
  }
  return sc;
}

int run_campaign(const CampaignOptions& opt) {
  if (opt.first_seed > std::numeric_limits<std::uint64_t>::max() - (opt.seeds - 1)) {
    throw InputError({}, "--first-seed", "the seeds would wrap around past 2^64 - 1");
  }
  ExecutiveConfig exec;
  const Scenario base = load_with_settings(opt.scenario, opt.settings, exec);
  PlanningLayer planning(base);  // map, robot and planning block are the same for every episode
  const bool tty = isatty(STDERR_FILENO) != 0;
  int successes = 0;
  // Missions whose every delivery was done without a contact the robot is to
  // blame for (a static obstacle, or a person while the robot moved): the
  // issue's success also fails persons walking into a stopped robot, which
  // this rate leaves to `collisions`.
  int blameless = 0;
  std::int64_t collisions = 0, moving = 0, replans = 0, infeasible = 0;
  double min_clearance = std::numeric_limits<double>::infinity();
  std::vector<double> clearances;
  double mission_time = 0.0;
  const Rng root(base.seed);
  // One row per episode, so that a failing seed can be re-run alone
  // (`strata run --seed N` with the same randomisation is not the same
  // mission; `campaign --first-seed N --seeds 1` is).
  nlohmann::json per_seed = nlohmann::json::array();
  for (int e = 0; e < opt.seeds; ++e) {
    const std::uint64_t seed = opt.first_seed + static_cast<std::uint64_t>(e);
    const Scenario sc = randomise(base, root.derive(1000 + seed));
    MissionOptions mo{
        .seed = seed, .executive = exec, .planning = &planning, .record_samples = false};
    std::filesystem::path dir;
    std::ofstream csv;
    if (!opt.out_dir.empty()) {
      dir = std::filesystem::path(opt.out_dir) / fmt::format("seed-{}", seed);
      std::error_code ec;
      std::filesystem::create_directories(dir, ec);
      if (ec) {
        throw InputError({dir.string(), 0, 0}, "--out", "cannot create folder: " + ec.message());
      }
      csv.open(dir / "trajectory.csv", std::ios::binary | std::ios::trunc);
      if (!csv)
        throw InputError({(dir / "trajectory.csv").string(), 0, 0}, "--out", "cannot write file");
      mo.record_samples = true;
      mo.trajectory_csv = &csv;
    }
    const MissionResult r = run_mission(sc, mo);
    if (!opt.out_dir.empty()) {
      csv.close();
      if (!csv)
        throw InputError({(dir / "trajectory.csv").string(), 0, 0}, "--out", "write failed");
      write_run_folder(sc, r, dir.string());
    }
    const MissionSummary& s = r.summary;
    successes += s.success ? 1 : 0;
    const bool no_blame = s.deliveries_done == s.deliveries_total && s.collisions_static == 0 &&
                          s.collisions_person_moving == 0;
    blameless += no_blame ? 1 : 0;
    collisions += s.collisions_person + s.collisions_static;
    moving += s.collisions_person_moving;
    replans += s.replans;
    infeasible += s.infeasible_solves;
    min_clearance = std::min(min_clearance, s.min_person_clearance_m);
    clearances.push_back(s.min_person_clearance_m);
    mission_time += s.sim_time_s;
    per_seed.push_back({{"seed", seed},
                        {"success", s.success},
                        {"blameless", no_blame},
                        {"deliveries_done", s.deliveries_done},
                        {"collisions", s.collisions_person + s.collisions_static},
                        {"collisions_robot_moving", s.collisions_person_moving},
                        {"min_clearance_m", std::isfinite(s.min_person_clearance_m)
                                                ? nlohmann::json(s.min_person_clearance_m)
                                                : nlohmann::json()},
                        {"sim_time_s", s.sim_time_s},
                        {"infeasible_solves", s.infeasible_solves}});
    if (tty) {
      const int width = 30;
      const int done = (e + 1) * width / opt.seeds;
      std::cerr << fmt::format("\r[{}{}] {}/{} episodes, {} successes", std::string(done, '#'),
                               std::string(width - done, ' '), e + 1, opt.seeds, successes)
                << std::flush;
    }
  }
  if (tty) std::cerr << "\n";
  std::sort(clearances.begin(), clearances.end());
  const double p5 = clearances.empty() ? 0.0
                                       : clearances[static_cast<std::size_t>(std::floor(
                                             0.05 * static_cast<double>(clearances.size() - 1)))];
  nlohmann::json j;
  j["episodes"] = opt.seeds;
  // The root of every episode's randomisation (`--set seed=N` changes it):
  // an episode is re-run by this and its per_seed seed together.
  j["scenario_seed"] = base.seed;
  j["success_rate"] = opt.seeds > 0 ? static_cast<double>(successes) / opt.seeds : 0.0;
  j["blameless_success_rate"] = opt.seeds > 0 ? static_cast<double>(blameless) / opt.seeds : 0.0;
  j["collisions"] = collisions;
  j["collisions_robot_moving"] = moving;
  j["min_clearance_m"] =
      std::isfinite(min_clearance) ? nlohmann::json(min_clearance) : nlohmann::json();
  j["p5_clearance_m"] = p5;
  j["mean_mission_time_s"] = opt.seeds > 0 ? mission_time / opt.seeds : 0.0;
  j["replans"] = replans;
  j["infeasible_solves"] = infeasible;
  if (!opt.out_dir.empty()) {
    nlohmann::json report = j;
    report["name"] = base.name;
    report["per_seed"] = per_seed;
    write_campaign_report(opt.out_dir, report);
  }
  if (opt.json) {
    j["per_seed"] = std::move(per_seed);
    std::cout << j.dump(2) << "\n";
  } else {
    for (auto it = j.begin(); it != j.end(); ++it) {
      std::cout << fmt::format("{:<24} {}\n", it.key(), it.value().dump());
    }
  }
  return 0;
}

}  // namespace

void add_campaign_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<CampaignOptions>();
  CLI::App* cmd = app.add_subcommand(
      "campaign",
      "Run N seeded missions of a scenario (default: the built-in kitchen) with the persons'\n"
      "routes, speeds and dwell randomised per seed, and print episodes, success_rate (every\n"
      "delivery done without a contact), blameless_success_rate (every delivery done without a\n"
      "contact the robot is to blame for: none with a static obstacle, none while it moved),\n"
      "collisions (every contact, including persons walking\n"
      "into a stopped robot), collisions_robot_moving (contacts while the robot moved faster\n"
      "than 0.05 m/s), min_clearance_m, p5_clearance_m (5th percentile of the episodes' smallest\n"
      "clearance), mean_mission_time_s, replans and infeasible_solves; with --json also\n"
      "per_seed, one row per episode (re-run one with --first-seed N --seeds 1, and the same\n"
      "--set seed if one was given: scenario_seed is the root of the randomisation).");
  cmd->add_option("SCENARIO", opt->scenario, "scenario YAML file, or `kitchen` (default)");
  cmd->add_option("--seeds", opt->seeds, "number of episodes")->check(CLI::Range(1, 1000000));
  cmd->add_option("--first-seed", opt->first_seed, "seed of the first episode")
      ->check(kSeedValidator);
  cmd->add_option(
         "--set", opt->settings,
         "key=value for any scenario parameter (see `run`); one per --set,\nrepeat it for more")
      ->allow_extra_args(false);
  cmd->add_flag("--json", opt->json, "print JSON");
  cmd->add_option("--out", opt->out_dir,
                  "write every episode's run folder (run.json, trajectory.csv, figures) to "
                  "DIR/seed-N");
  cmd->callback([opt, &exit_code] { exit_code = run_campaign(*opt); });
}

}  // namespace strata::cli
