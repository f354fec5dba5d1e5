#include "pourplan/fluid/pose_trajectory.h"

#include <gtest/gtest.h>

#include "pourplan/common/error.h"

namespace pourplan::fluid {
namespace {

TEST(PoseTrajectoryTest, InterpolatesAndGivesTheRigidBodyVelocity) {
  std::vector<double> times;
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i <= 100; ++i) {
    const double t = i * 0.01;
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.linear() = Eigen::AngleAxisd(0.8 * t, Eigen::Vector3d::UnitY()).toRotationMatrix();
    p.translation() = Eigen::Vector3d(0.1 * t, 0, 0.05 * t);
    times.push_back(t);
    poses.push_back(p);
  }
  const PoseTrajectory traj(times, poses);
  const double t = 0.437;
  const Eigen::Isometry3d p = traj.Pose(t);
  EXPECT_NEAR((p.translation() - Eigen::Vector3d(0.0437, 0, 0.02185)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(p.linear()).angle(), 0.8 * t, 1e-9);
  // A material point's velocity against the motion of the same point.
  const Eigen::Vector3d body(0.03, 0.01, 0.1);
  const double h = 1e-6;
  const Eigen::Vector3d fd = (traj.Pose(t + h) * body - traj.Pose(t - h) * body) / (2 * h);
  EXPECT_NEAR((traj.PointVelocity(t, p * body) - fd).norm(), 0.0, 1e-6);
  // Held outside the samples, at rest.
  EXPECT_NEAR((traj.Pose(5.0).translation() - Eigen::Vector3d(0.1, 0, 0.05)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(traj.PointVelocity(5.0, Eigen::Vector3d::Zero()).norm(), 0.0, 1e-12);
}

TEST(PoseTrajectoryTest, BadSamplesAreInputErrors) {
  EXPECT_THROW(PoseTrajectory({0.0, 0.0}, {Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()}),
               InputError);
  EXPECT_THROW(PoseTrajectory({0.0}, {}), InputError);
}

}  // namespace
}  // namespace pourplan::fluid
