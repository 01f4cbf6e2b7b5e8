# Benchmarks are added by the planning and control work.

add_executable(strata_world_benchmark world_benchmark.cc)
target_link_libraries(strata_world_benchmark PRIVATE strata_world strata_report
  benchmark::benchmark benchmark::benchmark_main strata_warnings)

add_executable(strata_scenario_benchmark scenario_benchmark.cc)
target_link_libraries(strata_scenario_benchmark PRIVATE strata_executive strata_scenario
  benchmark::benchmark benchmark::benchmark_main strata_warnings)
