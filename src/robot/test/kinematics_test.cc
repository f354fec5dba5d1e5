#include "pourplan/robot/kinematics.h"

#include <gtest/gtest.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <random>

#include "arms.h"

namespace pourplan::robot {
namespace {

using testing::Clam;
using testing::Panda;

Eigen::VectorXd RandomQ(const RobotModel& m, std::mt19937& rng) {
  Eigen::VectorXd q(m.num_dofs());
  for (int i = 0; i < m.num_dofs(); ++i) {
    q[i] = std::uniform_real_distribution<double>(m.LowerLimits()[i], m.UpperLimits()[i])(rng);
  }
  return q;
}

Eigen::Matrix3d Rpy(double r, double p, double y) {
  return (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

TEST(KinematicsTest, PandaFlangeAtHandComputedPoses) {
  const RobotModel& m = Panda();
  KinematicsData d;
  const int flange = m.LinkIndex("panda_flange");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  ForwardKinematics(m, q, d);
  // The URDF writes its quarter turns as 1.570796 rad, so positions agree to ~1e-7 m.
  constexpr double kTol = 1e-6;
  // All joints at zero: the arm stands straight up; the flange points down (Rx(pi)).
  EXPECT_NEAR((d.link_poses[flange].translation() - Eigen::Vector3d(0.088, 0, 0.926)).norm(), 0.0, kTol);
  EXPECT_NEAR((d.link_poses[flange].linear() - Rpy(M_PI, 0, 0)).norm(), 0.0, 1e-5);
  // Joint 1 a quarter turn: the same pose turned about the base z axis.
  q[0] = M_PI / 2;
  ForwardKinematics(m, q, d);
  EXPECT_NEAR((d.link_poses[flange].translation() - Eigen::Vector3d(0, 0.088, 0.926)).norm(), 0.0, kTol);
  // Joint 2 a quarter turn about world +y at the shoulder (0, 0, 0.333): (0.088, 0.593) above
  // the shoulder becomes (0.593, -0.088).
  q.setZero();
  q[1] = M_PI / 2;
  ForwardKinematics(m, q, d);
  EXPECT_NEAR((d.link_poses[flange].translation() - Eigen::Vector3d(0.593, 0, 0.245)).norm(), 0.0, kTol);
}

TEST(KinematicsTest, ClamToolMatchesTheTransformsComposedByHand) {
  // The ClamArm's joint table (origin xyz, rpy, axis), composed here with plain matrices.
  struct Row {
    Eigen::Vector3d xyz, rpy, axis;
  };
  const Row rows[7] = {{{0, 0, 0.05}, {0, 1.570795, 0}, {-1, 0, 0}},
                       {{-0.041, 0.0021, 0}, {-1.570795, 0, 1.570795}, {1, 0, 0}},
                       {{-0.002, 0, 0.1206}, {3.14159, 1.570795, 0}, {-1, 0, 0}},
                       {{-0.035, 0, 0}, {0.055, 1.570795, 0}, {1, 0, 0}},
                       {{0, 0.0081, -0.248}, {0, 1.570795, 3.14159}, {1, 0, 0}},
                       {{0, 0, 0.0001}, {0, 1.570795, 0}, {1, 0, 0}},
                       {{0, 0, 0.080}, {4.712385, -1.570795, 0}, {1, 0, 0}}};
  const RobotModel& m = Clam();
  std::mt19937 rng(11);
  KinematicsData d;
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = trial == 0 ? Eigen::VectorXd::Zero(7) : RandomQ(m, rng);
    Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
    for (int i = 0; i < 7; ++i) {
      Eigen::Matrix4d a = Eigen::Matrix4d::Identity();
      a.topLeftCorner<3, 3>() = Rpy(rows[i].rpy[0], rows[i].rpy[1], rows[i].rpy[2]);
      a.topRightCorner<3, 1>() = rows[i].xyz;
      Eigen::Matrix4d r = Eigen::Matrix4d::Identity();
      r.topLeftCorner<3, 3>() = Eigen::AngleAxisd(q[i], rows[i].axis).toRotationMatrix();
      t = t * a * r;
    }
    Eigen::Matrix4d tool = Eigen::Matrix4d::Identity();
    tool(2, 3) = 0.06;
    t = t * tool;
    ForwardKinematics(m, q, d);
    const auto& pose = d.link_poses[m.LinkIndex("gripper_tool")];
    EXPECT_NEAR((pose.translation() - t.topRightCorner<3, 1>()).norm(), 0.0, 1e-9);
    EXPECT_NEAR((pose.linear() - t.topLeftCorner<3, 3>()).norm(), 0.0, 1e-9);
  }
}

TEST(KinematicsTest, PointAndAngularJacobiansMatchFiniteDifferences) {
  for (const RobotModel* m : {&Panda(), &Clam()}) {
    std::mt19937 rng(5);
    KinematicsData d, dp, dm;
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = RandomQ(*m, rng);
      const int link = std::uniform_int_distribution<int>(0, static_cast<int>(m->links().size()) - 1)(rng);
      const Eigen::Vector3d local(0.03, -0.02, 0.05);
      ForwardKinematics(*m, q, d);
      const Eigen::Matrix3Xd jp = PointJacobian(*m, d, link, d.link_poses[link] * local);
      const Eigen::Matrix3Xd jw = AngularJacobian(*m, d, link);
      const double eps = 1e-6;
      for (int c = 0; c < m->num_dofs(); ++c) {
        Eigen::VectorXd qp = q, qm = q;
        qp[c] += eps;
        qm[c] -= eps;
        ForwardKinematics(*m, qp, dp);
        ForwardKinematics(*m, qm, dm);
        const Eigen::Vector3d fd = (dp.link_poses[link] * local - dm.link_poses[link] * local) / (2 * eps);
        EXPECT_NEAR((fd - jp.col(c)).norm(), 0.0, 1e-7) << m->name() << " link " << link << " dof " << c;
        // Angular velocity from dR R^T.
        const Eigen::Matrix3d dr = (dp.link_poses[link].linear() - dm.link_poses[link].linear()) / (2 * eps);
        const Eigen::Matrix3d w = dr * d.link_poses[link].linear().transpose();
        EXPECT_NEAR((Eigen::Vector3d(w(2, 1), w(0, 2), w(1, 0)) - jw.col(c)).norm(), 0.0, 1e-6);
      }
    }
  }
}

TEST(KinematicsTest, ContainerTiltAndItsGradients) {
  const RobotModel& m = Panda();
  const int flange = m.LinkIndex("panda_flange");
  Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
  grasp.linear() = Rpy(0, -M_PI / 2, 0);
  grasp.translation() = Eigen::Vector3d(0, 0, 0.06);
  std::mt19937 rng(9);
  KinematicsData d;
  int checked = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::VectorXd q = RandomQ(m, rng);
    ForwardKinematics(m, q, d);
    const ContainerTilt t = ComputeContainerTilt(m, d, flange, grasp);
    EXPECT_NEAR(std::cos(t.theta), t.axis.z(), 1e-12);
    if (t.theta < 0.05 || t.theta > M_PI - 0.05) continue;
    const double eps = 1e-6;
    for (int c = 0; c < 7; ++c) {
      Eigen::VectorXd qp = q, qm = q;
      qp[c] += eps;
      qm[c] -= eps;
      ForwardKinematics(m, qp, d);
      const ContainerTilt tp = ComputeContainerTilt(m, d, flange, grasp);
      ForwardKinematics(m, qm, d);
      const ContainerTilt tm = ComputeContainerTilt(m, d, flange, grasp);
      EXPECT_NEAR(t.d_theta_d_q[c], (tp.theta - tm.theta) / (2 * eps), 1e-6);
      double dphi = tp.phi - tm.phi;
      if (dphi > M_PI) dphi -= 2 * M_PI;
      if (dphi < -M_PI) dphi += 2 * M_PI;
      EXPECT_NEAR(t.d_phi_d_q[c], dphi / (2 * eps), 1e-5);
    }
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(KinematicsTest, AgreesWithOrocosKdl) {
  // The same chain through KDL: two implementations, one answer.
  for (const RobotModel* m : {&Panda(), &Clam()}) {
    const std::vector<int> path = m->AncestorJoints(m->tip_link());
    // KDL puts a segment's joint at its start: each URDF origin is a fixed segment, then the joint.
    KDL::Chain proper;
    for (int k : path) {
      const Joint& j = m->joints()[k];
      const auto& o = j.origin;
      KDL::Frame origin(
          KDL::Rotation(o(0, 0), o(0, 1), o(0, 2), o(1, 0), o(1, 1), o(1, 2), o(2, 0), o(2, 1), o(2, 2)),
          KDL::Vector(o(0, 3), o(1, 3), o(2, 3)));
      proper.addSegment(KDL::Segment(j.name + "_origin", KDL::Joint(KDL::Joint::None), origin));
      if (j.type != JointType::kFixed) {
        proper.addSegment(
            KDL::Segment(j.name,
                         KDL::Joint(j.name, KDL::Vector::Zero(),
                                    KDL::Vector(j.axis.x(), j.axis.y(), j.axis.z()), KDL::Joint::RotAxis),
                         KDL::Frame::Identity()));
      }
    }
    ASSERT_EQ(static_cast<int>(proper.getNrOfJoints()), m->num_dofs());
    KDL::ChainFkSolverPos_recursive fk(proper);
    KDL::ChainJntToJacSolver jac_solver(proper);
    std::mt19937 rng(2);
    KinematicsData d;
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q = RandomQ(*m, rng);
      KDL::JntArray kq(static_cast<unsigned>(m->num_dofs()));
      for (int i = 0; i < m->num_dofs(); ++i) kq(static_cast<unsigned>(i)) = q[i];
      KDL::Frame f;
      fk.JntToCart(kq, f);
      KDL::Jacobian kj(static_cast<unsigned>(m->num_dofs()));
      jac_solver.JntToJac(kq, kj);
      ForwardKinematics(*m, q, d);
      const auto& pose = d.link_poses[m->tip_link()];
      EXPECT_NEAR((pose.translation() - Eigen::Vector3d(f.p.x(), f.p.y(), f.p.z())).norm(), 0.0, 1e-10);
      const Eigen::Matrix3Xd jp = PointJacobian(*m, d, m->tip_link(), pose.translation());
      for (int c = 0; c < m->num_dofs(); ++c) {
        for (int r = 0; r < 3; ++r)
          EXPECT_NEAR(jp(r, c), kj(static_cast<unsigned>(r), static_cast<unsigned>(c)), 1e-10);
      }
    }
  }
}

}  // namespace
}  // namespace pourplan::robot
