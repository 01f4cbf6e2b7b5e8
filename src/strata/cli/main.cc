#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <exception>
#include <iostream>

#include "strata/cli/commands.h"
#include "strata/core/error.h"
#include "strata/core/version.h"

namespace strata::cli {

void add_experience_flags(CLI::App* cmd, bool& none, bool& read_only, std::string& path) {
  cmd->add_flag("--no-experience", none, "neither read nor write the experience store");
  cmd->add_flag("--experience-read-only", read_only,
                "read the experience store, write nothing into it");
  cmd->add_option("--experience", path,
                  "experience store path (default: $STRATA_EXPERIENCE, else "
                  "$XDG_DATA_HOME/strata/experience.sqlite, ~/.local/share/strata/ when unset)");
}

}  // namespace strata::cli

namespace {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

void set_log_level(const std::string& name) {
  spdlog::set_level(spdlog::level::from_str(name));
}

}  // namespace

int main(int argc, char** argv) {
#if defined(__GLIBC__)
  // A mission replans dozens of times, each with time-layered Q-tables of
  // about 1 MB that glibc would hand back to the kernel on every free (trim
  // and munmap) and fault in afresh on the next replan: 21 000 page faults
  // in the kitchen run, a third of its wall time on this VM. Keeping freed
  // memory in the process brings that to 3 600.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
  // Logs go to stderr: stdout carries the results (`--json` output a program
  // parses). warn by default, so a campaign's hundreds of missions stay quiet;
  // info adds each mission's legs, mode switches and (re)plans, debug every
  // MPC solve that failed and why.
  spdlog::set_default_logger(spdlog::stderr_color_mt("strata"));
  spdlog::set_pattern("[%l] %v");
  spdlog::set_level(spdlog::level::warn);
  if (const char* env = std::getenv("STRATA_LOG_LEVEL"); env && *env) set_log_level(env);

  CLI::App app{"strata: hierarchical behaviour planning of autonomous robots among moving people"};
  app.set_version_flag("--version", std::string("strata ") + strata::version());
  app.add_option_function<std::string>(
         "--log-level", set_log_level,
         "log to stderr at this level: warn (default), info (legs, mode switches, plans and "
         "replans with their trigger), debug (also every failed MPC solve with its cause), "
         "trace, error, critical or off; also $STRATA_LOG_LEVEL")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.require_subcommand(1);
  // Options of the app (--log-level) may also follow the subcommand;
  // subcommands inherit this setting when they are added below.
  app.fallthrough();

  int exit_code = kExitOk;
  // One line per subcommand, in the order `--help` lists them.
  strata::cli::add_run_command(app, exit_code);
  strata::cli::add_validate_command(app, exit_code);
  strata::cli::add_map_command(app, exit_code);
  strata::cli::add_plan_command(app, exit_code);
  strata::cli::add_mdp_command(app, exit_code);
  strata::cli::add_bench_command(app, exit_code);
  strata::cli::add_kb_command(app, exit_code);
  strata::cli::add_campaign_command(app, exit_code);
  strata::cli::add_forecast_command(app, exit_code);
  strata::cli::add_campaign_merge_command(app, exit_code);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  } catch (const strata::InputError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  // Results on stdout that never arrived (a full disk, a closed pipe) are
  // not a success.
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "stdout: write failed\n";
    return kExitBadInput;
  }
  return exit_code;
}
