#pragma once
/// \file
/// A robot arm read from URDF: the kinematic chain from a base link to a tip (end-effector)
/// link, every link rigidly or kinematically attached below the base, joint limits and
/// velocity limits, and primitive collision shapes. The constant half of the Model / Data
/// split (kinematics.h holds the mutable half).

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace pourplan::robot {

enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };
const char* ToString(JointType type);

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< child frame at q = 0, in parent
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           ///< unit, in the joint frame
  double lower = 0.0, upper = 0.0;                           ///< [rad] or [m]; +-inf for continuous joints
  double velocity = 0.0;                                     ///< [rad/s] or [m/s]
  /// Index into the configuration vector q for a joint on the base-tip chain; -1 otherwise.
  int dof = -1;
  /// For a mimic joint: the dof it follows, value = multiplier * q[mimic_dof] + offset.
  int mimic_dof = -1;
  double multiplier = 1.0, offset = 0.0;
  /// Value used for a moving joint that is neither on the chain nor a mimic (0 clamped into
  /// its limits).
  double rest = 0.0;
};

/// A primitive collision shape in its link's frame.
struct CollisionShape {
  enum class Type { kSphere, kBox, kCylinder, kCapsule };
  Type type = Type::kSphere;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< shape centre and axis (z)
  Eigen::Vector3d size = Eigen::Vector3d::Zero();            ///< box full extents [m]
  double radius = 0.0;                                       ///< [m]
  double length = 0.0;  ///< cylinder length, capsule straight part, along z [m]
};

struct Link {
  std::string name;
  int parent_joint = -1;  ///< -1 for the base link
  std::vector<CollisionShape> shapes;
};

class RobotModel {
 public:
  /// Reads `urdf` and keeps the subtree below `base_link`; the chain base -> `tip_link` gives
  /// the degrees of freedom. Throws InputError (naming the file, link or joint) for malformed
  /// XML, a missing link, a tip not below the base, a chain joint without limits, mesh
  /// collision geometry, or a mimic joint whose source joint is not below the base.
  static RobotModel FromUrdfFile(const std::filesystem::path& urdf, const std::string& base_link,
                                 const std::string& tip_link);
  /// As FromUrdfFile, from text; `source` names it in errors.
  static RobotModel FromUrdfString(const std::string& xml, const std::string& source,
                                   const std::string& base_link, const std::string& tip_link);

  const std::string& name() const { return name_; }
  int num_dofs() const { return static_cast<int>(dof_joints_.size()); }
  const std::vector<Link>& links() const { return links_; }
  /// Joints in topological order (a parent's joint before its children's).
  const std::vector<Joint>& joints() const { return joints_; }
  /// Joint index of each dof, in chain order base -> tip.
  const std::vector<int>& dof_joints() const { return dof_joints_; }
  int base_link() const { return base_link_; }
  int tip_link() const { return tip_link_; }
  /// Link index by name; throws InputError listing the links when there is none.
  int LinkIndex(const std::string& name) const;
  /// Joint indices from the base down to `link`'s parent joint (ancestors first).
  const std::vector<int>& AncestorJoints(int link) const { return ancestors_[link]; }
  /// True when the links are the same or one is the other's parent (skipped for self-collision).
  bool Adjacent(int link_a, int link_b) const;

  Eigen::VectorXd LowerLimits() const;
  Eigen::VectorXd UpperLimits() const;
  Eigen::VectorXd VelocityLimits() const;
  std::vector<std::string> DofNames() const;

  /// Throws InputError when q has the wrong size, a NaN, or leaves the joint limits by more
  /// than `tolerance`; `what` names q in the message ("robot.start_joints").
  void CheckConfiguration(const Eigen::VectorXd& q, const std::string& what, double tolerance = 1e-9) const;

 private:
  std::string name_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<int> dof_joints_;
  std::vector<std::vector<int>> ancestors_;
  int base_link_ = -1;
  int tip_link_ = -1;
};

}  // namespace pourplan::robot

namespace pourplan::robot {

/// The URDF's root link and its only leaf link, as default chain ends for a plain arm.
/// Throws InputError when the file is not a URDF, or when there are several leaves
/// (naming them: the caller must then choose the tip).
std::pair<std::string, std::string> DefaultChainEnds(const std::filesystem::path& urdf);

}  // namespace pourplan::robot
