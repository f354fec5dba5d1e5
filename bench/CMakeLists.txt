add_executable(bench_tables bench_tables.cc)
target_link_libraries(bench_tables PRIVATE pourplan_scene pourplan_geometry benchmark::benchmark)
pourplan_set_warnings(bench_tables)

find_package(orocos_kdl REQUIRED)
add_executable(bench_robot bench_robot.cc)
target_link_libraries(bench_robot PRIVATE pourplan_scene pourplan_robot benchmark::benchmark ${orocos_kdl_LIBRARIES})
target_include_directories(bench_robot PRIVATE ${orocos_kdl_INCLUDE_DIRS})
pourplan_set_warnings(bench_robot)

add_executable(bench_simulator bench_simulator.cc)
target_link_libraries(bench_simulator PRIVATE pourplan_scene pourplan_fluid benchmark::benchmark)
pourplan_set_warnings(bench_simulator)
