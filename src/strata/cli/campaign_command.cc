// `strata campaign`: seeded missions of one or more scenarios with
// randomised persons (routes, speeds, dwell), spread over threads, and the
// safety and social-navigation numbers over all of them (campaign_json.h).

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <tbb/concurrent_queue.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "strata/cli/campaign_json.h"
#include "strata/cli/commands.h"
#include "strata/cli/mission_output.h"
#include "strata/core/error.h"
#include "strata/core/rng.h"
#include "strata/executive/faults.h"
#include "strata/executive/mission.h"
#include "strata/executive/planning_layer.h"
#include "strata/hybrid/person_model.h"
#include "strata/report/campaign_report.h"

namespace strata::cli {
namespace {

struct CampaignOptions {
  std::vector<std::string> scenarios;
  int seeds = 10;
  std::uint64_t first_seed = 1;
  std::vector<std::string> settings;
  bool json = false;
  std::string out_dir;       ///< non-empty: every episode's run folder, DIR/<scenario>/seed-N
  std::string person_model;  ///< non-empty: every person walks with this model
  int jobs = 0;              ///< 0: all cores
  std::string shard;         ///< "I/N"
  bool no_experience = false;
  std::string faults;  ///< "random": one fault per mission drawn from its seed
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

// How a scenario's missions are ordered. With an experience store that the
// missions write, each mission learns from the ones before it, so the
// order is part of the result: the missions run in seed order (scenarios in
// parallel). Without one, missions are independent and spread over the
// jobs. Either way the results do not depend on the number of jobs.
enum class MissionOrder { kSeedOrder, kSpread };

MissionOrder mission_order(bool writable_experience) {
  return writable_experience ? MissionOrder::kSeedOrder : MissionOrder::kSpread;
}

// A campaign's scenario: the loaded file and a pool of planning layers. A
// PlanningLayer caches the static solutions it computes (pure functions of
// the map and the goal), so it may serve many missions but one at a time;
// each concurrent mission takes one from the pool, or builds one.
struct CampaignScenario {
  std::string file;
  Scenario base;
  ExecutiveConfig exec;
  std::string person_model;
  tbb::concurrent_queue<std::unique_ptr<PlanningLayer>> planning;
};

class PlanningLease {
 public:
  explicit PlanningLease(CampaignScenario& s) : s_(s) {
    if (!s_.planning.try_pop(layer_)) layer_ = std::make_unique<PlanningLayer>(s_.base);
  }
  ~PlanningLease() { s_.planning.push(std::move(layer_)); }
  PlanningLease(const PlanningLease&) = delete;
  PlanningLease& operator=(const PlanningLease&) = delete;
  PlanningLayer* get() { return layer_.get(); }

 private:
  CampaignScenario& s_;
  std::unique_ptr<PlanningLayer> layer_;
};

// done/total, rate and ETA on stderr, only when it is a terminal.
class ProgressBar {
 public:
  ProgressBar(int total, bool enabled)
      : total_(total), enabled_(enabled), start_(std::chrono::steady_clock::now()) {}

