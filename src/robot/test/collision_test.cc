#include "pourplan/robot/collision.h"

#include <gtest/gtest.h>

#include <random>

#include "arms.h"
#include "pourplan/common/error.h"

namespace pourplan::robot {
namespace {

// A probe: three prismatic joints x, y, z carrying one collision shape, so q is its position
// and analytic distances are easy to write down.
RobotModel Probe(const std::string& geometry, const std::string& rpy = "0 0 0") {
  const std::string xml = R"(<robot name="probe">
    <link name="base"/><link name="px"/><link name="py"/>
    <link name="tip"><collision><origin xyz="0 0 0" rpy=")" +
                          rpy + R"("/><geometry>)" + geometry +
                          R"(</geometry></collision></link>
    <joint name="x" type="prismatic"><parent link="base"/><child link="px"/><axis xyz="1 0 0"/>
      <limit lower="-2" upper="2" velocity="1" effort="1"/></joint>
    <joint name="y" type="prismatic"><parent link="px"/><child link="py"/><axis xyz="0 1 0"/>
      <limit lower="-2" upper="2" velocity="1" effort="1"/></joint>
    <joint name="z" type="prismatic"><parent link="py"/><child link="tip"/><axis xyz="0 0 1"/>
      <limit lower="-2" upper="2" velocity="1" effort="1"/></joint>
  </robot>)";
  return RobotModel::FromUrdfString(xml, "probe.urdf", "base", "tip");
}

// A capsule in URDF: a cylinder with a sphere on each end (merged into one capsule on load).
std::string CapsuleAlongX(double r, double l) {
  const std::string rs = std::to_string(r), hl = std::to_string(l / 2);
  return "<cylinder radius=\"" + rs + "\" length=\"" + std::to_string(l) + "\"/></geometry></collision>" +
         "<collision><origin xyz=\"-" + hl + " 0 0\"/><geometry><sphere radius=\"" + rs +
         "\"/></geometry></collision>" + "<collision><origin xyz=\"" + hl +
         " 0 0\"/><geometry><sphere radius=\"" + rs + "\"/>";
}

struct Case {
  const char* what;
  Eigen::Vector3d position;
  double distance;
  Eigen::Vector3d point_robot, point_other, normal;
  /// False where the nearest points form a segment (a capsule parallel to a face): then only
  /// their heights are checked.
  bool unique_points = true;
};

void CheckCases(const RobotModel& probe, const CollisionWorld& world, const std::vector<Case>& cases,
                double tol) {
  RobotCollision robot(probe);
  KinematicsData d;
  DistanceOptions o;
  o.cutoff = 10.0;
  for (const Case& c : cases) {
    ForwardKinematics(probe, c.position, d);
    const auto all = ComputeDistances(robot, d, world, o);
    ASSERT_EQ(all.size(), 1u) << c.what;
    const SignedDistance& s = all[0];
    EXPECT_FALSE(s.solver_failed) << c.what;
    EXPECT_NEAR(s.distance, c.distance, tol) << c.what;
    const Eigen::Vector3d mask = c.unique_points ? Eigen::Vector3d(1, 1, 1) : Eigen::Vector3d(0, 0, 1);
    // Penetrating pairs come from libccd's MPR (collision.cc says why): the depth and the
    // normal are exact, the witness points within 5 mm (3.3 mm off for a capsule lying in a
    // box, where MPR's contact point is not the deepest point).
    const double along = c.distance < 0 ? 5e-3 : 5 * tol;
    EXPECT_NEAR((s.point_robot - c.point_robot).cwiseProduct(mask).norm(), 0.0, along)
        << c.what << ": " << s.point_robot.transpose();
    EXPECT_NEAR((s.point_other - c.point_other).cwiseProduct(mask).norm(), 0.0, along)
        << c.what << ": " << s.point_other.transpose();
    EXPECT_NEAR((s.normal - c.normal).norm(), 0.0, 1e-3) << c.what << ": " << s.normal.transpose();
    // For a translating probe, d(distance)/dq is the normal.
    EXPECT_NEAR((DistanceGradient(probe, robot, d, s) - c.normal).norm(), 0.0, 1e-3) << c.what;
  }
}

