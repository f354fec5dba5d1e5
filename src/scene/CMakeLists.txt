add_library(pourplan_scene yaml_reader.cc container_file.cc scene_file.cc scene_world.cc model_file.cc pose_file.cc numeric_csv.cc tilt_file.cc fluid_world.cc plan_setup.cc plan_file.cc validation.cc view_data.cc report_html.cc full_sim_planner.cc particle_frames.cc)
add_library(pourplan::scene ALIAS pourplan_scene)
target_link_libraries(pourplan_scene PUBLIC pourplan_geometry pourplan_robot pourplan_model pourplan_fluid pourplan_planner nlohmann_json::nlohmann_json PRIVATE yaml-cpp)
target_compile_definitions(pourplan_scene PRIVATE POURPLAN_DATA_DIR="${POURPLAN_DATA_DIR}")
pourplan_set_warnings(pourplan_scene)

if(POURPLAN_BUILD_TESTS)
  pourplan_add_test(NAME scene_test
                    SOURCES test/container_file_test.cc test/scene_file_test.cc test/scene_world_test.cc test/model_file_test.cc test/pose_file_test.cc test/validation_test.cc test/particle_frames_test.cc
                    LIBS pourplan_scene yaml-cpp)
endif()
