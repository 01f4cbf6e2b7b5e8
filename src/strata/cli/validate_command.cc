#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <iostream>
#include <memory>
#include <string>

#include "strata/cli/commands.h"
#include "strata/experiment/scenario_check.h"
#include "strata/scenario/scenario.h"

namespace strata::cli {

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
    const ScenarioCheck check = check_scenario(scenario, *path);
    // Keys `run` would ignore: valid, but not what the user meant.
    for (const std::string& u : check.unused) spdlog::warn("{}", u);
    std::cout << fmt::format("ok: {}: {}\n", *path, check.summary);
    exit_code = 0;
  });
}

}  // namespace strata::cli
