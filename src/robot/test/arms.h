#pragma once
// The built-in arms, loaded once per test process.

#include <string>

#include "pourplan/robot/robot_model.h"

namespace pourplan::robot::testing {

inline std::string RobotsDir() {
  return std::string(POURPLAN_TEST_DATA_DIR) + "/robots/";
}

inline const RobotModel& Panda() {
  static const RobotModel m =
      RobotModel::FromUrdfFile(RobotsDir() + "panda_like.urdf", "panda_link0", "panda_flange");
  return m;
}

inline const RobotModel& Clam() {
  static const RobotModel m =
      RobotModel::FromUrdfFile(RobotsDir() + "clam_like.urdf", "base_link", "gripper_tool");
  return m;
}

}  // namespace pourplan::robot::testing
