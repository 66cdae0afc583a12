# The report and the log of a real `morphnav demo --omniscient` (both policies, about 2 s; the
# full-stack demo's log is read in tests/cli/test_cli_run_log.cpp, and its report is the
# README's picture), checked by
# independent tools: the page in Debian's Chromium driven by playwright-core
# (web/report/test/browser_test.mjs), the logs by @mcap/core + the official Foxglove schemas
# (tests/interop/mcap_check.mjs). The screenshots are kept in test_runs/. The README's picture
# (docs/img/report_cast_arena.png) is the same test's screenshot of a full-stack demo:
#   morphnav demo --out D && node web/report/test/browser_test.mjs D/report.html --screenshot P
find_program(MORPHNAV_NODE_EXE node)
set(runs ${CMAKE_BINARY_DIR}/test_runs)
set(demo ${runs}/demo)
add_test(NAME web.demo_run
  COMMAND sh -c "rm -rf '${demo}' && '$<TARGET_FILE:morphnav>' demo --omniscient --out '${demo}' > '${runs}/demo.txt'")
set_tests_properties(web.demo_run PROPERTIES FIXTURES_SETUP demo_run TIMEOUT 600)
file(MAKE_DIRECTORY ${runs})

add_test(NAME web.report_demo_in_chromium
  COMMAND ${MORPHNAV_NODE_EXE} ${PROJECT_SOURCE_DIR}/web/report/test/browser_test.mjs
          ${demo}/report.html --screenshot ${runs}/report_cast_arena.png)
add_test(NAME web.report_single_run_in_chromium
  COMMAND ${MORPHNAV_NODE_EXE} ${PROJECT_SOURCE_DIR}/web/report/test/browser_test.mjs
          ${demo}/energy-optimal/report.html --screenshot ${runs}/report_energy_optimal.png)
foreach(policy ground-first energy-optimal)
  add_test(NAME web.demo_log_${policy}
    COMMAND ${MORPHNAV_NODE_EXE} mcap_check.mjs indexed ${demo}/${policy}/log.mcap
            ${demo}/${policy}/summary.json
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tests/interop)
  set_tests_properties(web.demo_log_${policy} PROPERTIES FIXTURES_REQUIRED demo_run TIMEOUT 120)
endforeach()
set_tests_properties(web.report_demo_in_chromium web.report_single_run_in_chromium
  PROPERTIES FIXTURES_REQUIRED demo_run TIMEOUT 180)

# A run whose fields are all null or empty (a mission that aborted at once) still renders,
# without console errors (the sample's title also carries "</script>" and HTML).
add_test(NAME web.report_empty_run_in_chromium
  COMMAND sh -c "'${MORPHNAV_NODE_EXE}' test/assemble.mjs test/sample_empty.json '${runs}/report_empty.html' --dist '${CMAKE_BINARY_DIR}/src/bridge/report' && '${MORPHNAV_NODE_EXE}' test/browser_test.mjs '${runs}/report_empty.html'"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/web/report)
set_tests_properties(web.report_empty_run_in_chromium PROPERTIES TIMEOUT 180)
