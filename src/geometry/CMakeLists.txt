add_library(pourplan_geometry container.cc watershed.cc container_tables.cc table_plots.cc)
add_library(pourplan::geometry ALIAS pourplan_geometry)
target_link_libraries(pourplan_geometry PUBLIC pourplan_common PRIVATE TBB::tbb nlohmann_json::nlohmann_json)
pourplan_set_warnings(pourplan_geometry)

if(POURPLAN_BUILD_TESTS)
  pourplan_add_test(NAME geometry_test
                    SOURCES test/container_test.cc test/watershed_test.cc test/tables_test.cc
                    LIBS pourplan_geometry)
endif()
