strata_add_library(adaptation
  SOURCES message.cc component.cc system.cc component_registry.cc predicate.cc
          mode_switch_diagram.cc mode_controller.cc
  PUBLIC_DEPS strata_core
  PRIVATE_DEPS yaml-cpp muparser::muparser)

strata_add_test(strata_adaptation_test
  SOURCES test/message_test.cc test/component_test.cc test/system_test.cc
          test/component_registry_test.cc test/predicate_test.cc
          test/mode_switch_diagram_test.cc test/mode_controller_test.cc
  DEPS strata_adaptation yaml-cpp)

if(STRATA_BUILD_BENCHMARKS)
  add_executable(strata_adaptation_benchmark bench/adaptation_benchmark.cc)
  target_link_libraries(strata_adaptation_benchmark PRIVATE strata_adaptation
    benchmark::benchmark_main strata_warnings)
  target_compile_definitions(strata_adaptation_benchmark PRIVATE
    STRATA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
