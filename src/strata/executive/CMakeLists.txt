strata_add_library(executive
  SOURCES simulator.cc trajectory_csv.cc
  PUBLIC_DEPS strata_scenario strata_hybrid strata_core
  PRIVATE_DEPS fmt::fmt)

strata_add_test(strata_executive_test
  SOURCES test/simulator_test.cc
  DEPS strata_executive)
