# Browser tests (label `browser`): the replay page of a kitchen run and the
# report of a small campaign in headless Chromium, driven by puppeteer-core
# (tests/browser/package.json; scripts/install-deps.sh installs Debian's
# chromium and runs npm ci here). Nothing is installed at test time; a machine
# without Chromium, node or the npm packages skips them with the reason.
set(browser_out ${CMAKE_CURRENT_BINARY_DIR})
set(browser_src ${CMAKE_CURRENT_SOURCE_DIR})
find_program(STRATA_NODE node)

add_test(NAME browser.kitchen_run
  COMMAND strata run --out ${browser_out}/kitchen)
set_tests_properties(browser.kitchen_run PROPERTIES
  FIXTURES_SETUP strata_browser_kitchen LABELS browser TIMEOUT 120)

add_test(NAME browser.plaza_run
  COMMAND strata run ${PROJECT_SOURCE_DIR}/scenarios/plaza_zara.yaml --seed 10003
          --set executive.max_mission_s=30 --out ${browser_out}/plaza)
set_tests_properties(browser.plaza_run PROPERTIES
  FIXTURES_SETUP strata_browser_plaza LABELS browser TIMEOUT 120)

set(browser_seeds 3)
add_test(NAME browser.campaign_run
  COMMAND strata campaign --seeds ${browser_seeds} --out ${browser_out}/campaign)
set_tests_properties(browser.campaign_run PROPERTIES
  FIXTURES_SETUP strata_browser_campaign LABELS browser TIMEOUT 300)

if(STRATA_NODE)
  add_test(NAME browser.replay_page
    COMMAND ${CMAKE_COMMAND} -E env STRATA_RUN_DIR=${browser_out}/kitchen
            STRATA_SCREENSHOT=${browser_out}/replay-screenshot.png
            ${STRATA_NODE} ${browser_src}/replay.test.mjs)
  add_test(NAME browser.crowd_replay
    COMMAND ${CMAKE_COMMAND} -E env STRATA_RUN_DIR=${browser_out}/plaza
            ${STRATA_NODE} ${browser_src}/crowd.test.mjs)
  add_test(NAME browser.campaign_report
    COMMAND ${CMAKE_COMMAND} -E env STRATA_CAMPAIGN_DIR=${browser_out}/campaign
            STRATA_CAMPAIGN_SEEDS=${browser_seeds}
            ${STRATA_NODE} ${browser_src}/report.test.mjs)
else()
  set(skip_message "SKIP: node is not installed (scripts/install-deps.sh installs nodejs and npm)")
  add_test(NAME browser.replay_page COMMAND sh -c "echo '${skip_message}'; exit 77")
  add_test(NAME browser.crowd_replay
    COMMAND ${CMAKE_COMMAND} -E env STRATA_RUN_DIR=${browser_out}/plaza
            ${STRATA_NODE} ${browser_src}/crowd.test.mjs)
  add_test(NAME browser.campaign_report COMMAND sh -c "echo '${skip_message}'; exit 77")
  add_test(NAME browser.crowd_replay COMMAND sh -c "echo '${skip_message}'; exit 77")
endif()
set_tests_properties(browser.replay_page PROPERTIES
  FIXTURES_REQUIRED strata_browser_kitchen LABELS browser SKIP_RETURN_CODE 77 TIMEOUT 120)
set_tests_properties(browser.campaign_report PROPERTIES
  FIXTURES_REQUIRED strata_browser_campaign LABELS browser SKIP_RETURN_CODE 77 TIMEOUT 120)
set_tests_properties(browser.crowd_replay PROPERTIES
  FIXTURES_REQUIRED strata_browser_plaza LABELS browser SKIP_RETURN_CODE 77 TIMEOUT 120)
