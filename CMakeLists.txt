cmake_minimum_required(VERSION 3.25)
project(Strata VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Hierarchical behaviour planning of autonomous robots among moving people")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STRATA_BUILD_TESTS "Build the GoogleTest suites" ON)
option(STRATA_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(STRATA_PCH "Precompile the headers most translation units parse" ON)
option(STRATA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

include(GNUInstallDirs)
include(cmake/StrataDependencies.cmake)
include(cmake/StrataTargets.cmake)

if(STRATA_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

add_subdirectory(src/strata/core)
add_subdirectory(src/strata/hybrid)
add_subdirectory(src/strata/world)
add_subdirectory(src/strata/scenario)
add_subdirectory(src/strata/planning)
add_subdirectory(src/strata/knowledge)
add_subdirectory(src/strata/control)
add_subdirectory(src/strata/adaptation)
add_subdirectory(src/strata/report)
add_subdirectory(src/strata/executive)
add_subdirectory(src/strata/cli)

if(STRATA_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

include(cmake/StrataInstall.cmake)

if(STRATA_BUILD_TESTS)
  add_subdirectory(tests)
endif()
