#include "pourplan/scene/fluid_world.h"

#include <algorithm>

#include "pourplan/robot/collision.h"

namespace pourplan::scene {
namespace {

std::shared_ptr<const fluid::Solid> ObstacleSolid(const Obstacle& o) {
  const Eigen::Isometry3d pose = o.pose.ToIsometry();
  switch (o.type) {
    case ObstacleType::kBox: return std::make_shared<fluid::BoxSolid>(o.name, o.size, pose);
    case ObstacleType::kSphere: return fluid::MakeSphereSolid(o.name, o.radius, pose);
    case ObstacleType::kCylinder: return fluid::MakeCylinderSolid(o.name, o.radius, o.length, pose);
    case ObstacleType::kCapsule: return fluid::MakeCapsuleSolid(o.name, o.radius, o.length, pose);
    case ObstacleType::kConvex: {
      // The hull's faces (counter-clockwise seen from outside) give the outward planes.
      const robot::ShapeSpec hull = robot::ShapeSpec::ConvexHull(o.vertices);
      std::vector<Eigen::Vector3d> normals;
      std::vector<double> offsets;
      for (const auto& face : hull.faces) {
        const Eigen::Vector3d& a = hull.vertices[static_cast<std::size_t>(face[0])];
        const Eigen::Vector3d& b = hull.vertices[static_cast<std::size_t>(face[1])];
        const Eigen::Vector3d& c = hull.vertices[static_cast<std::size_t>(face[2])];
        const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
        normals.push_back(n);
        offsets.push_back(n.dot(a));
      }
      return fluid::MakeConvexSolid(o.name, std::move(normals), std::move(offsets), hull.vertices, pose);
    }
  }
  return nullptr;
}

void AddSphere(Eigen::AlignedBox3d* box, const Eigen::Vector3d& centre, double radius) {
  box->extend(centre - Eigen::Vector3d::Constant(radius));
  box->extend(centre + Eigen::Vector3d::Constant(radius));
}

}  // namespace

FluidWorld BuildFluidWorld(const Scene& scene, const fluid::PoseTrajectory& source_motion, double dx) {
  FluidWorld w;
  w.source = std::make_shared<fluid::ContainerSolid>("source", *scene.source.container, source_motion);
  w.target = std::make_shared<fluid::ContainerSolid>(
      "target", *scene.target.container, fluid::PoseTrajectory::Constant(scene.target.pose.ToIsometry()));
  if (scene.table) {
    const TableSpec& t = *scene.table;
    const Eigen::Vector3d size(t.size.x(), t.size.y(), 0.04);
    const Eigen::Vector3d centre(t.center.x(), t.center.y(), t.height - 0.02);
    w.obstacles.push_back(
        std::make_shared<fluid::BoxSolid>("table", size, Eigen::Isometry3d(Eigen::Translation3d(centre))));
  }
  for (const Obstacle& o : scene.obstacles) w.obstacles.push_back(ObstacleSolid(o));

  Eigen::AlignedBox3d box;
  const double t0 = source_motion.start_time(), t1 = source_motion.end_time();
  const int samples = std::max(2, static_cast<int>(std::ceil((t1 - t0) / 0.01)) + 1);
  for (int i = 0; i < samples; ++i) {
    const double t = t0 + (t1 - t0) * i / (samples - 1);
    Eigen::Vector3d c;
    double r;
    w.source->Bounds(t, &c, &r);
    AddSphere(&box, c, r);
  }
  Eigen::Vector3d c;
  double r;
  w.target->Bounds(t0, &c, &r);
  AddSphere(&box, c, r);
  const double margin = std::max(3 * dx, 0.02);
  const double lowest = box.min().z();
  box.min() -= Eigen::Vector3d::Constant(margin);
  box.max() += Eigen::Vector3d::Constant(margin);
  box.min().z() = scene.table ? scene.table->height - 2 * dx : lowest - 0.10;
  w.domain = box;
  return w;
}

}  // namespace pourplan::scene
