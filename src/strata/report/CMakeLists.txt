strata_add_library(report
  SOURCES map_image.cc
          figures.cc
  PUBLIC_DEPS strata_world strata_core PkgConfig::CAIRO
  PRIVATE_DEPS fmt::fmt)

strata_add_test(strata_report_test
  SOURCES test/map_image_test.cc
  DEPS strata_report)
if(TARGET strata_report_test)
  # Only the test links fontconfig directly, to release its caches at exit
  # (LeakSanitizer in the asan preset); libcairo2-dev brings the package.
  pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
  target_link_libraries(strata_report_test PRIVATE PkgConfig::FONTCONFIG)
endif()
