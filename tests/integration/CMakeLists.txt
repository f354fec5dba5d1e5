# End-to-end tests that run the pourplan binary as a user would.
add_executable(cli_test cli_test.cc)
target_link_libraries(cli_test PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE POURPLAN_BINARY="$<TARGET_FILE:pourplan>"
                                           POURPLAN_DATA_DIR="${POURPLAN_DATA_DIR}")
pourplan_set_warnings(cli_test)
add_dependencies(cli_test pourplan)
gtest_discover_tests(cli_test PROPERTIES LABELS integration DISCOVERY_TIMEOUT 60)
