// `strata run`: the mission of a scenario (default: the built-in kitchen)
// through the executive's nested feedback loop, with run.json,
// trajectory.csv and the figures in the run folder.

#include <fmt/format.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "strata/cli/commands.h"
#include "strata/core/error.h"
#include "strata/executive/mission.h"
#include "strata/executive/run_json.h"
#include "strata/experiment/experience.h"
#include "strata/experiment/mission_output.h"
#include "strata/knowledge/experience_store.h"
#include "strata/scenario/scenario.h"

namespace strata::cli {
namespace {

struct RunOptions {
  std::string scenario;  // empty: the built-in kitchen
  std::optional<std::uint64_t> seed;
  std::string out_dir;  // empty: runs/<scenario>-<seed>
  std::vector<std::string> settings;
  bool json = false;
  bool no_figures = false;
  std::vector<std::string> faults;  // KIND@T[:A[:B]]
  bool no_experience = false;
  bool experience_read_only = false;
  std::string experience_path;
};

int run(const RunOptions& opt) {
  MissionOptions mo;
  const Scenario scenario = load_with_settings(opt.scenario, opt.settings, mo.executive);
  const std::uint64_t seed = opt.seed.value_or(scenario.seed);
  mo.seed = seed;
  for (const std::string& text : opt.faults) {
    std::string error;
    const std::optional<FaultSpec> f = parse_fault_text(text, error);
    if (!f) throw InputError({}, "--fault", error);
    mo.faults.push_back(*f);
  }
  const std::filesystem::path out_dir =
      opt.out_dir.empty()
          ? std::filesystem::path("runs") / fmt::format("{}-{}", scenario.name, seed)
          : std::filesystem::path(opt.out_dir);
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    throw InputError({out_dir.string(), 0, 0}, "--out", "cannot create folder: " + ec.message());
  }
  const std::filesystem::path csv_path = out_dir / "trajectory.csv";
  std::ofstream file(csv_path, std::ios::binary | std::ios::trunc);
  if (!file) throw InputError({csv_path.string(), 0, 0}, "--out", "cannot write file");
  mo.trajectory_csv = &file;
  std::string note;
  const std::unique_ptr<ExperienceStore> store =
      open_experience({.use = !opt.no_experience,
                       .read_only = opt.experience_read_only,
                       .path = opt.experience_path},
                      note);
  if (!note.empty()) std::cerr << note << "\n";
  mo.experience = store.get();
  mo.experience_read_only = opt.experience_read_only;

  const MissionResult r = run_mission(scenario, mo);
  file.close();
  if (!file) throw InputError({csv_path.string(), 0, 0}, "--out", "write failed");
  std::vector<std::string> files = {csv_path.string()};
  for (std::string& f : write_run_folder(scenario, r, out_dir.string(), !opt.no_figures))
    files.push_back(std::move(f));

  const MissionSummary& s = r.summary;
  if (opt.json) {
    nlohmann::json j = summary_json(s);
    j["run_folder"] = out_dir.string();
    j["experience"] = store ? nlohmann::json(store->path()) : nlohmann::json();
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << fmt::format(
        "{} (seed {}): {} of {} deliveries in {:.1f} s simulated, {:.3f} s wall ({:.0f}x real "
        "time)\n",
        scenario.name, seed, s.deliveries_done, s.deliveries_total, s.sim_time_s, s.wall_time_s,
        s.wall_time_s > 0 ? s.sim_time_s / s.wall_time_s : 0.0);
    const auto row = [](const std::string& k, const std::string& v) {
      std::cout << fmt::format("  {:<26} {}\n", k, v);
    };
    row("distance", fmt::format("{:.2f} m", s.distance_m));
    row("mode switches", std::to_string(s.mode_switches));
    row("replans", std::to_string(s.replans));
    row("collisions static/person",
        fmt::format("{} / {} ({} with the robot moving)", s.collisions_static, s.collisions_person,
                    s.collisions_person_moving));
    row("min person clearance", fmt::format("{:.3f} m", s.min_person_clearance_m));
    row("MPC solves",
        fmt::format("{} (median {:.1f} us, p99 {:.1f} us, {} infeasible)", s.mpc_solves,
                    s.mpc_median_us, s.mpc_p99_us, s.infeasible_solves));
    row("knowledge base", fmt::format("{} hits of {} lookups", s.kb_hits, s.kb_lookups));
    if (store) {
      row("experience", fmt::format("{} tables and {} situations read, {:.1f} s of driving "
                                    "observed{}",
                                    s.experience_tables_loaded, s.experience_situations_loaded,
                                    s.experience_observed_s,
                                    opt.experience_read_only ? " (read-only: not kept)" : ""));
    }
    row("final mode", s.final_mode);
    for (const DeliveryRecord& d : r.trace.deliveries) {
      row("  " + d.object, d.placed_s >= 0
                               ? fmt::format("{} -> {}: picked {:.1f} s, placed {:.1f} s", d.from,
                                             d.to, d.picked_s, d.placed_s)
                               : fmt::format("{} -> {}: not delivered", d.from, d.to));
    }
    for (const std::string& f : files) std::cout << "  wrote " << f << "\n";
  }
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run a scenario's mission (default: the built-in kitchen) through the executive: sense,\n"
      "identify, mode switch diagram, plan/replan, knowledge base + MPC, act. Writes run.json\n"
      "(the trace of every layer), trajectory.csv, replay.html (scrub through the run in a\n"
      "browser) and the figures to the run folder and prints\n"
      "a summary (--json: deliveries_done, deliveries_total, sim_time_s, wall_time_s, distance_m,\n"
      "mode_switches, replans, collisions_static, collisions_person, min_person_clearance_m,\n"
      "mpc_median_us, mpc_p99_us, kb_hits, kb_lookups, ...).");
  cmd->add_option("SCENARIO", opt->scenario, "scenario YAML file (default: the built-in kitchen)");
  cmd->add_option_function<std::uint64_t>(
         "--seed", [opt](std::uint64_t s) { opt->seed = s; }, "override the scenario's seed")
      ->check(kSeedValidator);
  cmd->add_option("--out", opt->out_dir, "output folder (default: runs/<scenario>-<seed>/)");
  cmd->add_option("--set", opt->settings,
                  "key=value for any scenario parameter (planning.*, control.*, knowledge_base.*,\n"
                  "executive.*, duration_s, seed, measurement_noise, robot.radius, "
                  "robot.slow_radius, robot.accel_limit, robot.turn_accel_limit);\n"
                  "one per --set, repeat it for more")
      ->allow_extra_args(false);
  cmd->add_option("--fault", opt->faults,
                  "KIND@T[:A[:B]]: inject a fault at simulated time T s (repeat for more):\n"
                  "sensor_dropout@T[:D=3] no person measurements for D s; person_jump@T[:M=2]\n"
                  "the nearest person measured M m off for one tick; nan_measurement@T a NaN\n"
                  "pose and person measurements for one tick; solver_timeout@T[:D=2] no MPC\n"
                  "solution for D s; slow_tick@T[:D=2[:F=3]] for D s the control loop runs only\n"
                  "every F ticks (the robot drives the held command in between)")
      ->allow_extra_args(false);
  add_experience_flags(cmd, opt->no_experience, opt->experience_read_only, opt->experience_path);
  cmd->add_flag("--json", opt->json, "print the summary as JSON");
  cmd->add_flag("--no-figures", opt->no_figures,
                "write run.json and trajectory.csv only (no replay.html, no PNG figures)");
  cmd->callback([opt, &exit_code] { exit_code = run(*opt); });
}

}  // namespace strata::cli
