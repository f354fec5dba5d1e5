#pragma once
/// \file
/// From a scene to the robot module's objects: the arm, its collision bodies with the held
/// source container attached at the grasp, and the collision world (table, obstacles and the
/// target container's outer hull).

#include "pourplan/robot/collision.h"
#include "pourplan/robot/robot_model.h"
#include "pourplan/scene/scene.h"

namespace pourplan::scene {

/// The robot's bodies plus the held container (its outer hull, opening closed) on the end
/// effector at `scene.source.grasp`. The held container is body `RobotCollision::size() - 1`.
robot::RobotCollision BuildRobotCollision(const Scene& scene);

/// The table (when the scene has one), every obstacle, and the target container's outer hull.
robot::CollisionWorld BuildCollisionWorld(const Scene& scene);

/// The source container's frame in the world with the arm at joint positions q [rad]
/// (size num_dofs): the end effector's pose times the grasp.
Eigen::Isometry3d SourceContainerPose(const Scene& scene, const Eigen::VectorXd& q);

/// The scene's robot base pose in the world.
inline Eigen::Isometry3d RobotBasePose(const Scene& scene) {
  return scene.robot.base_pose.ToIsometry();
}

}  // namespace pourplan::scene