  void tick(bool success) {
    const int done = ++done_;
    if (success) ++successes_;
    if (!enabled_) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    if (done < total_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double per_s = elapsed > 0.0 ? done / elapsed : 0.0;
    const double eta = per_s > 0.0 ? (total_ - done) / per_s : 0.0;
    const int width = 30;
    const int filled = done * width / total_;
    std::cerr << fmt::format("\r[{}{}] {}/{} missions, {} successes, {:.1f}/s, ETA {:.0f} s ",
                             std::string(filled, '#'), std::string(width - filled, ' '), done,
                             total_, successes_.load(), per_s, eta)
              << std::flush;
  }
  void finish() {
    if (enabled_) std::cerr << "\n";
  }

 private:
  int total_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_{};
  std::atomic<int> done_{0};
  std::atomic<int> successes_{0};
  std::mutex mutex_;
};

struct MissionSlot {
  MissionSummary summary{};
};

std::pair<int, int> parse_shard(const std::string& text) {
  int a = 0, b = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &a, &slash, &b, &extra) != 3 || slash != '/' || b < 1 ||
      a < 1 || a > b) {
    throw InputError({}, "--shard", "must be I/N with 1 <= I <= N, got '" + text + "'");
  }
  return {a, b};
}

std::string models_of(const Scenario& sc) {
  std::set<std::string> names;
  for (const PersonSpec& p : sc.persons) names.insert(p.model);
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : "+") + n;
  return out.empty() ? "none" : out;
}

MissionSummary run_one(CampaignScenario& cs, std::uint64_t seed, const std::string& out_dir,
                       bool random_fault) {
  const Scenario sc = randomise(cs.base, Rng(cs.base.seed).derive(1000 + seed));
  PlanningLease planning(cs);
  MissionOptions mo{
      .seed = seed, .executive = cs.exec, .planning = planning.get(), .record_samples = false};
  if (random_fault) mo.faults.push_back(draw_random_fault(seed));
  std::filesystem::path dir;
  std::ofstream csv;
  if (!out_dir.empty()) {
    dir = std::filesystem::path(out_dir) / cs.base.name / fmt::format("seed-{}", seed);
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
  if (!out_dir.empty()) {
    csv.close();
    if (!csv) throw InputError({(dir / "trajectory.csv").string(), 0, 0}, "--out", "write failed");
    write_run_folder(sc, r, dir.string());
  }
  return r.summary;
}

int run_campaign(const CampaignOptions& opt) {
  if (opt.first_seed > std::numeric_limits<std::uint64_t>::max() - (opt.seeds - 1)) {
    throw InputError({}, "--first-seed", "the seeds would wrap around past 2^64 - 1");
  }
  if (!opt.faults.empty() && opt.faults != "random") {
    throw InputError({}, "--faults", "must be 'random', got '" + opt.faults + "'");
  }
  if (!opt.person_model.empty()) {
    const std::vector<std::string> names = person_model_names();
    if (std::find(names.begin(), names.end(), opt.person_model) == names.end()) {
      throw InputError({}, "--person-model",
                       fmt::format("unknown person model '{}' (one of: {})", opt.person_model,
                                   fmt::join(names, ", ")));
    }
  }
  CampaignMeta meta{.seeds = opt.seeds, .first_seed = opt.first_seed, .shard = std::nullopt};
  int lo = 0, hi = opt.seeds;
  if (!opt.shard.empty()) {
    meta.shard = parse_shard(opt.shard);
    std::tie(lo, hi) = shard_range(opt.seeds, meta.shard->first, meta.shard->second);
  }

  const std::vector<std::string> files =
      opt.scenarios.empty() ? std::vector<std::string>{"kitchen"} : opt.scenarios;
  std::vector<std::unique_ptr<CampaignScenario>> scenarios;
  for (const std::string& file : files) {
    auto cs = std::make_unique<CampaignScenario>();
    cs->file = file;
    cs->base = load_with_settings(file, opt.settings, cs->exec);
    for (const std::string& w : cs->base.warnings) std::cerr << w << "\n";
    if (!opt.person_model.empty()) {
      // sees_robot keeps the file's value, else its default 0.8.
      for (PersonSpec& p : cs->base.persons) p.model = opt.person_model;
    }
    cs->person_model = opt.person_model.empty() ? models_of(cs->base) : opt.person_model;
    // Built here, so that a bad planning block fails before any mission.
    cs->planning.push(std::make_unique<PlanningLayer>(cs->base));
    scenarios.push_back(std::move(cs));
  }

  const int per_scenario = hi - lo;
  const int total = per_scenario * static_cast<int>(scenarios.size());
  std::vector<MissionSlot> slots(static_cast<std::size_t>(total));
  std::vector<double> wall(static_cast<std::size_t>(total), 0.0);
  ProgressBar bar(std::max(total, 1), isatty(STDERR_FILENO) != 0);
  const auto mission = [&](int index) {
    CampaignScenario& cs = *scenarios[static_cast<std::size_t>(index / per_scenario)];
    const std::uint64_t seed =
        opt.first_seed + static_cast<std::uint64_t>(lo + index % per_scenario);
    slots[static_cast<std::size_t>(index)].summary =
        run_one(cs, seed, opt.out_dir, opt.faults == "random");
    wall[static_cast<std::size_t>(index)] =
        slots[static_cast<std::size_t>(index)].summary.wall_time_s;
    bar.tick(slots[static_cast<std::size_t>(index)].summary.success);
  };
  const int jobs = opt.jobs > 0 ? opt.jobs : tbb::info::default_concurrency();
  tbb::task_arena arena(jobs);
  // No experience store exists for campaigns yet: missions never write one.
  const MissionOrder order = mission_order(false);
  arena.execute([&] {
    if (order == MissionOrder::kSpread) {
      tbb::parallel_for(0, total, 1, [&](int i) { mission(i); });
    } else {
      tbb::parallel_for(0, static_cast<int>(scenarios.size()), 1, [&](int k) {
        for (int e = 0; e < per_scenario; ++e) mission(k * per_scenario + e);
      });
    }
  });
  bar.finish();

  std::vector<ScenarioBlock> blocks;
  for (std::size_t k = 0; k < scenarios.size(); ++k) {
    const CampaignScenario& cs = *scenarios[k];
    ScenarioBlock b{.name = cs.base.name,
                    .file = cs.file,
                    .person_model = cs.person_model,
                    .scenario_seed = cs.base.seed,
                    .rows = nlohmann::json::array(),
                    .wall_time_s = 0.0};
    for (int e = 0; e < per_scenario; ++e) {
      const std::size_t i =
          k * static_cast<std::size_t>(per_scenario) + static_cast<std::size_t>(e);
      b.rows.push_back(
          mission_row(opt.first_seed + static_cast<std::uint64_t>(lo + e), slots[i].summary));
      b.wall_time_s += wall[i];
    }
    blocks.push_back(std::move(b));
  }
  nlohmann::json j = campaign_json(blocks, meta);
  if (!opt.out_dir.empty()) write_campaign_report(opt.out_dir, j);
  if (opt.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  for (const nlohmann::json& s : j["scenarios"]) {
    std::cout << fmt::format(
        "{:<18} {:<14} success {:.2f}  timeouts {}  contacts robot/person {}/{}  intimate {:.1f} s "
        " "
        "personal {:.1f} s  freezing {:.1f} s  wall {:.1f} s\n",
        s["name"].get<std::string>(), s["person_model"].get<std::string>(),
        s["success_rate"].get<double>(), s["timeouts"].dump(), s["contacts_robot_on_person"].dump(),
        s["contacts_person_on_robot"].dump(), s["intimate_intrusion_s"].get<double>(),
        s["personal_intrusion_s"].get<double>(), s["freezing_s"].get<double>(),
        s["wall_time_s"].get<double>());
  }
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.value().is_array() || it.value().is_object()) continue;
    std::cout << fmt::format("{:<24} {}\n", it.key(), it.value().dump());
  }
  if (j.contains("faults")) std::cout << fmt::format("{:<24} {}\n", "faults", j["faults"].dump());
  return 0;
}

}  // namespace

