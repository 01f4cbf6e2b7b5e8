# Benchmarks are added by the planning and control work.

add_executable(strata_world_benchmark world_benchmark.cc)
target_link_libraries(strata_world_benchmark PRIVATE strata_world strata_report
  benchmark::benchmark benchmark::benchmark_main strata_warnings)

add_executable(strata_control_benchmark control_bench.cc)
target_link_libraries(strata_control_benchmark PRIVATE strata_control strata_planning strata_scenario
  benchmark::benchmark benchmark::benchmark_main strata_warnings)

add_executable(strata_planning_benchmark planning_bench.cc)
target_link_libraries(strata_planning_benchmark PRIVATE strata_planning strata_scenario strata_world
  benchmark::benchmark benchmark::benchmark_main strata_warnings)
target_compile_definitions(strata_planning_benchmark PRIVATE
  STRATA_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  STRATA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(strata_scenario_benchmark scenario_benchmark.cc)
target_link_libraries(strata_scenario_benchmark PRIVATE strata_executive strata_scenario
  benchmark::benchmark benchmark::benchmark_main strata_warnings)

# The one person forecast and the MPC's spatial query (issue 19).
add_executable(strata_forecast_benchmark forecast_bench.cc)
target_link_libraries(strata_forecast_benchmark PRIVATE strata_control strata_world
  benchmark::benchmark benchmark::benchmark_main strata_warnings)
target_compile_definitions(strata_forecast_benchmark PRIVATE
  STRATA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Writing a run's replay page (issue 15).
add_executable(strata_replay_benchmark replay_benchmark.cc)
target_link_libraries(strata_replay_benchmark PRIVATE strata_report strata_executive strata_scenario
  benchmark::benchmark benchmark::benchmark_main strata_warnings)
