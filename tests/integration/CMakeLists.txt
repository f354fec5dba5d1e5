# End-to-end tests that run the pourplan binary as a user would.
add_executable(cli_test cli_test.cc)
target_link_libraries(cli_test PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE POURPLAN_BINARY="$<TARGET_FILE:pourplan>"
                                           POURPLAN_DATA_DIR="${POURPLAN_DATA_DIR}")
pourplan_set_warnings(cli_test)
add_dependencies(cli_test pourplan)
gtest_discover_tests(cli_test TEST_FILTER "-*.Slow*" PROPERTIES LABELS integration DISCOVERY_TIMEOUT 60)
# The CLI tests named Slow*: a plan validated at the scene's own dx (about a minute each).
gtest_discover_tests(cli_test TEST_FILTER "*.Slow*" PROPERTIES LABELS "slow;integration" TIMEOUT 900
                     DISCOVERY_TIMEOUT 60)

# A benchmark row end to end at the scene's own dx (about a minute here): plan it, then
# validate the plan in the full simulator with a floor on the quality (measured 99.3 %).
add_test(NAME slow_bench_row_afar_cylinder_water
         COMMAND sh -c "'$<TARGET_FILE:pourplan>' plan '${POURPLAN_DATA_DIR}/scenes/bench/afar_cylinder_water.yaml' -o slow_row_plan.json && '$<TARGET_FILE:pourplan>' validate '${POURPLAN_DATA_DIR}/scenes/bench/afar_cylinder_water.yaml' slow_row_plan.json -o slow_row_report.json --min-quality 0.97"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(slow_bench_row_afar_cylinder_water PROPERTIES LABELS "slow;integration" TIMEOUT 900)

# The web viewer in a real headless browser (Debian's chromium through playwright-core): the
# page from file://, the canvas, the slider, the plots, broken frame files. Needs the viewer's
# bundle and node_modules (make viewer) and /usr/bin/chromium (make deps-browser); the
# screenshot is left in the build folder.
add_test(NAME viewer_browser_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer_browser_test.sh $<TARGET_FILE:pourplan> ${POURPLAN_DATA_DIR}
                 ${CMAKE_SOURCE_DIR}/viewer ${CMAKE_BINARY_DIR}/viewer-screenshot.png
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(viewer_browser_test PROPERTIES LABELS "integration;browser" TIMEOUT 300)
