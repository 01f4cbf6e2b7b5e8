#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <utility>

#include "strata/cli/commands.h"
#include "strata/core/error.h"
#include "strata/executive/mission.h"
#include "strata/executive/planning_layer.h"
#include "strata/executive/settings.h"
#include "strata/scenario/scenario.h"
#include "strata/scenario/yaml_field.h"

namespace strata::cli {
namespace {

// What `run` builds before its first tick and the file alone cannot show:
// Σ from the map, robot and planning block, and every task's places
// reachable in it from the robot's start (else `run` ends at once with the
// deliveries unreachable).
std::unique_ptr<PlanningLayer> check_planning_abstraction(const Scenario& sc,
                                                          const std::string& path) {
  std::unique_ptr<PlanningLayer> planning;
  try {
    planning = std::make_unique<PlanningLayer>(sc);
  } catch (const InputError& e) {
    if (!e.location().file.empty()) throw;
    throw InputError({path, 0, 0}, e.field(), e.message());
  }
  for (std::size_t i = 0; i < sc.tasks.size(); ++i) {
    for (const auto& [field, name] :
         {std::pair{"from", sc.tasks[i].from}, {"to", sc.tasks[i].to}}) {
      const PlaceSpec* place = sc.find_place(name);
      if (place == nullptr || std::isfinite(planning->path_cost(sc.robot_start, place->approach)))
        continue;
      throw InputError({path, 0, 0}, fmt::format("tasks[{}].{}", i, field),
                       fmt::format("place '{}' cannot be reached from the robot's start in the "
                                   "planning abstraction (planning.cell_size_m {} m)",
                                   name, sc.planning.cell_size_m));
    }
  }
  return planning;
}

// The adaptation block (components, channels, modes, predicates) is checked
// when the executive builds its system, so validate lets it do that and run
// one control tick: the same code and the same messages as `run`.
void check_executive(const Scenario& sc, const ExecutiveConfig& executive,
                     PlanningLayer& planning) {
  Scenario one_tick = sc;
  one_tick.duration_s = sc.control.dt_s;
  MissionOptions mo;
  mo.executive = executive;
  mo.executive.max_mission_s = sc.control.dt_s;  // a mission with tasks runs to this limit
  mo.planning = &planning;
  mo.record_samples = false;
  (void)run_mission(one_tick, mo);
}

}  // namespace

// `strata validate SCENARIO`: loads the file with every check of
// scenario/scenario.h. On success prints `ok: <file>: <summary>`; the first
// problem is thrown as InputError, which main prints as one line (exit 2).
void add_validate_command(CLI::App& app, int& exit_code) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "validate",
      "Check a scenario file: keys, types, ranges, map, places, reachability, and\n"
      "the planning abstraction Σ built from it (every task's places reachable in it),\n"
      "then builds the executive's components and modes and runs one control tick;\n"
      "warns of keys that `run` would ignore (duration_s in a scenario with tasks)");
  cmd->add_option("SCENARIO", *path, "scenario YAML file")->required();
  cmd->callback([path, &exit_code] {
    const Scenario scenario = load_scenario_file(*path);
    for (const std::string& w : scenario.warnings) spdlog::warn("{}", w);
    ExecutiveConfig executive;
    apply_scenario_executive(scenario, executive);
    const std::unique_ptr<PlanningLayer> planning = check_planning_abstraction(scenario, *path);
    check_executive(scenario, executive, *planning);
    // Keys `run` would ignore: valid, but not what the user meant.
    for (const std::string& u : scenario.unused) spdlog::warn("{}", u);
    std::string summary = scenario_summary(scenario);
    if (!scenario.tasks.empty()) {
      summary += fmt::format(", at most {} s (executive.max_mission_s)",
                             format_number(executive.max_mission_s));
    }
    std::cout << fmt::format("ok: {}: {}\n", *path, summary);
    exit_code = 0;
  });
}

}  // namespace strata::cli
