#pragma once
/// \file
/// The continuous joint trajectory of a plan: a C1 cubic Hermite spline through the
/// waypoints q_0 .. q_{N-1} at t_i = i dt, tangents by central differences (Catmull-Rom) and
/// zero at both ends (the arm starts and ends at rest). What `--poses` samples and what
/// validation replays.

#include <Eigen/Core>
#include <vector>

namespace pourplan::planner {

class JointTrajectory {
 public:
  /// `waypoints` (at least 2, equal sizes) at a spacing of `dt` [s] > 0; positions are
  /// clamped to [lower, upper] when those are given (same size as a waypoint).
  JointTrajectory(std::vector<Eigen::VectorXd> waypoints, double dt, Eigen::VectorXd lower = {},
                  Eigen::VectorXd upper = {});
  double duration() const { return dt_ * static_cast<double>(q_.size() - 1); }
  /// The configuration at time t [s] (clamped to [0, duration]).
  Eigen::VectorXd At(double t) const;
  /// Its time derivative [rad/s].
  Eigen::VectorXd VelocityAt(double t) const;

 private:
  std::vector<Eigen::VectorXd> q_, m_;
  double dt_ = 0.0;
  Eigen::VectorXd lower_, upper_;
};

}  // namespace pourplan::planner
