# The replay page's and the campaign report's HTML, script and style are files
# in replay/, compiled into the library (embed_text.cmake).
set(strata_page_sources)
foreach(asset IN ITEMS replay.html replay.css replay.js report.html report.css report.js)
  string(REPLACE "." "_" symbol "${asset}")
  set(input ${CMAKE_CURRENT_SOURCE_DIR}/replay/${asset})
  set(output ${CMAKE_CURRENT_BINARY_DIR}/${symbol}_text.cc)
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${input} -DOUTPUT=${output} -DSYMBOL=${symbol}_text
            -P ${PROJECT_SOURCE_DIR}/src/strata/scenario/embed_text.cmake
    DEPENDS ${input} ${PROJECT_SOURCE_DIR}/src/strata/scenario/embed_text.cmake
    COMMENT "Embedding report/replay/${asset}"
    VERBATIM)
  list(APPEND strata_page_sources ${output})
endforeach()

strata_add_library(report
  SOURCES map_image.cc
          figures.cc
          flow_map_figure.cc
          replay_assets.cc
          replay_page.cc
          campaign_report.cc
          ${strata_page_sources}
  PUBLIC_DEPS strata_world strata_core strata_executive strata_scenario PkgConfig::CAIRO
              nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt)

strata_add_test(strata_report_test
  SOURCES test/map_image_test.cc test/replay_page_test.cc
  DEPS strata_report)
if(TARGET strata_report_test)
  # Only the test links fontconfig directly, to release its caches at exit
  # (LeakSanitizer in the asan preset); libcairo2-dev brings the package.
  pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
  target_link_libraries(strata_report_test PRIVATE PkgConfig::FONTCONFIG)
endif()
