// `strata campaign`: seeded missions of one or more scenarios with
// randomised persons (routes, speeds, dwell), spread over threads, and the
// safety and social-navigation numbers over all of them (experiment/campaign.h).

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "strata/cli/commands.h"
#include "strata/core/error.h"
#include "strata/experiment/campaign.h"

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
  bool experience_read_only = false;
  std::string experience_path;
  std::string faults;  ///< "random": one fault per mission drawn from its seed
};

// done/total, rate and ETA on stderr, only when it is a terminal.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled)
      : enabled_(enabled), start_(std::chrono::steady_clock::now()) {}

  void tick(int total, bool success) {
    const int done = ++done_;
    if (success) ++successes_;
    if (!enabled_) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    total_ = std::max(total, 1);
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
  int total_ = 1;
  bool enabled_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_{};
  std::atomic<int> done_{0};
  std::atomic<int> successes_{0};
  std::mutex mutex_;
};

int run_campaign_command(const CampaignOptions& opt) {
  CampaignSpec spec{.scenarios = opt.scenarios,
                    .seeds = opt.seeds,
                    .first_seed = opt.first_seed,
                    .settings = opt.settings,
                    .out_dir = opt.out_dir,
                    .person_model = opt.person_model,
                    .jobs = opt.jobs,
                    .shard = opt.shard,
                    .random_faults = opt.faults == "random",
                    .use_experience = !opt.no_experience,
                    .experience_read_only = opt.experience_read_only,
                    .experience_path = opt.experience_path};
  if (!opt.faults.empty() && opt.faults != "random") {
    throw InputError({}, "--faults", "must be 'random', got '" + opt.faults + "'");
  }
  spec.on_warning = [](const std::string& w) { std::cerr << w << "\n"; };
  spec.on_note = [](const std::string& n) { std::cerr << n << "\n"; };
  ProgressBar bar(isatty(STDERR_FILENO) != 0);
  spec.on_mission = [&bar](int total, bool success) { bar.tick(total, success); };
  const nlohmann::json j = run_campaign(spec);
  bar.finish();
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
      "--first-seed N --seeds=1 --no-experience (and the same --set seed: scenario_seed is the\n"
      "root of the randomisation). With the experience store (the default; --no-experience for "
      "none)\n"
      "each scenario's missions run in seed order, each learning from the ones before it,\n"
      "and its block gets `learning`: the last 10 missions against the same seeds run\n"
      "once more on an empty store (mean mission time, contacts, KB hit rate, planning\n"
      "episodes).");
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
                  "social_force persons see the robot with the file's sees_robot, else 0.8;\n"
                  "a crowd's recorded persons keep replaying their tracks");
  cmd->add_option("--jobs,-j", opt->jobs, "threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--shard", opt->shard,
                  "I/N: run the I-th of N contiguous slices of the seeds (merge the shards'\n"
                  "--json with `strata campaign-merge`)");
  // With a writable store each scenario's missions run in seed order and
  // learn from the ones before; its block gets `learning`.
  add_experience_flags(cmd, opt->no_experience, opt->experience_read_only, opt->experience_path);
  cmd->add_option("--faults", opt->faults,
                  "random: inject one fault per mission, drawn from its seed (kind, time in\n"
                  "[5, 60] s and size; see `run --fault`); the JSON gets a `faults` block\n"
                  "(missions, successes, contacts by kind) and each per_seed row its fault");
  cmd->add_flag("--json", opt->json, "print JSON");
  cmd->add_option("--out", opt->out_dir,
                  "write every episode's run folder (run.json, trajectory.csv, figures) to "
                  "DIR/<scenario>/seed-N");
  cmd->callback([opt, &exit_code] { exit_code = run_campaign_command(*opt); });
}

}  // namespace strata::cli
