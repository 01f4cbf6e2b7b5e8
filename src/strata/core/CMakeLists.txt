strata_add_library(core
  SOURCES cpu_time.cc error.cc geometry.cc number_text.cc person_forecast.cc rng.cc version.cc
  PUBLIC_DEPS Eigen3::Eigen)
target_compile_definitions(strata_core PRIVATE STRATA_VERSION_STRING="${PROJECT_VERSION}")

strata_add_test(strata_core_test
  SOURCES test/error_test.cc test/geometry_test.cc test/number_text_test.cc test/rng_test.cc
  DEPS strata_core)
