strata_add_library(hybrid
  SOURCES robot.cc
  PUBLIC_DEPS strata_core)

strata_add_test(strata_hybrid_test
  SOURCES test/robot_test.cc
  DEPS strata_hybrid)
