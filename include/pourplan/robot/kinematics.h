#pragma once
/// \file
/// Forward kinematics, point Jacobians and the held container's tilt, in the Model / Data
/// style: `RobotModel` is constant, `KinematicsData` is the workspace one call fills.
///
/// Frames: poses are in the world frame, which is the robot's base frame moved by
/// `base_pose`. The held container's tilt follows the design notes: its axis a = R e_z,
/// theta = acos(a_z) in [0, pi], phi = atan2(a_y, a_x).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "pourplan/robot/robot_model.h"

namespace pourplan::robot {

struct KinematicsData {
  std::vector<Eigen::Isometry3d> link_poses;   ///< world pose of every link frame
  std::vector<Eigen::Vector3d> joint_axes;     ///< world axis of every joint
  std::vector<Eigen::Vector3d> joint_origins;  ///< world origin of every joint frame
  std::vector<double> joint_values;            ///< value of every joint (0 for fixed ones)
};

/// Fills `data` for configuration q (size model.num_dofs()) [rad or m].
void ForwardKinematics(const RobotModel& model, const Eigen::VectorXd& q, KinematicsData& data,
                       const Eigen::Isometry3d& base_pose = Eigen::Isometry3d::Identity());

/// 3 x num_dofs Jacobian d p / d q of the world point `point` moving with link `link`
/// (after ForwardKinematics).
Eigen::Matrix3Xd PointJacobian(const RobotModel& model, const KinematicsData& data, int link,
                               const Eigen::Vector3d& point);

/// 3 x num_dofs Jacobian of the world rotation of `link`: d(omega)/dq.
Eigen::Matrix3Xd AngularJacobian(const RobotModel& model, const KinematicsData& data, int link);

/// The held container's orientation parameters and their gradients.
struct ContainerTilt {
  double theta = 0.0;  ///< [rad], 0 upright, pi upside down
  double phi = 0.0;    ///< [rad], the direction the opening faces; 0 where theta = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< world axis a
  Eigen::VectorXd d_theta_d_q;  ///< size num_dofs (zero at theta = 0 or pi, where it has no gradient)
  Eigen::VectorXd d_phi_d_q;    ///< size num_dofs (zero where theta = 0 or pi)
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< container frame in the world
};

/// The container held by `ee_link` with `grasp` (container frame in the link frame).
ContainerTilt ComputeContainerTilt(const RobotModel& model, const KinematicsData& data, int ee_link,
                                   const Eigen::Isometry3d& grasp);

}  // namespace pourplan::robot
