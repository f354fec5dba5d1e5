#pragma once
/// \file
/// A rigid body's pose over time, from samples: translation linear and rotation slerped
/// between samples, so the body's velocity at a point is the rigid-body velocity v + w x r
/// of the segment it is in. Sample densely (100 Hz or more) for a smooth motion. Or a
/// continuous motion given as a function (a robot's forward kinematics along a joint
/// trajectory), evaluated at whatever times the simulator asks.

#include <Eigen/Geometry>
#include <functional>
#include <vector>

namespace pourplan::fluid {

class PoseTrajectory {
 public:
  /// A body that never moves.
  static PoseTrajectory Constant(const Eigen::Isometry3d& pose);
  /// Samples at strictly increasing `times` [s]; throws InputError when sizes differ, there
  /// are none, or the times do not increase.
  PoseTrajectory(std::vector<double> times, std::vector<Eigen::Isometry3d> poses);

  /// The pose at t and the twist there (world frame; linear velocity of the body origin).
  using StateFunction = std::function<void(double t, Eigen::Isometry3d* pose, Eigen::Vector3d* linear,
                                           Eigen::Vector3d* angular)>;
  /// A continuous motion over [t0, t1] (t1 > t0), held before and after. `state` is called
  /// only for t in [t0, t1], possibly from several threads at once. Throws InputError for an
  /// empty interval or no function.
  static PoseTrajectory Continuous(double t0, double t1, StateFunction state);

  /// Pose at time t [s] (held before the first and after the last sample).
  Eigen::Isometry3d Pose(double t) const;
  /// Linear velocity of the body origin [m/s] and angular velocity [rad/s], world frame.
  void Twist(double t, Eigen::Vector3d* linear, Eigen::Vector3d* angular) const;
  /// Velocity [m/s] at time t of the world point x moving with the body.
  Eigen::Vector3d PointVelocity(double t, const Eigen::Vector3d& x) const;

  /// True when every sample is the same pose (the body never moves).
  bool IsConstant() const;
  double start_time() const { return times_.front(); }
  double end_time() const { return times_.back(); }
  /// The sample times (for a continuous motion, its t0 and t1).
  const std::vector<double>& times() const { return times_; }

 private:
  PoseTrajectory() = default;
  std::size_t Segment(double t) const;
  std::vector<double> times_;
  std::vector<Eigen::Vector3d> positions_;
  std::vector<Eigen::Quaterniond> rotations_;
  StateFunction state_;  // set for a continuous motion (times_ = {t0, t1})
};

}  // namespace pourplan::fluid
