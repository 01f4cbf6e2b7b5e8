# Whole-program tests: the CLI and the installed package.

# Sanitized static libraries need the sanitizer runtime in the consumer, so the
# package test runs in the normal builds only.
if(NOT STRATA_SANITIZE)
  add_test(NAME install.find_package_consumer
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install.find_package_consumer PROPERTIES TIMEOUT 300)
endif()
