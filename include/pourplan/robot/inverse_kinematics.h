#pragma once
/// \file
/// Inverse kinematics by damped least squares (Wampler 1986; Buss 2004, "Introduction to
/// Inverse Kinematics with Jacobian Transpose, Pseudoinverse and Damped Least Squares
/// methods"), with joint limits enforced by clamping and seeded random restarts.

#include <Eigen/Geometry>
#include <string>

#include "pourplan/robot/kinematics.h"

namespace pourplan::robot {

struct IkOptions {
  int max_iterations = 300;             ///< per start
  int restarts = 10;                    ///< random starts after the seed, within the limits
  double position_tolerance = 1e-4;     ///< [m]
  double orientation_tolerance = 1e-3;  ///< [rad]
  double damping = 0.05;                ///< lambda of the damped least squares
  double max_step = 0.3;                ///< largest joint change per iteration [rad or m]
  bool position_only = false;           ///< ignore the orientation
  unsigned seed = 1;                    ///< for the restarts
  /// Throws InputError naming the field when an option is out of range.
  void Validate() const;
};

enum class IkStatus { kConverged, kNotConverged };
const char* ToString(IkStatus status);

struct IkSummary {
  IkStatus status = IkStatus::kNotConverged;
  Eigen::VectorXd q;               ///< best configuration found (within limits)
  double position_error = 0.0;     ///< [m]
  double orientation_error = 0.0;  ///< [rad]
  int iterations = 0;              ///< over all starts
  int starts = 0;
  std::string BriefReport() const;
};

/// Finds q with the pose of `link` equal to `target` (world frame), starting at `seed_q`.
/// kNotConverged means the pose was not reached within the options (likely unreachable).
IkSummary SolveIk(const RobotModel& model, int link, const Eigen::Isometry3d& target,
                  const Eigen::VectorXd& seed_q, const IkOptions& options = {},
                  const Eigen::Isometry3d& base_pose = Eigen::Isometry3d::Identity());

}  // namespace pourplan::robot
