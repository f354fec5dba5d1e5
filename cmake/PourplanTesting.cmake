# pourplan_add_test(NAME name SOURCES a.cc b.cc LIBS lib... [LABELS unit|slow|integration])
# One gtest executable registered with CTest; gtest_discover_tests gives one CTest entry per
# test case so ctest -R can pick single cases.
include(GoogleTest)
function(pourplan_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  # Tests beside a module may use its private headers.
  target_include_directories(${ARG_NAME} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${ARG_NAME} PRIVATE POURPLAN_TEST_DATA_DIR="${POURPLAN_DATA_DIR}")
  pourplan_set_warnings(${ARG_NAME})
  gtest_discover_tests(${ARG_NAME} PROPERTIES LABELS "${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()
