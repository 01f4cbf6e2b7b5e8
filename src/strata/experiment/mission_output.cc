#include "strata/experiment/mission_output.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <utility>

#include "strata/core/error.h"
#include "strata/executive/run_json.h"
#include "strata/executive/settings.h"
#include "strata/report/figures.h"
#include "strata/report/flow_map_figure.h"
#include "strata/report/replay_page.h"

namespace strata {

Scenario with_settings(Scenario sc, const std::vector<std::string>& settings,
                       ExecutiveConfig& executive) {
  apply_scenario_executive(sc, executive);  // the file's block, then --set over it
  for (const std::string& s : settings) apply_setting(s, sc, executive);
  // Checked once all are applied: one --set may fix what another spoilt.
  if (!settings.empty() && sc.planning.integration_steps() > kMaxIntegrationStepsPerPrimitive) {
    throw InputError(
        {"--set", 0, 0}, "planning.integration_dt_s",
        fmt::format("{:.0f} integration steps per primitive (planning.primitive_time_s "
                    "/ planning.integration_dt_s), more than {:.0f}",
                    sc.planning.integration_steps(), kMaxIntegrationStepsPerPrimitive));
  }
  return sc;
}

Scenario load_with_settings(const std::string& path, const std::vector<std::string>& settings,
                            ExecutiveConfig& executive) {
  Scenario sc = path.empty() || path == "kitchen" ? builtin_kitchen() : load_scenario_file(path);
  for (const std::string& w : sc.warnings) spdlog::warn("{}", w);
  return with_settings(std::move(sc), settings, executive);
}

std::vector<std::string> write_run_folder(const Scenario& sc, const MissionResult& r,
                                          const std::string& dir, bool figures) {
  std::vector<std::string> files;
  const std::filesystem::path d(dir);
  {
    const std::string p = (d / "run.json").string();
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError({p, 0, 0}, "--out", "cannot write file");
    out << run_json(r).dump(1) << "\n";
    if (!out) throw InputError({p, 0, 0}, "--out", "write failed");
    files.push_back(p);
  }
  if (!figures) return files;
  if (!r.samples.empty()) {
    write_replay_page(sc, r, d / "replay.html");
    files.push_back((d / "replay.html").string());
  }
  // Fig. 4: the learning curve of each leg (its first plan).
  std::vector<LearningCurve> curves;
  int last_leg = -1;
  for (const PlanRecord& p : r.trace.plans) {
    if (p.trigger != "new_goal" || p.leg == last_leg || p.episode_returns.empty()) continue;
    last_leg = p.leg;
    curves.push_back({fmt::format("leg {}: to {}", p.leg + 1, p.goal), p.episode_returns});
  }
  if (!curves.empty()) {
    const std::string p = (d / "learning_curves.png").string();
    write_learning_curves_png(
        curves, fmt::format("{}: learning curve of each leg ({})", r.scenario, sc.planning.learner),
        p);
    files.push_back(p);
  }
  // Fig. 5: plans dashed, executed dotted, persons, three time stamps.
  if (!r.samples.empty()) {
    TrajectoryFigure f;
    // The plan of each leg (its first); replans are in run.json.
    for (const PlanRecord& p : r.trace.plans) {
      if (p.reference.empty() || p.trigger != "new_goal") continue;
      std::vector<Vec2> line;
      for (const Pose2& y : p.reference) line.push_back(y.position());
      f.plans.push_back(std::move(line));
    }
    f.persons.resize(r.person_names.size());
    for (const TickSample& s : r.samples) {
      f.executed.push_back(s.robot.position());
      for (std::size_t i = 0; i < s.persons.size() && i < f.persons.size(); ++i) {
        f.persons[i].push_back(s.persons[i]);
      }
    }
    f.person_names = r.person_names;
    f.person_radii = r.person_radii;
    f.robot_radius_m = r.robot_radius_m;
    for (double q : {0.2, 0.5, 0.8}) {
      const auto k = static_cast<std::size_t>(q * static_cast<double>(r.samples.size() - 1));
      const TickSample& s = r.samples[k];
      f.marks.push_back({s.time_s, s.robot, s.persons});
    }
    for (const PlaceSpec& p : sc.places) f.places.emplace_back(p.name, p.approach.position());
    f.title = fmt::format("{} seed {}: RL plan of each leg (dashed), executed (dotted), persons",
                          r.scenario, r.seed);
    const std::string p = (d / "trajectory.png").string();
    write_trajectory_png(sc.grid, f, p);
    files.push_back(p);
  }
  if (!r.flow_map.empty()) {
    const std::string p = (d / "flow_map.png").string();
    write_flow_map_png(
        r.flow_map,
        fmt::format("{} seed {}: map of dynamics of the tracked persons", r.scenario, r.seed), p);
    files.push_back(p);
  }
  std::vector<double> times;
  for (const MpcSolveRecord& m : r.trace.mpc) times.push_back(m.solve_time_us);
  if (!times.empty()) {
    const std::string p = (d / "mpc_solve_times.png").string();
    write_histogram_png(times, fmt::format("MPC solve times ({})", sc.control.solver), 40, p);
    files.push_back(p);
  }
  return files;
}

}  // namespace strata
