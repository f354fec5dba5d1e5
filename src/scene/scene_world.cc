#include "pourplan/scene/scene_world.h"

#include "pourplan/robot/kinematics.h"

namespace pourplan::scene {

robot::RobotCollision BuildRobotCollision(const Scene& scene) {
  const robot::RobotModel& model = *scene.robot.model;
  robot::RobotCollision bodies(model);
  bodies.Attach("held_container", model.LinkIndex(scene.robot.end_effector_link),
                robot::ShapeSpec::RevolvedHull(scene.source.container->solid_section()),
                scene.source.grasp.ToIsometry());
  return bodies;
}

robot::CollisionWorld BuildCollisionWorld(const Scene& scene) {
  robot::CollisionWorld world;
  if (scene.table) world.AddTable(scene.table->height, scene.table->center, scene.table->size);
  for (const Obstacle& o : scene.obstacles) {
    robot::ShapeSpec shape;
    switch (o.type) {
      case ObstacleType::kBox: shape = robot::ShapeSpec::Box(o.size); break;
      case ObstacleType::kCylinder: shape = robot::ShapeSpec::Cylinder(o.radius, o.length); break;
      case ObstacleType::kSphere: shape = robot::ShapeSpec::Sphere(o.radius); break;
      case ObstacleType::kCapsule: shape = robot::ShapeSpec::Capsule(o.radius, o.length); break;
      case ObstacleType::kConvex: shape = robot::ShapeSpec::ConvexHull(o.vertices); break;
    }
    world.Add(o.name, shape, o.pose.ToIsometry());
  }
  world.Add("target", robot::ShapeSpec::RevolvedHull(scene.target.container->solid_section()),
            scene.target.pose.ToIsometry());
  return world;
}

Eigen::Isometry3d SourceContainerPose(const Scene& scene, const Eigen::VectorXd& q) {
  const robot::RobotModel& model = *scene.robot.model;
  robot::KinematicsData d;
  robot::ForwardKinematics(model, q, d, RobotBasePose(scene));
  return d.link_poses[static_cast<std::size_t>(model.LinkIndex(scene.robot.end_effector_link))] *
         scene.source.grasp.ToIsometry();
}

}  // namespace pourplan::scene
