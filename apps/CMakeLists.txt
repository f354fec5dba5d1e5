add_executable(pourplan main.cc cmd_tables.cc cmd_demo.cc cmd_plan.cc cmd_validate.cc cmd_bench.cc validation_options.cc cmd_robot.cc cmd_simulate.cc cmd_identify.cc cmd_model.cc cmd_view.cc view_folder.cc interrupt.cc table_output.cc)
target_link_libraries(pourplan PRIVATE pourplan_scene pourplan_geometry pourplan_robot pourplan_fluid pourplan_identify pourplan_planner CLI11::CLI11
                                       nlohmann_json::nlohmann_json)
target_compile_definitions(pourplan PRIVATE POURPLAN_VIEWER_DIR="${CMAKE_SOURCE_DIR}/viewer/dist")
pourplan_set_warnings(pourplan)
install(TARGETS pourplan RUNTIME DESTINATION bin)
