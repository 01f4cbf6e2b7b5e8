strata_add_library(report
  SOURCES map_image.cc
  PUBLIC_DEPS strata_world strata_core PkgConfig::CAIRO)

strata_add_test(strata_report_test
  SOURCES test/map_image_test.cc
  DEPS strata_report)
