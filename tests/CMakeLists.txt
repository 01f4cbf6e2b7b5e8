# Whole-program tests: the CLI and the installed package.

# The strata binary end to end: exit codes, every file in tests/data/bad/, runs.
strata_add_test(strata_cli_test SOURCES cli_test.cc DEPS nlohmann_json::nlohmann_json)
if(TARGET strata_cli_test)
  target_compile_definitions(strata_cli_test PRIVATE STRATA_BINARY="$<TARGET_FILE:strata>")
  add_dependencies(strata_cli_test strata)
endif()

# `strata campaign` over scenarios, jobs and shards, and `campaign-merge` (issue 13).
strata_add_test(strata_cli_campaign_test SOURCES cli_campaign_test.cc
  DEPS strata_knowledge strata_experiment nlohmann_json::nlohmann_json)
if(TARGET strata_cli_campaign_test)
  target_compile_definitions(strata_cli_campaign_test PRIVATE STRATA_BINARY="$<TARGET_FILE:strata>")
  add_dependencies(strata_cli_campaign_test strata)
endif()

# A 4-shard campaign through a one-node Slurm cluster started by the test
# (issue 13); skipped (exit 77) where Slurm and munge are not installed.
if(STRATA_BUILD_TESTS)
  add_test(NAME slurm.four_shard_campaign
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_cluster_test.sh $<TARGET_FILE:strata>
            ${PROJECT_SOURCE_DIR})
  set_tests_properties(slurm.four_shard_campaign PROPERTIES LABELS slurm SKIP_RETURN_CODE 77
    TIMEOUT 600)
endif()

# `strata bench mpc` JSON keys and `strata kb stats|clear|export` (issue 4).
strata_add_test(strata_cli_kb_bench_test SOURCES cli_kb_bench_test.cc
  DEPS strata_knowledge strata_experiment nlohmann_json::nlohmann_json)
if(TARGET strata_cli_kb_bench_test)
  target_compile_definitions(strata_cli_kb_bench_test PRIVATE STRATA_BINARY="$<TARGET_FILE:strata>"
                             STRATA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(strata_cli_kb_bench_test strata)
endif()

# `strata forecast` on the recorded scenes and the bad track files (issue 19).
strata_add_test(strata_cli_forecast_test SOURCES cli_forecast_test.cc DEPS nlohmann_json::nlohmann_json)
if(TARGET strata_cli_forecast_test)
  target_compile_definitions(strata_cli_forecast_test PRIVATE STRATA_BINARY="$<TARGET_FILE:strata>")
  add_dependencies(strata_cli_forecast_test strata)
endif()

# What a new user meets first (issue 18): logs, sizes, unused keys, PNG maps.
strata_add_test(strata_cli_first_hour_test SOURCES cli_first_hour_test.cc
  DEPS nlohmann_json::nlohmann_json PNG::PNG)
if(TARGET strata_cli_first_hour_test)
  target_compile_definitions(strata_cli_first_hour_test PRIVATE STRATA_BINARY="$<TARGET_FILE:strata>")
  add_dependencies(strata_cli_first_hour_test strata)
endif()

# Sanitized static libraries need the sanitizer runtime in the consumer, so the
# package test runs in the normal builds only.
if(NOT STRATA_SANITIZE)
  # With the Python package, the test also imports it from the prefix (issue 17).
  set(strata_install_python "")
  if(STRATA_PYTHON)
    set(strata_install_python ${Python3_EXECUTABLE})
  endif()
  add_test(NAME install.find_package_consumer
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
            ${strata_install_python})
  set_tests_properties(install.find_package_consumer PROPERTIES TIMEOUT 300)
endif()

# Every command of the README's shell blocks, run against the built binary
# (scripts/check-readme.sh says which lines it skips and why).
add_test(NAME readme.commands
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-readme.sh $<TARGET_FILE:strata> ${PROJECT_SOURCE_DIR}/README.md)
set_tests_properties(readme.commands PROPERTIES TIMEOUT 300 LABELS docs)
if(STRATA_PYTHON)
  # The README's Python lines run with the interpreter the package is built for.
  set_tests_properties(readme.commands PROPERTIES ENVIRONMENT "STRATA_PYTHON3=${Python3_EXECUTABLE}")
endif()

# The experience store under SIGKILL, two writers and a newer schema (issue 16).
strata_add_test(strata_experience_crash_test SOURCES experience_crash_test.cc
  DEPS strata_planning strata_knowledge SQLite::SQLite3)

# The replay page and the campaign report in headless Chromium (issue 15).
add_subdirectory(browser)

# 1000 missions in one process (issue 16): memory and determinism. Label
# `soak`, left out of `make test` (scripts/run-tests.sh); `make soak` runs it.
if(STRATA_BUILD_TESTS)
  add_executable(strata_soak_test soak_test.cc)
  target_link_libraries(strata_soak_test PRIVATE strata_executive strata_scenario spdlog::spdlog GTest::gtest
    strata_warnings strata_sanitizers strata_driver_flags)
  add_test(NAME soak.thousand_missions COMMAND strata_soak_test)
  set_tests_properties(soak.thousand_missions PROPERTIES LABELS soak TIMEOUT 3600)
endif()