TEST(CollisionTest, SphereBoxSeparatedAndPenetrating) {
  const RobotModel probe = Probe("<sphere radius=\"0.1\"/>");
  CollisionWorld world;
  world.Add("slab", ShapeSpec::Box({1.0, 1.0, 0.2}), Eigen::Isometry3d::Identity());
  CheckCases(probe, world,
             {{"apart", {0, 0, 0.5}, 0.3, {0, 0, 0.4}, {0, 0, 0.1}, {0, 0, 1}},
              {"apart, off centre", {0.2, 0.1, 0.3}, 0.1, {0.2, 0.1, 0.2}, {0.2, 0.1, 0.1}, {0, 0, 1}},
              {"penetrating", {0.2, 0.1, 0.15}, -0.05, {0.2, 0.1, 0.05}, {0.2, 0.1, 0.1}, {0, 0, 1}},
              {"beside", {0.7, 0.0, 0.0}, 0.1, {0.6, 0, 0}, {0.5, 0, 0}, {1, 0, 0}}},
             1e-6);
}

TEST(CollisionTest, CapsuleBoxAndCapsuleCapsule) {
  const RobotModel probe = Probe(CapsuleAlongX(0.05, 0.4), "0 1.5707963267948966 0");
  ASSERT_EQ(probe.links().back().shapes.size(), 1u);
  CollisionWorld slab;
  slab.Add("slab", ShapeSpec::Box({1.0, 1.0, 0.2}), Eigen::Isometry3d::Identity());
  CheckCases(probe, slab,
             {{"capsule over box", {0, 0, 0.3}, 0.15, {0, 0, 0.25}, {0, 0, 0.1}, {0, 0, 1}, false},
              {"capsule in box", {0, 0, 0.13}, -0.02, {0, 0, 0.08}, {0, 0, 0.1}, {0, 0, 1}, false}},
             1e-6);
  CollisionWorld rod;
  Eigen::Isometry3d along_y = Eigen::Isometry3d::Identity();
  along_y.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  rod.Add("rod", ShapeSpec::Capsule(0.05, 0.4), along_y);
  CheckCases(probe, rod,
             {{"crossed capsules apart", {0.1, 0, 0.3}, 0.2, {0, 0, 0.25}, {0, 0, 0.05}, {0, 0, 1}},
              {"crossed capsules penetrating", {0.1, 0, 0.08}, -0.02, {0, 0, 0.03}, {0, 0, 0.05}, {0, 0, 1}}},
             1e-6);
}

TEST(CollisionTest, CutoffSkipsFarPairs) {
  const RobotModel probe = Probe("<sphere radius=\"0.1\"/>");
  CollisionWorld world;
  world.Add("near", ShapeSpec::Sphere(0.1), Eigen::Isometry3d(Eigen::Translation3d(0.5, 0, 0)));
  world.Add("far", ShapeSpec::Sphere(0.1), Eigen::Isometry3d(Eigen::Translation3d(5, 0, 0)));
  RobotCollision robot(probe);
  KinematicsData d;
  ForwardKinematics(probe, Eigen::Vector3d::Zero(), d);
  DistanceOptions o;
  o.cutoff = 0.5;
  const auto all = ComputeDistances(robot, d, world, o);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(world.name(all[0].obstacle), "near");
  EXPECT_NEAR(all[0].distance, 0.3, 1e-6);
}

TEST(CollisionTest, RevolvedHullContainsTheContainerAndClosesItsOpening) {
  // A cup section: base, wall, rim (r, z).
  const std::vector<Eigen::Vector2d> section = {{0, -0.004},  {0.043, -0.004}, {0.043, 0.12},
                                                {0.04, 0.12}, {0.04, 0.0},     {0, 0}};
  const ShapeSpec hull = ShapeSpec::RevolvedHull(section, 24);
  const RobotModel probe = Probe("<sphere radius=\"0.01\"/>");
  CollisionWorld world;
  world.Add("cup", hull, Eigen::Isometry3d::Identity());
  RobotCollision robot(probe);
  KinematicsData d;
  DistanceOptions o;
  o.cutoff = 1.0;
  // Above the opening: distance to the closed top.
  ForwardKinematics(probe, Eigen::Vector3d(0, 0, 0.2), d);
  auto all = ComputeDistances(robot, d, world, o);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_NEAR(all[0].distance, 0.2 - 0.12 - 0.01, 1e-5);
  // Beside the wall, in any direction: at least the true distance, at most the polygon's slack.
  for (double a : {0.0, 0.1, 0.7, 2.0}) {
    ForwardKinematics(probe, Eigen::Vector3d(0.2 * std::cos(a), 0.2 * std::sin(a), 0.05), d);
    all = ComputeDistances(robot, d, world, o);
    ASSERT_EQ(all.size(), 1u);
    const double exact = 0.2 - 0.043 - 0.01;
    EXPECT_LE(all[0].distance, exact + 1e-6);
    EXPECT_GE(all[0].distance, exact - 0.043 * (1 / std::cos(M_PI / 24) - 1) - 1e-6);
  }
}

