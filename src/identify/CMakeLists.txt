add_library(pourplan_identify pours.cc run_pour.cc sample_file.cc fit.cc model_check.cc)
add_library(pourplan::identify ALIAS pourplan_identify)
target_link_libraries(pourplan_identify PUBLIC pourplan_fluid pourplan_model pourplan_scene PRIVATE nlohmann_json::nlohmann_json)
pourplan_set_warnings(pourplan_identify)

if(POURPLAN_BUILD_TESTS)
  pourplan_add_test(NAME identify_unit_test SOURCES test/pours_test.cc test/sample_file_test.cc test/fit_test.cc
                    LIBS pourplan_identify)
  pourplan_add_test(NAME identify_physics_test SOURCES test/run_pour_test.cc LIBS pourplan_identify LABELS physics)
endif()