void add_campaign_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<CampaignOptions>();
  CLI::App* cmd = app.add_subcommand(
      "campaign",
      "Run N seeded missions of each scenario (default: the built-in kitchen) with the persons'\n"
      "routes, speeds and dwell randomised per seed, spread over --jobs threads (the results do\n"
      "not depend on their number), and print per scenario and in total: episodes,\n"
      "success_rate (every delivery done in time without a contact of any kind),\n"
      "blameless_success_rate (none with a static obstacle, none while the robot moved),\n"
      "timeouts, collisions (every contact), collisions_robot_moving (while the robot moved\n"
      "faster than 0.05 m/s), contacts_robot_on_person / contacts_person_on_robot (the robot\n"
      "moved towards the person, or not), min_clearance_m, p5_clearance_m, mean_mission_time_s,\n"
      "time_to_complete_s (mean over missions that did every delivery), path_length_m,\n"
      "intimate_intrusion_s (< 0.45 m body to body), personal_intrusion_s (< 1.2 m), freezing_s\n"
      "(standing on the way to a place with no one within 2 m), freezing_fraction, replans,\n"
      "infeasible_solves and wall_time_s; with --json the blocks `scenarios` (each with its\n"
      "per_seed rows), `totals`, and the totals' keys at the top level. Re-run one episode with\n"
      "--first-seed N --seeds=1 (and the same --set seed: scenario_seed is the root of the\n"
      "randomisation).");
  cmd->add_option("SCENARIO", opt->scenarios, "scenario YAML files, or `kitchen` (default)");
  cmd->add_option("--seeds", opt->seeds, "number of episodes per scenario")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--first-seed", opt->first_seed, "seed of the first episode")
      ->check(kSeedValidator);
  cmd->add_option(
         "--set", opt->settings,
         "key=value for any scenario parameter (see `run`); one per --set,\nrepeat it for more")
      ->allow_extra_args(false);
  cmd->add_option("--person-model", opt->person_model,
                  "walk every person with this model (route, social_force, stop_and_go);\n"
                  "social_force persons see the robot with the file's sees_robot, else 0.8");
  cmd->add_option("--jobs,-j", opt->jobs, "threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--shard", opt->shard,
                  "I/N: run the I-th of N contiguous slices of the seeds (merge the shards'\n"
                  "--json with `strata campaign-merge`)");
  cmd->add_flag("--no-experience", opt->no_experience,
                "missions share no experience store (campaigns have none yet: the default)");
  cmd->add_option("--faults", opt->faults,
                  "random: inject one fault per mission, drawn from its seed (kind, time in\n"
                  "[5, 60) s and size; see `run --fault`); the JSON gets a `faults` block\n"
                  "(missions, successes, contacts by kind) and each per_seed row its fault");
  cmd->add_flag("--json", opt->json, "print JSON");
  cmd->add_option("--out", opt->out_dir,
                  "write every episode's run folder (run.json, trajectory.csv, figures) to "
                  "DIR/<scenario>/seed-N");
  cmd->callback([opt, &exit_code] { exit_code = run_campaign(*opt); });
}

}  // namespace strata::cli
