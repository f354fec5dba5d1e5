add_library(pourplan_common error.cc hash.cc file_io.cc svg_plot.cc)
add_library(pourplan::common ALIAS pourplan_common)
target_include_directories(pourplan_common PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(pourplan_common PUBLIC Eigen3::Eigen)
pourplan_set_warnings(pourplan_common)

if(POURPLAN_BUILD_TESTS)
  pourplan_add_test(NAME common_test
                    SOURCES test/hash_test.cc test/file_io_test.cc test/svg_plot_test.cc
                    LIBS pourplan_common)
endif()
