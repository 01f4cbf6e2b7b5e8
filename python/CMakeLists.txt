# The Python package `strata` (issue 17): the compiled module strata._strata
# (pybind11) and the pure-Python part, laid out in the build tree as they are
# installed, so that PYTHONPATH=<build>/python imports the package being built.

set(strata_python_package ${CMAKE_CURRENT_BINARY_DIR}/strata)
# NO_EXTRAS: no link-time optimisation (a serial LTO link of the libraries
# cost more than the module's compilation and warned about it).
pybind11_add_module(strata_python MODULE NO_EXTRAS
  src/module.cc src/planning.cc src/control.cc)
set_target_properties(strata_python PROPERTIES
  OUTPUT_NAME _strata
  LIBRARY_OUTPUT_DIRECTORY ${strata_python_package})
target_include_directories(strata_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(strata_python PRIVATE
  strata_experiment strata_executive strata_scenario strata_planning strata_control
  strata_knowledge strata_core nlohmann_json::nlohmann_json spdlog::spdlog
  strata_warnings strata_sanitizers strata_driver_flags)

set(strata_python_files __init__.py __init__.pyi _strata.pyi py.typed)
foreach(f IN LISTS strata_python_files)
  configure_file(strata/${f} ${strata_python_package}/${f} COPYONLY)
endforeach()

# Debian's layout: <prefix>/lib/python3/dist-packages (not the multiarch libdir).
set(STRATA_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where `cmake --install` puts the strata package, relative to the prefix")
install(TARGETS strata_python LIBRARY DESTINATION ${STRATA_PYTHON_INSTALL_DIR}/strata)
list(TRANSFORM strata_python_files PREPEND strata/)
install(FILES ${strata_python_files} DESTINATION ${STRATA_PYTHON_INSTALL_DIR}/strata)

if(STRATA_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy"
                  RESULT_VARIABLE strata_pytest_missing OUTPUT_QUIET ERROR_QUIET)
  if(strata_pytest_missing)
    message(STATUS "Python tests off: ${Python3_EXECUTABLE} lacks pytest or numpy "
                   "(scripts/install-deps.sh installs python3-pytest and python3-numpy)")
  else()
    set(strata_python_env
        "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "STRATA_BINARY=$<TARGET_FILE:strata>"
        "STRATA_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "STRATA_LOG_LEVEL=warn" "MPLBACKEND=Agg"
        "PYTHONDONTWRITEBYTECODE=1")
    # One CTest test per pytest file, so that CTest's jobs run them side by side.
    foreach(t IN ITEMS scenario run planning control)
      add_test(NAME python.${t}
        COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${t}.py
        WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
      set_tests_properties(python.${t} PROPERTIES ENVIRONMENT "${strata_python_env}" TIMEOUT 300)
    endforeach()
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import matplotlib"
                    RESULT_VARIABLE strata_matplotlib_missing OUTPUT_QUIET ERROR_QUIET)
    if(NOT strata_matplotlib_missing)
      add_test(NAME python.example_compare_learners
        COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/compare_learners.py
                --episodes 60 --seeds 2 --out ${CMAKE_CURRENT_BINARY_DIR}/compare_learners.png
        WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
      set_tests_properties(python.example_compare_learners PROPERTIES
        ENVIRONMENT "${strata_python_env}" TIMEOUT 300)
    endif()
  endif()
endif()
