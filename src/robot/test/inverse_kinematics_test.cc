#include "pourplan/robot/inverse_kinematics.h"

#include <gtest/gtest.h>

#include <random>

#include "arms.h"

namespace pourplan::robot {
namespace {

TEST(InverseKinematicsTest, RoundTripsOnBothArms) {
  for (const RobotModel* m : {&testing::Panda(), &testing::Clam()}) {
    std::mt19937 rng(4);
    KinematicsData d;
    int converged = 0;
    const int trials = 8;
    for (int trial = 0; trial < trials; ++trial) {
      Eigen::VectorXd q(m->num_dofs()), seed(m->num_dofs());
      for (int i = 0; i < m->num_dofs(); ++i) {
        const double lo = m->LowerLimits()[i], hi = m->UpperLimits()[i];
        q[i] = std::uniform_real_distribution<double>(lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo))(rng);
        seed[i] = std::clamp(q[i] + std::uniform_real_distribution<double>(-0.3, 0.3)(rng), lo, hi);
      }
      ForwardKinematics(*m, q, d);
      const Eigen::Isometry3d target = d.link_poses[m->tip_link()];
      const IkSummary s = SolveIk(*m, m->tip_link(), target, seed);
      if (s.status != IkStatus::kConverged) continue;
      ++converged;
      ForwardKinematics(*m, s.q, d);
      EXPECT_LT((d.link_poses[m->tip_link()].translation() - target.translation()).norm(), 1e-4);
      EXPECT_NO_THROW(m->CheckConfiguration(s.q, "ik result"));
    }
    EXPECT_EQ(converged, trials) << m->name();
  }
}

TEST(InverseKinematicsTest, UnreachableTargetIsAStatusNotAThrow) {
  const RobotModel& m = testing::Panda();
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(3.0, 0.0, 0.5);
  IkOptions o;
  o.restarts = 2;
  Eigen::VectorXd seed(7);
  seed << 0, 0, 0, -1.5, 0, 1.5, 0;
  const IkSummary s = SolveIk(m, m.tip_link(), far, seed, o);
  EXPECT_EQ(s.status, IkStatus::kNotConverged);
  EXPECT_GT(s.position_error, 1.5);
  EXPECT_NO_THROW(m.CheckConfiguration(s.q, "ik result"));
}

}  // namespace
}  // namespace pourplan::robot
