#include "pourplan/fluid/pose_trajectory.h"

#include <algorithm>
#include <cmath>

#include "pourplan/common/error.h"

namespace pourplan::fluid {

PoseTrajectory PoseTrajectory::Constant(const Eigen::Isometry3d& pose) {
  PoseTrajectory t;
  t.times_ = {0.0};
  t.positions_ = {pose.translation()};
  t.rotations_ = {Eigen::Quaterniond(pose.linear()).normalized()};
  return t;
}

PoseTrajectory PoseTrajectory::Continuous(double t0, double t1, StateFunction state) {
  if (!(t1 > t0) || !std::isfinite(t0) || !std::isfinite(t1) || !state)
    throw InputError("pose trajectory: expected a motion over an interval t1 > t0 with a state function");
  PoseTrajectory t;
  t.times_ = {t0, t1};
  t.state_ = std::move(state);
  return t;
}

bool PoseTrajectory::IsConstant() const {
  if (state_) return false;
  for (std::size_t i = 1; i < times_.size(); ++i) {
    if (positions_[i] != positions_[0] || !(rotations_[i].coeffs() == rotations_[0].coeffs())) return false;
  }
  return true;
}

PoseTrajectory::PoseTrajectory(std::vector<double> times, std::vector<Eigen::Isometry3d> poses)
    : times_(std::move(times)) {
  if (times_.empty() || times_.size() != poses.size()) {
    throw InputError("pose trajectory: expected one pose per time and at least one, found " +
                     std::to_string(times_.size()) + " times and " + std::to_string(poses.size()) + " poses");
  }
  for (std::size_t i = 1; i < times_.size(); ++i) {
    if (!(times_[i] > times_[i - 1])) {
      throw InputError("pose trajectory: times[" + std::to_string(i) +
                       "]: expected times strictly increasing");
    }
  }
  for (const auto& p : poses) {
    positions_.push_back(p.translation());
    Eigen::Quaterniond q(p.linear());
    q.normalize();
    // Keep consecutive quaternions in the same hemisphere so slerp takes the short way.
    if (!rotations_.empty() && rotations_.back().dot(q) < 0) q.coeffs() *= -1;
    rotations_.push_back(q);
  }
}

std::size_t PoseTrajectory::Segment(double t) const {
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const std::size_t k = static_cast<std::size_t>(it - times_.begin());
  return k == 0 ? 0 : std::min(k - 1, times_.size() - 2);
}

Eigen::Isometry3d PoseTrajectory::Pose(double t) const {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  if (state_) {
    Eigen::Vector3d v, w;
    state_(std::clamp(t, times_.front(), times_.back()), &pose, &v, &w);
    return pose;
  }
  if (times_.size() == 1 || t <= times_.front()) {
    pose.translation() = positions_.front();
    pose.linear() = rotations_.front().toRotationMatrix();
    return pose;
  }
  if (t >= times_.back()) {
    pose.translation() = positions_.back();
    pose.linear() = rotations_.back().toRotationMatrix();
    return pose;
  }
  const std::size_t k = Segment(t);
  const double f = (t - times_[k]) / (times_[k + 1] - times_[k]);
  pose.translation() = (1 - f) * positions_[k] + f * positions_[k + 1];
  pose.linear() = rotations_[k].slerp(f, rotations_[k + 1]).toRotationMatrix();
  return pose;
}

void PoseTrajectory::Twist(double t, Eigen::Vector3d* linear, Eigen::Vector3d* angular) const {
  linear->setZero();
  angular->setZero();
  if (state_) {
    if (t < times_.front() || t >= times_.back()) return;
    Eigen::Isometry3d pose;
    state_(t, &pose, linear, angular);
    return;
  }
  if (times_.size() == 1 || t < times_.front() || t >= times_.back()) return;
  const std::size_t k = Segment(t);
  const double dt = times_[k + 1] - times_[k];
  *linear = (positions_[k + 1] - positions_[k]) / dt;
  const Eigen::AngleAxisd delta(rotations_[k + 1] * rotations_[k].conjugate());
  *angular = delta.axis() * delta.angle() / dt;
}

Eigen::Vector3d PoseTrajectory::PointVelocity(double t, const Eigen::Vector3d& x) const {
  Eigen::Vector3d v, w;
  Twist(t, &v, &w);
  return v + w.cross(x - Pose(t).translation());
}

}  // namespace pourplan::fluid
