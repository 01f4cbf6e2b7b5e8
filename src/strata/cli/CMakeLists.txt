add_executable(strata
  main.cc
  plan_command.cc
  plan_figure.cc
  mdp_command.cc
  run_command.cc
  validate_command.cc
  map_command.cc
  bench_command.cc kb_command.cc
  campaign_command.cc campaign_merge_command.cc
  forecast_command.cc)
target_link_libraries(strata PRIVATE strata_control strata_knowledge strata_planning)
target_link_libraries(strata PRIVATE
  strata_core strata_world
  strata_planning
  strata_scenario strata_executive
  strata_report strata_experiment
  CLI11::CLI11 spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json TBB::tbb
  strata_warnings strata_sanitizers strata_driver_flags)
# CLI11 2.1 is header-only and defines its validators as namespace-scope
# objects, so every file that includes it compiles all of them again (5 to 8 s a
# file): the command files are compiled together, two translation units in all.
set_target_properties(strata PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
# Where `strata bench` finds the shipped data (data/, scenarios/): the install
# tree's share/strata relative to the installed binary, else this source tree.
file(RELATIVE_PATH strata_data_from_bindir "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_DATADIR}/strata")
target_compile_definitions(strata PRIVATE STRATA_DATA_FROM_BINDIR="${strata_data_from_bindir}"
  STRATA_BUILD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(TARGETS strata RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
