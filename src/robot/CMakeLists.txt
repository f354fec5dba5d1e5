find_package(urdfdom REQUIRED)
find_package(fcl 0.7 REQUIRED)

add_library(pourplan_robot robot_model.cc kinematics.cc collision.cc inverse_kinematics.cc)
add_library(pourplan::robot ALIAS pourplan_robot)
target_link_libraries(pourplan_robot PUBLIC pourplan_common PRIVATE urdfdom::urdfdom_model fcl tinyxml console_bridge)
pourplan_set_warnings(pourplan_robot)

if(POURPLAN_BUILD_TESTS)
  find_package(orocos_kdl REQUIRED)
  pourplan_add_test(NAME robot_test
                    SOURCES test/robot_model_test.cc test/kinematics_test.cc test/collision_test.cc
                            test/inverse_kinematics_test.cc
                    LIBS pourplan_robot ${orocos_kdl_LIBRARIES})
  target_include_directories(robot_test PRIVATE ${orocos_kdl_INCLUDE_DIRS})
endif()
