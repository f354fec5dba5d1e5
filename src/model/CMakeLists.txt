add_library(pourplan_model reduced_model.cc identification.cc)
add_library(pourplan::model ALIAS pourplan_model)
target_link_libraries(pourplan_model PUBLIC pourplan_geometry PRIVATE TBB::tbb)
pourplan_set_warnings(pourplan_model)

if(POURPLAN_BUILD_TESTS)
  pourplan_add_test(NAME model_test SOURCES test/reduced_model_test.cc test/identification_test.cc
                    LIBS pourplan_model)
endif()
