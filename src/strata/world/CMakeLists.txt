strata_add_library(world
  SOURCES occupancy_grid.cc distance_field.cc
  PUBLIC_DEPS strata_core)

strata_add_test(strata_world_test
  SOURCES test/distance_field_test.cc
  DEPS strata_world)
