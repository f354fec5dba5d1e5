#include "pourplan/fluid/solids.h"

#include <algorithm>
#include <cmath>

namespace pourplan::fluid {

ContainerSolid::ContainerSolid(std::string name, geometry::Container container, PoseTrajectory motion)
    : name_(std::move(name)), container_(std::move(container)), motion_(std::move(motion)) {}

double ContainerSolid::Distance(const Eigen::Vector3d& x, double t) const {
  return container_.SignedDistance(motion_.Pose(t).inverse() * x);
}

Eigen::Vector3d ContainerSolid::Velocity(const Eigen::Vector3d& x, double t) const {
  return motion_.PointVelocity(t, x);
}

double ContainerSolid::Thinnest() const {
  return std::min(container_.spec().wall_thickness, container_.spec().base_thickness);
}

Eigen::Vector3d ContainerSolid::Carry(const Eigen::Vector3d& x, double t0, double t1) const {
  return motion_.Pose(t1) * (motion_.Pose(t0).inverse() * x);
}

void ContainerSolid::Bounds(double t, Eigen::Vector3d* centre, double* radius) const {
  const double lo = -container_.spec().base_thickness, hi = container_.height();
  *centre = motion_.Pose(t) * Eigen::Vector3d(0, 0, 0.5 * (lo + hi));
  *radius = std::hypot(container_.max_outer_radius(), 0.5 * (hi - lo));
}

bool ContainerSolid::InsideBoundingVolume(const Eigen::Vector3d& x, double t) const {
  return container_.InsideBoundingVolume(motion_.Pose(t).inverse() * x);
}

BoxSolid::BoxSolid(std::string name, const Eigen::Vector3d& size, const Eigen::Isometry3d& pose)
    : name_(std::move(name)), half_(0.5 * size), pose_(pose), inverse_(pose.inverse()) {}

double BoxSolid::Distance(const Eigen::Vector3d& x, double) const {
  const Eigen::Vector3d q = (inverse_ * x).cwiseAbs() - half_;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

}  // namespace pourplan::fluid
