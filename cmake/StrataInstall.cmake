# `cmake --install` exports every layer library and the umbrella target
# Strata::strata for find_package(Strata).
# The executable is `strata`, so the umbrella target is strata_all, exported as strata.
add_library(strata_all INTERFACE)
add_library(Strata::strata ALIAS strata_all)
target_link_libraries(strata_all INTERFACE ${STRATA_LIBRARIES})
set_target_properties(strata_all PROPERTIES EXPORT_NAME strata)

install(TARGETS ${STRATA_LIBRARIES} strata_all EXPORT StrataTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/strata DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h" PATTERN "test" EXCLUDE)
install(EXPORT StrataTargets NAMESPACE Strata:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Strata)

include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/StrataConfig.cmake.in
  ${PROJECT_BINARY_DIR}/StrataConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Strata)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/StrataConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/StrataConfig.cmake ${PROJECT_BINARY_DIR}/StrataConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Strata)

# The shipped data, laid out as in the source tree (the plaza scenarios name
# ../data/pedestrians/*.csv relative to their own file): `strata bench mpc`
# reads its default recordings and suite from here (src/strata/cli).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/pedestrians DESTINATION ${CMAKE_INSTALL_DATADIR}/strata/data)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios DESTINATION ${CMAKE_INSTALL_DATADIR}/strata)
