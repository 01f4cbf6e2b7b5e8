# Whole-program tests: the CLI and the installed package.

# The strata binary end to end: exit codes, every file in tests/data/bad/, runs.
strata_add_test(strata_cli_test SOURCES cli_test.cc DEPS nlohmann_json::nlohmann_json)
if(TARGET strata_cli_test)
  target_compile_definitions(strata_cli_test PRIVATE STRATA_BINARY="$<TARGET_FILE:strata>")
  add_dependencies(strata_cli_test strata)
endif()

# `strata bench mpc` JSON keys and `strata kb stats|clear|export` (issue 4).
strata_add_test(strata_cli_kb_bench_test SOURCES cli_kb_bench_test.cc
  DEPS strata_knowledge nlohmann_json::nlohmann_json)
if(TARGET strata_cli_kb_bench_test)
  target_compile_definitions(strata_cli_kb_bench_test PRIVATE STRATA_BINARY="$<TARGET_FILE:strata>")
  add_dependencies(strata_cli_kb_bench_test strata)
endif()

# Sanitized static libraries need the sanitizer runtime in the consumer, so the
# package test runs in the normal builds only.
if(NOT STRATA_SANITIZE)
  add_test(NAME install.find_package_consumer
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install.find_package_consumer PROPERTIES TIMEOUT 300)
endif()

# The experience store under SIGKILL, two writers and a newer schema (issue 16).
strata_add_test(strata_experience_crash_test SOURCES experience_crash_test.cc
  DEPS strata_planning strata_knowledge SQLite::SQLite3)
