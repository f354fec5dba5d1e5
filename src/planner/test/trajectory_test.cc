#include "pourplan/planner/trajectory.h"

#include <gtest/gtest.h>

namespace pourplan::planner {
namespace {

TEST(TrajectoryTest, PassesThroughWaypointsAtRestAtBothEnds) {
  std::vector<Eigen::VectorXd> q;
  for (double v : {0.0, 0.1, 0.4, 0.5, 0.5}) q.push_back(Eigen::VectorXd::Constant(2, v));
  const JointTrajectory t(q, 0.5);
  EXPECT_DOUBLE_EQ(t.duration(), 2.0);
  for (std::size_t i = 0; i < q.size(); ++i) EXPECT_NEAR((t.At(0.5 * i) - q[i]).norm(), 0.0, 1e-12);
  EXPECT_NEAR(t.VelocityAt(0.0).norm(), 0.0, 1e-12);
  EXPECT_NEAR(t.VelocityAt(2.0).norm(), 0.0, 1e-12);
  // The velocity is the derivative of the position (finite differences inside a segment).
  for (double s : {0.1, 0.7, 1.3}) {
    const Eigen::VectorXd fd = (t.At(s + 1e-6) - t.At(s - 1e-6)) / 2e-6;
    EXPECT_NEAR((fd - t.VelocityAt(s)).norm(), 0.0, 1e-6) << s;
  }
  // C1: the velocity is continuous across a waypoint.
  EXPECT_NEAR((t.VelocityAt(1.0 - 1e-9) - t.VelocityAt(1.0 + 1e-9)).norm(), 0.0, 1e-6);
}

TEST(TrajectoryTest, ClampsToTheLimits) {
  std::vector<Eigen::VectorXd> q;
  for (double v : {0.0, 1.0, 0.0}) q.push_back(Eigen::VectorXd::Constant(1, v));
  const JointTrajectory t(q, 1.0, Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 0.9));
  for (double s = 0; s <= 2.0; s += 0.05) EXPECT_LE(t.At(s)[0], 0.9 + 1e-12);
}

}  // namespace
}  // namespace pourplan::planner
