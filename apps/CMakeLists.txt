add_executable(pourplan main.cc cmd_tables.cc cmd_demo.cc cmd_pending.cc cmd_robot.cc table_output.cc)
target_link_libraries(pourplan PRIVATE pourplan_scene pourplan_geometry pourplan_robot CLI11::CLI11
                                       nlohmann_json::nlohmann_json)
pourplan_set_warnings(pourplan)
install(TARGETS pourplan RUNTIME DESTINATION bin)