TEST(CollisionTest, ConvexHullOfACubeActsAsTheBox) {
  // The 8 corners, plus a face centre and the body centre that are not corners.
  std::vector<Eigen::Vector3d> pts;
  for (int c = 0; c < 8; ++c) pts.emplace_back(c & 1 ? 0.5 : -0.5, c & 2 ? 0.5 : -0.5, c & 4 ? 0.1 : -0.1);
  pts.emplace_back(0, 0, 0.1);
  pts.emplace_back(0, 0, 0);
  const ShapeSpec hull = ShapeSpec::ConvexHull(pts);
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_EQ(hull.faces.size(), 6u);
  for (const auto& f : hull.faces) EXPECT_EQ(f.size(), 4u);
  const RobotModel probe = Probe("<sphere radius=\"0.1\"/>");
  CollisionWorld world;
  world.Add("hull", hull, Eigen::Isometry3d::Identity());
  CheckCases(probe, world,
             {{"apart", {0.2, 0.1, 0.5}, 0.3, {0.2, 0.1, 0.4}, {0.2, 0.1, 0.1}, {0, 0, 1}},
              {"beside", {0.7, 0.0, 0.0}, 0.1, {0.6, 0, 0}, {0.5, 0, 0}, {1, 0, 0}}},
             1e-6);
  EXPECT_THROW(ShapeSpec::ConvexHull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), InputError);
  EXPECT_THROW(ShapeSpec::ConvexHull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}), InputError);
}

TEST(CollisionTest, PandaDistanceGradientMatchesFiniteDifferences) {
  const RobotModel& m = testing::Panda();
  RobotCollision robot(m);
  CollisionWorld world;
  world.Add("block", ShapeSpec::Box({0.1, 0.3, 0.3}),
            Eigen::Isometry3d(Eigen::Translation3d(0.45, 0.0, 0.5)));
  KinematicsData d;
  DistanceOptions o;
  o.cutoff = 0.2;
  Eigen::VectorXd q(7);
  // A generic pose (not planar), so no capsule lies exactly parallel to a face of the block.
  q << 0.2, 0.3, -0.25, -1.8, 0.3, 2.0, 0.7;
  ForwardKinematics(m, q, d);
  const auto base = ComputeDistances(robot, d, world, o);
  ASSERT_FALSE(base.empty());
  int checked = 0;
  for (const auto& s : base) {
    // Separated pairs: there GJK is converged to 1e-10; penetration depths come from libccd's
    // EPA, whose accuracy the analytic cases above bound instead.
    if (s.solver_failed || s.distance < 1e-3) continue;
    const Eigen::VectorXd g = DistanceGradient(m, robot, d, s);
    for (int c = 0; c < 7; ++c) {
      const double eps = 1e-6;
      double f[2];
      for (int k = 0; k < 2; ++k) {
        Eigen::VectorXd qq = q;
        qq[c] += k == 0 ? eps : -eps;
        KinematicsData dd;
        ForwardKinematics(m, qq, dd);
        const auto again = ComputeDistances(robot, dd, world, o);
        f[k] = 1e9;
        for (const auto& t : again) {
          if (t.robot_body == s.robot_body && t.obstacle == s.obstacle) f[k] = t.distance;
        }
      }
      EXPECT_NEAR(g[c], (f[0] - f[1]) / (2 * eps), 2e-3)
          << robot.name(s.robot_body) << " dof " << c << " d " << s.distance;
    }
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

}  // namespace
}  // namespace pourplan::robot
