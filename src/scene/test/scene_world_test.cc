#include "pourplan/scene/scene_world.h"

#include <gtest/gtest.h>

#include "pourplan/robot/kinematics.h"
#include "pourplan/scene/container_file.h"

namespace pourplan::scene {
namespace {

TEST(SceneWorldTest, DemoSceneStartsCollisionFreeWithTheCupHeld) {
  const Scene s = LoadSceneFile(DataDir() / "scenes" / "demo.yaml");
  const robot::CollisionWorld world = BuildCollisionWorld(s);
  EXPECT_EQ(world.size(), 1 + static_cast<int>(s.obstacles.size()) + 1);  // table, obstacles, target
  EXPECT_EQ(world.name(0), "table");
  EXPECT_EQ(world.name(world.size() - 1), "target");
  const robot::RobotCollision bodies = BuildRobotCollision(s);
  EXPECT_EQ(bodies.name(bodies.size() - 1), "held_container");
  robot::KinematicsData d;
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(s.robot.start_joints.data(), 7);
  robot::ForwardKinematics(*s.robot.model, q, d, RobotBasePose(s));
  robot::DistanceOptions o;
  o.cutoff = 0.05;
  for (const auto& c : robot::ComputeDistances(bodies, d, world, o)) {
    // The base stands on the table, and link1's capsule (ROBOTS.md: centre -0.1915, length
    // 0.283, radius 0.06) dips one radius below the base plane; both only turn about the
    // vertical axis, so their distance to the table never changes. Everything else starts clear.
    const std::string body = bodies.name(c.robot_body);
    if ((body.rfind("panda_link0", 0) == 0 || body.rfind("panda_link1", 0) == 0) &&
        world.name(c.obstacle) == "table") {
      continue;
    }
    EXPECT_GT(c.distance, 0.0) << bodies.name(c.robot_body) << " vs " << world.name(c.obstacle);
  }
  // The held cup starts upright.
  const auto tilt = robot::ComputeContainerTilt(
      *s.robot.model, d, s.robot.model->LinkIndex(s.robot.end_effector_link), s.source.grasp.ToIsometry());
  EXPECT_LT(tilt.theta, 0.01) << tilt.theta;
}

}  // namespace
}  // namespace pourplan::scene
