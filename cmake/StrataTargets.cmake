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

set(STRATA_LIBRARIES "" CACHE INTERNAL "")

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
    strata_warnings strata_sanitizers)
  target_compile_definitions(${name} PRIVATE
    STRATA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STRATA_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES ENVIRONMENT "STRATA_LOG_LEVEL=warn")
endfunction()
