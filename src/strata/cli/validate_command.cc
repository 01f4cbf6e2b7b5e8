#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <string>

#include "strata/cli/commands.h"
#include "strata/scenario/scenario.h"

namespace strata::cli {

// `strata validate SCENARIO`: loads the file with every check of
// scenario/scenario.h. On success prints `ok: <file>: <summary>`; the first
// problem is thrown as InputError, which main prints as one line (exit 2).
void add_validate_command(CLI::App& app, int& exit_code) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "validate", "Check a scenario file: keys, types, ranges, map, places, reachability");
  cmd->add_option("SCENARIO", *path, "scenario YAML file")->required();
  cmd->callback([path, &exit_code] {
    const Scenario scenario = load_scenario_file(*path);
    std::cout << fmt::format("ok: {}: {}\n", *path, scenario_summary(scenario));
    exit_code = 0;
  });
}

}  // namespace strata::cli
