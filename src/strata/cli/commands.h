#pragma once
/// @file
/// The `strata` subcommands, one file each. Every installer adds its
/// subcommand to the app; the callback reports its exit status through
/// `exit_code` (0 ok, 2 bad input, 1 internal error) or throws InputError.

#include <CLI/CLI.hpp>

namespace strata::cli {

// One line per subcommand file (cli/<name>_command.cc).
void add_run_command(CLI::App& app, int& exit_code);
void add_validate_command(CLI::App& app, int& exit_code);
void add_map_command(CLI::App& app, int& exit_code);
void add_plan_command(CLI::App& app, int& exit_code);
void add_mdp_command(CLI::App& app, int& exit_code);
void add_bench_command(CLI::App& app, int& exit_code);
void add_kb_command(CLI::App& app, int& exit_code);
void add_campaign_command(CLI::App& app, int& exit_code);

}  // namespace strata::cli
