#include "pourplan/robot/kinematics.h"

#include <algorithm>
#include <cmath>

#include "pourplan/common/error.h"

namespace pourplan::robot {
namespace {

// d(value of joint j)/d q: the dof column it moves and by how much.
inline bool JointColumn(const Joint& j, int* column, double* scale) {
  if (j.type == JointType::kFixed) return false;
  if (j.dof >= 0) {
    *column = j.dof;
    *scale = 1.0;
    return true;
  }
  if (j.mimic_dof >= 0) {
    *column = j.mimic_dof;
    *scale = j.multiplier;
    return true;
  }
  return false;
}

}  // namespace

void ForwardKinematics(const RobotModel& model, const Eigen::VectorXd& q, KinematicsData& data,
                       const Eigen::Isometry3d& base_pose) {
  POURPLAN_DEMAND(q.size() == model.num_dofs());
  const auto& joints = model.joints();
  const std::size_t nl = model.links().size(), nj = joints.size();
  data.link_poses.resize(nl);
  data.joint_axes.resize(nj);
  data.joint_origins.resize(nj);
  data.joint_values.resize(nj);
  data.link_poses[model.base_link()] = base_pose;
  for (std::size_t k = 0; k < nj; ++k) {
    const Joint& j = joints[k];
    double value = 0.0;
    if (j.type != JointType::kFixed) {
      value = j.dof >= 0 ? q[j.dof] : j.mimic_dof >= 0 ? j.multiplier * q[j.mimic_dof] + j.offset : j.rest;
    }
    data.joint_values[k] = value;
    const Eigen::Isometry3d frame = data.link_poses[j.parent_link] * j.origin;
    data.joint_origins[k] = frame.translation();
    data.joint_axes[k] = frame.linear() * j.axis;
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (j.type == JointType::kRevolute || j.type == JointType::kContinuous) {
      motion.linear() = Eigen::AngleAxisd(value, j.axis).toRotationMatrix();
    } else if (j.type == JointType::kPrismatic) {
      motion.translation() = value * j.axis;
    }
    data.link_poses[j.child_link] = frame * motion;
  }
}

Eigen::Matrix3Xd PointJacobian(const RobotModel& model, const KinematicsData& data, int link,
                               const Eigen::Vector3d& point) {
  Eigen::Matrix3Xd jac = Eigen::Matrix3Xd::Zero(3, model.num_dofs());
  for (int k : model.AncestorJoints(link)) {
    const Joint& j = model.joints()[k];
    int col = 0;
    double scale = 0.0;
    if (!JointColumn(j, &col, &scale)) continue;
    if (j.type == JointType::kPrismatic) {
      jac.col(col) += scale * data.joint_axes[k];
    } else {
      jac.col(col) += scale * data.joint_axes[k].cross(point - data.joint_origins[k]);
    }
  }
  return jac;
}

Eigen::Matrix3Xd AngularJacobian(const RobotModel& model, const KinematicsData& data, int link) {
  Eigen::Matrix3Xd jac = Eigen::Matrix3Xd::Zero(3, model.num_dofs());
  for (int k : model.AncestorJoints(link)) {
    const Joint& j = model.joints()[k];
    int col = 0;
    double scale = 0.0;
    if (j.type == JointType::kPrismatic || !JointColumn(j, &col, &scale)) continue;
    jac.col(col) += scale * data.joint_axes[k];
  }
  return jac;
}

ContainerTilt ComputeContainerTilt(const RobotModel& model, const KinematicsData& data, int ee_link,
                                   const Eigen::Isometry3d& grasp) {
  ContainerTilt t;
  t.pose = data.link_poses[ee_link] * grasp;
  const Eigen::Vector3d a = t.pose.linear().col(2);
  t.axis = a;
  t.theta = std::acos(std::clamp(a.z(), -1.0, 1.0));
  const double horizontal = std::hypot(a.x(), a.y());
  t.phi = horizontal > 1e-12 ? std::atan2(a.y(), a.x()) : 0.0;
  // da/dq_j = omega_j x a for every revolute ancestor.
  const Eigen::Matrix3Xd w = AngularJacobian(model, data, ee_link);
  t.d_theta_d_q = Eigen::VectorXd::Zero(model.num_dofs());
  t.d_phi_d_q = Eigen::VectorXd::Zero(model.num_dofs());
  if (horizontal < 1e-9) return t;
  for (int c = 0; c < model.num_dofs(); ++c) {
    const Eigen::Vector3d da = w.col(c).cross(a);
    t.d_theta_d_q[c] = -da.z() / horizontal;  // d acos(a_z) = -d a_z / sqrt(1 - a_z^2)
    t.d_phi_d_q[c] = (a.x() * da.y() - a.y() * da.x()) / (horizontal * horizontal);
  }
  return t;
}

}  // namespace pourplan::robot
