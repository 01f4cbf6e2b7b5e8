strata_add_library(world
  SOURCES occupancy_grid.cc distance_field.cc shapes.cc ros_map.cc pgm.cc png.cc connectivity.cc
          pedestrian_tracks.cc
  PUBLIC_DEPS strata_core
  PRIVATE_DEPS yaml-cpp PNG::PNG)

strata_add_test(strata_world_test
  SOURCES test/distance_field_test.cc test/shapes_test.cc test/ros_map_test.cc
          test/connectivity_test.cc test/places_test.cc test/png_map_test.cc
          test/pedestrian_tracks_test.cc
  DEPS strata_world PNG::PNG)
