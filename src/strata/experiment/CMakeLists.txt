# What the CLI and the Python module share: a scenario with `--set`
# overrides, a mission's run folder, campaigns and their JSON, one planned
# leg, an MDP's learning run and `validate`'s checks.
strata_add_library(experiment
  SOURCES mission_output.cc campaign_json.cc campaign.cc plan_leg.cc scenario_check.cc
          mdp_learn.cc experience.cc
  PUBLIC_DEPS strata_executive strata_scenario strata_planning nlohmann_json::nlohmann_json
  PRIVATE_DEPS strata_report strata_control strata_knowledge strata_hybrid strata_core fmt::fmt
               spdlog::spdlog TBB::tbb)
