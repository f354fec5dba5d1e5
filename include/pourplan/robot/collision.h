#pragma once
/// \file
/// Signed distances between the robot (its links and a held container) and a fixed world of
/// obstacles, through FCL 0.7 with libccd: witness points, normals, and their Jacobians.
///
/// Sign convention: distance > 0 when apart, < 0 when penetrating (minus the penetration
/// depth). `normal` is the unit world direction in which moving the robot's witness point
/// increases the distance, so d(distance)/dq = normal^T J(point_robot).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "pourplan/robot/kinematics.h"
#include "pourplan/robot/robot_model.h"

namespace pourplan::robot {

/// A shape in its own frame (centred; cylinders and capsules along local z).
struct ShapeSpec {
  enum class Type { kSphere, kBox, kCylinder, kCapsule, kConvex };
  Type type = Type::kSphere;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box full extents [m]
  double radius = 0.0;
  double length = 0.0;
  std::vector<Eigen::Vector3d> vertices;  ///< convex: vertices [m]
  std::vector<std::vector<int>> faces;    ///< convex: faces, counter-clockwise seen from outside

  static ShapeSpec Box(const Eigen::Vector3d& size);
  static ShapeSpec Sphere(double radius);
  static ShapeSpec Cylinder(double radius, double length);
  static ShapeSpec Capsule(double radius, double length);
  /// The convex hull of `points` [m] (at least 4, not all in one plane; throws InputError
  /// otherwise), with polygon faces. Brute force over point triples: meant for obstacles of
  /// tens of points, not meshes.
  static ShapeSpec ConvexHull(const std::vector<Eigen::Vector3d>& points);
  /// The convex hull of a solid of revolution about z whose half cross-section is `section`
  /// ((r, z) points, r >= 0), as a polyhedron with `segments` sides circumscribing it, so the
  /// hull contains the true solid. Used for containers (their outer hull, opening closed).
  static ShapeSpec RevolvedHull(const std::vector<Eigen::Vector2d>& section, int segments = 24);
  double BoundingRadius() const;
};

/// Obstacles fixed in the world: boxes, cylinders, spheres, capsules, convex hulls.
class CollisionWorld {
 public:
  CollisionWorld();
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  /// Adds an obstacle; throws InputError for a non-positive size or an empty convex hull.
  int Add(const std::string& name, const ShapeSpec& shape, const Eigen::Isometry3d& pose);
  /// A table top at z = height: a 4 cm slab below it over `size` (x, y) around `center`.
  int AddTable(double height, const Eigen::Vector2d& center, const Eigen::Vector2d& size);

  int size() const;
  const std::string& name(int i) const;
  /// Obstacle i's axis-aligned bounding box in the world [m].
  Eigen::AlignedBox3d Bounds(int i) const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// The robot's collision bodies: every link shape, plus bodies attached to links (a held cup).
class RobotCollision {
 public:
  explicit RobotCollision(const RobotModel& model);
  ~RobotCollision();
  RobotCollision(RobotCollision&&) noexcept;
  RobotCollision& operator=(RobotCollision&&) noexcept;

  /// Attaches `shape` to `link` at `link_T_shape` (e.g. the held container at the grasp).
  int Attach(const std::string& name, int link, const ShapeSpec& shape,
             const Eigen::Isometry3d& link_T_shape);

  int size() const;
  const std::string& name(int body) const;
  int link(int body) const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

struct DistanceOptions {
  /// Pairs whose bounding spheres are farther apart than this are not reported [m].
  double cutoff = 0.10;
  /// Also check robot bodies on non-adjacent links against each other.
  bool self_collision = false;
};

struct SignedDistance {
  int robot_body = -1;
  /// Obstacle index, or for a self-collision pair -1 with `other_body` set.
  int obstacle = -1;
  int other_body = -1;
  double distance = 0.0;                                  ///< [m], < 0 when penetrating
  Eigen::Vector3d point_robot = Eigen::Vector3d::Zero();  ///< world witness on the robot body
  Eigen::Vector3d point_other = Eigen::Vector3d::Zero();  ///< world witness on the other body
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();      ///< unit, see the file comment
  /// FCL's solver threw or returned nonsense; reported as a contact at distance 0.
  bool solver_failed = false;
};

/// Signed distances of every robot body to every obstacle (and, optionally, to the bodies of
/// non-adjacent links) within the cutoff, at the configuration in `data`.
std::vector<SignedDistance> ComputeDistances(const RobotCollision& robot, const KinematicsData& data,
                                             const CollisionWorld& world,
                                             const DistanceOptions& options = {});

/// Signed distances of a ball of `radius` [m] centred at the world point `center` to every
/// obstacle within `cutoff` [m] (robot_body -1; point_robot is the ball's witness point and
/// `normal` the direction in which moving the centre increases the distance). Used for
/// points that are not robot bodies: samples along a predicted liquid stream.
std::vector<SignedDistance> BallDistances(const CollisionWorld& world, const Eigen::Vector3d& center,
                                          double radius, double cutoff);

/// d(distance)/dq, size num_dofs.
Eigen::VectorXd DistanceGradient(const RobotModel& model, const RobotCollision& robot,
                                 const KinematicsData& data, const SignedDistance& d);

}  // namespace pourplan::robot
