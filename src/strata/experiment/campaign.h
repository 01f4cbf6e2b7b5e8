#pragma once
/// @file
/// A campaign: seeded missions of one or more scenarios with randomised
/// persons (routes, speeds, dwell), spread over threads, and the safety and
/// social-navigation numbers over all of them (campaign_json.h). `strata
/// campaign` and the Python module's `strata.campaign` are this function.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "strata/scenario/scenario.h"

namespace strata {

struct CampaignSpec {
  std::vector<std::string> scenarios;  ///< files, or `kitchen`; empty: the built-in kitchen
  int seeds = 10;                      ///< episodes per scenario
  std::uint64_t first_seed = 1;
  std::vector<std::string> settings;  ///< key=value, as `--set`
  std::string out_dir;       ///< non-empty: every episode's run folder, DIR/<scenario>/seed-N
  std::string person_model;  ///< non-empty: every person walks with this model
  int jobs = 0;              ///< threads; 0: all cores
  std::string shard;         ///< "I/N", empty: all seeds
  /// One fault per mission, drawn from its seed (executive/faults.h
  /// draw_random_fault): `--faults random`.
  bool random_faults = false;
  /// The experience store (experience.h; the CLI's default is to use one).
  /// Writable, each scenario's missions run in seed order against it (the
  /// scenarios in parallel: their keys differ), and every scenario block
  /// gets `learning` (campaign_json.h learning_block). Read-only, missions
  /// only read it. A shard may not write one.
  bool use_experience = false;
  bool experience_read_only = false;
  std::string experience_path;  ///< empty: default_experience_path()
  /// "experience: PATH", when a store is used (for stderr).
  std::function<void(const std::string&)> on_note{};
  /// Called after every mission with the campaign's number of missions and
  /// the mission's success, from the worker threads (concurrently): progress only.
  std::function<void(int total, bool success)> on_mission{};
  /// The scenario files' warnings, once per file, before any mission.
  std::function<void(const std::string&)> on_warning{};
};

/// The episode scenario of seed `seed` (what campaign missions run): every
/// waypoint moved by up to 0.3 m in each axis (where the person's disc stays
/// clear of obstacles), loops started at a random waypoint, walking speeds
/// and dwell ranges scaled by factors in [0.8, 1.25].
Scenario randomise_persons(const Scenario& base, std::uint64_t seed);

/// Runs the campaign and returns its JSON (`strata campaign --json`); with
/// out_dir it also writes every run folder and the campaign report. Throws
/// InputError for bad specs and scenarios, before any mission runs.
nlohmann::json run_campaign(const CampaignSpec& spec);

}  // namespace strata
