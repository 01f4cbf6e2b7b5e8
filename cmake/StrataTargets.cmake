# Warning and sanitizer flags as INTERFACE targets, so each target opts in
# explicitly and nothing leaks into consumers of the installed package.
add_library(strata_warnings INTERFACE)
target_compile_options(strata_warnings INTERFACE -Wall -Wextra -Wpedantic)

add_library(strata_sanitizers INTERFACE)
if(STRATA_SANITIZE)
  target_compile_options(strata_sanitizers INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(strata_sanitizers INTERFACE -fsanitize=address,undefined)
endif()
if(STRATA_FUZZ)
  # Coverage instrumentation for libFuzzer in every library; the fuzz targets
  # alone link libFuzzer's main (tests/fuzz/CMakeLists.txt).
  target_compile_options(strata_sanitizers INTERFACE -fsanitize=fuzzer-no-link)
endif()

# Code that only drives the libraries (test bodies, the CLI's option handling)
# is built at -O1 in optimised builds: most of its compile time is GCC's
# optimiser working on GoogleTest's and CLI11's generated code, and nothing in
# it is hot. The libraries it calls keep the build type's flags.
add_library(strata_driver_flags INTERFACE)
target_compile_options(strata_driver_flags INTERFACE $<$<CONFIG:Release,RelWithDebInfo>:-O1>)

set(STRATA_LIBRARIES "" CACHE INTERNAL "")

# Precompiled headers. Almost every translation unit parses Eigen/Core (Vec2 is
# an Eigen vector) and the same standard headers, a third parse yaml-cpp, and
# every test parses GoogleTest: parsed once per build instead of once per file,
# they were about a quarter of a clean build's CPU time. Two headers, because a precompiled header
# is only valid for the flags it was built with (-fPIC for the libraries; and
# -Wpedantic, which changes the predefined macros).
if(STRATA_PCH)
  set(strata_pch_headers <Eigen/Core> <yaml-cpp/yaml.h> <algorithm> <array> <cmath> <cstdint> <functional> <map>
    <memory> <optional> <span> <string> <string_view> <utility> <vector>)
  add_library(strata_pch_library STATIC ${PROJECT_SOURCE_DIR}/cmake/pch.cc)
  target_link_libraries(strata_pch_library PRIVATE Eigen3::Eigen yaml-cpp strata_warnings strata_sanitizers)
  target_compile_features(strata_pch_library PRIVATE cxx_std_20)
  set_target_properties(strata_pch_library PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_precompile_headers(strata_pch_library PRIVATE ${strata_pch_headers})
  if(STRATA_BUILD_TESTS)
    add_library(strata_pch_test STATIC ${PROJECT_SOURCE_DIR}/cmake/pch.cc)
    target_link_libraries(strata_pch_test PRIVATE Eigen3::Eigen yaml-cpp GTest::gtest strata_warnings
      strata_sanitizers strata_driver_flags)
    target_compile_features(strata_pch_test PRIVATE cxx_std_20)
    target_precompile_headers(strata_pch_test PRIVATE ${strata_pch_headers} <gtest/gtest.h>)
  endif()
endif()

# strata_add_library(NAME layer SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
# One static library per layer folder: strata_<layer>, alias Strata::<layer>.
function(strata_add_library layer)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target strata_${layer})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(Strata::${layer} ALIAS ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS}
    PRIVATE ${ARG_PRIVATE_DEPS} $<BUILD_INTERFACE:strata_warnings> $<BUILD_INTERFACE:strata_sanitizers>)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${layer} POSITION_INDEPENDENT_CODE ON)
  if(STRATA_PCH)
    target_precompile_headers(${target} REUSE_FROM strata_pch_library)
  endif()
  set(STRATA_LIBRARIES ${STRATA_LIBRARIES} ${target} CACHE INTERNAL "")
endfunction()

# strata_add_test(NAME SOURCES ... DEPS ...): a GoogleTest executable whose
# tests are discovered when CTest runs (not at build time, which keeps builds short).
function(strata_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  if(NOT STRATA_BUILD_TESTS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main
    strata_warnings strata_sanitizers strata_driver_flags)
  if(STRATA_PCH)
    target_precompile_headers(${name} REUSE_FROM strata_pch_test)
  endif()
  target_compile_definitions(${name} PRIVATE
    STRATA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STRATA_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES ENVIRONMENT "STRATA_LOG_LEVEL=warn")
endfunction()
