// `strata validate`'s checks (scenario_check.h).

#include "strata/experiment/scenario_check.h"

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <utility>

#include "strata/core/error.h"
#include "strata/executive/mission.h"
#include "strata/executive/planning_layer.h"
#include "strata/executive/settings.h"
#include "strata/scenario/yaml_field.h"

namespace strata {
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

ScenarioCheck check_scenario(const Scenario& scenario, const std::string& path) {
  ExecutiveConfig executive;
  apply_scenario_executive(scenario, executive);
  const std::unique_ptr<PlanningLayer> planning = check_planning_abstraction(scenario, path);
  check_executive(scenario, executive, *planning);
  ScenarioCheck out{.summary = scenario_summary(scenario), .unused = scenario.unused};
  if (!scenario.tasks.empty()) {
    out.summary += fmt::format(", at most {} s (executive.max_mission_s)",
                               format_number(executive.max_mission_s));
  }
  return out;
}

}  // namespace strata
