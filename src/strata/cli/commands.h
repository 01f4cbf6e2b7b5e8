#pragma once
/// @file
/// The `strata` subcommands, one file each. Every installer adds its
/// subcommand to the app; the callback reports its exit status through
/// `exit_code` (0 ok, 2 bad input, 1 internal error) or throws InputError.

#include <CLI/CLI.hpp>
#include <string>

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
void add_forecast_command(CLI::App& app, int& exit_code);
void add_campaign_merge_command(CLI::App& app, int& exit_code);

/// Check of a seed option: digits only. An unsigned option would otherwise
/// take "-1" and wrap it to 2^64 - 1.
inline const CLI::Validator kSeedValidator(
    [](const std::string& text) -> std::string {
      if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
        return "must be a non-negative integer, got '" + text + "'";
      }
      return {};
    },
    "SEED");

/// --experience PATH, --no-experience, --experience-read-only (the same
/// flags and texts for `run`, `campaign` and `plan`); defined in main.cc.
void add_experience_flags(CLI::App* cmd, bool& none, bool& read_only, std::string& path);

}  // namespace strata::cli
