# libFuzzer targets (the `fuzz` preset: clang, ASan + UBSan). `make fuzz` runs
# each for FUZZ_S seconds from its seed corpus in corpus/<target>/.
add_library(strata_fuzz_input STATIC fuzz_input.cc)
target_link_libraries(strata_fuzz_input PRIVATE strata_warnings strata_sanitizers)
target_compile_features(strata_fuzz_input PUBLIC cxx_std_20)

set(STRATA_FUZZ_TARGETS "")
function(strata_add_fuzz_target name)
  add_executable(${name}_fuzz ${name}_fuzz.cc)
  target_link_libraries(${name}_fuzz PRIVATE ${ARGN} strata_fuzz_input strata_warnings
    strata_sanitizers)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  set(STRATA_FUZZ_TARGETS ${STRATA_FUZZ_TARGETS} ${name}_fuzz PARENT_SCOPE)
endfunction()

strata_add_fuzz_target(scenario strata_executive strata_scenario)
strata_add_fuzz_target(ros_map strata_world)
strata_add_fuzz_target(mdp strata_planning)
strata_add_fuzz_target(predicate strata_adaptation)
strata_add_fuzz_target(store_record strata_planning strata_knowledge)
add_custom_target(strata_fuzz_all DEPENDS ${STRATA_FUZZ_TARGETS})
