strata_add_library(executive
  SOURCES simulator.cc social_metrics.cc trajectory_csv.cc task_list.cc world_components.cc evasion.cc
          person_trails.cc way_map.cc
          control_components.cc planner_component.cc mission.cc run_json.cc settings.cc
          faults.cc fault_solver.cc mission_experience.cc
  PUBLIC_DEPS strata_scenario strata_hybrid strata_core strata_adaptation
              nlohmann_json::nlohmann_json
  PRIVATE_DEPS strata_planning strata_control strata_knowledge fmt::fmt spdlog::spdlog yaml-cpp)

strata_add_test(strata_executive_test
  SOURCES test/simulator_test.cc test/social_metrics_test.cc
  DEPS strata_executive)

strata_add_test(strata_mission_test
  SOURCES test/mission_test.cc test/scenario_suite_test.cc test/crowd_mission_test.cc
          test/faults_test.cc test/mission_experience_test.cc
  DEPS strata_executive strata_knowledge strata_planning nlohmann_json::nlohmann_json)

strata_add_test(strata_evasion_test
  SOURCES test/evasion_test.cc test/way_map_test.cc
  DEPS strata_executive)
