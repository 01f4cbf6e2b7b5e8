# scenarios/kitchen.yaml is compiled into the library as the built-in default.
set(kitchen_yaml ${PROJECT_SOURCE_DIR}/scenarios/kitchen.yaml)
set(kitchen_cc ${CMAKE_CURRENT_BINARY_DIR}/kitchen_yaml_text.cc)
add_custom_command(
  OUTPUT ${kitchen_cc}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${kitchen_yaml} -DOUTPUT=${kitchen_cc}
          -DSYMBOL=kitchen_yaml_text -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  DEPENDS ${kitchen_yaml} ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  COMMENT "Embedding scenarios/kitchen.yaml"
  VERBATIM)

strata_add_library(scenario
  SOURCES yaml_field.cc scenario.cc crowd.cc builtin_kitchen.cc ${kitchen_cc}
  PUBLIC_DEPS strata_world strata_hybrid strata_core yaml-cpp
  PRIVATE_DEPS fmt::fmt)

strata_add_test(strata_scenario_test
  SOURCES test/yaml_field_test.cc test/scenario_test.cc
  DEPS strata_scenario)
