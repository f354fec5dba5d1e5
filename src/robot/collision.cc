#include "pourplan/robot/collision.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pourplan/common/error.h"
#include "pourplan/common/math.h"

namespace pourplan::robot {
namespace {

using Geometry = std::shared_ptr<fcl::CollisionGeometryd>;

struct Body {
  std::string name;
  Geometry geometry;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // world (obstacle) or in link (robot)
  double bounding_radius = 0.0;
  int link = -1;
  // Obstacles: the world box that holds the shape (a tighter cull than the bounding sphere
  // for large, flat obstacles such as the table).
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero(), box_max = Eigen::Vector3d::Zero();
};

// How far the ball (centre, radius) is from the obstacle's world box (0 when they overlap).
double GapToBox(const Body& obstacle, const Eigen::Vector3d& centre, double radius) {
  const Eigen::Vector3d outside =
      (obstacle.box_min - centre).cwiseMax(centre - obstacle.box_max).cwiseMax(0.0);
  return outside.norm() - radius;
}

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Andrew's monotone chain: the convex hull, counter-clockwise, without collinear points.
std::vector<Eigen::Vector2d> ConvexHull2d(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(),
            [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && Cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && Cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

Geometry MakeGeometry(const ShapeSpec& s, const std::string& name) {
  auto positive = [&](double v, const char* what) {
    if (!(v > 0.0))
      throw InputError("collision shape '" + name + "': " + what + ": expected > 0 m, found " +
                       std::to_string(v));
  };
  switch (s.type) {
    case ShapeSpec::Type::kSphere:
      positive(s.radius, "radius");
      return std::make_shared<fcl::Sphered>(s.radius);
    case ShapeSpec::Type::kBox:
      positive(s.size.minCoeff(), "size");
      return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
    case ShapeSpec::Type::kCylinder:
      positive(s.radius, "radius");
      positive(s.length, "length");
      return std::make_shared<fcl::Cylinderd>(s.radius, s.length);
    case ShapeSpec::Type::kCapsule:
      positive(s.radius, "radius");
      positive(s.length, "length");
      return std::make_shared<fcl::Capsuled>(s.radius, s.length);
    case ShapeSpec::Type::kConvex: {
      if (s.vertices.size() < 4 || s.faces.empty()) {
        throw InputError("collision shape '" + name +
                         "': expected a convex hull with at least 4 vertices and faces");
      }
      auto vertices = std::make_shared<std::vector<fcl::Vector3d>>(s.vertices.begin(), s.vertices.end());
      auto faces = std::make_shared<std::vector<int>>();
      for (const auto& f : s.faces) {
        faces->push_back(static_cast<int>(f.size()));
        for (int i : f) faces->push_back(i);
      }
      return std::make_shared<fcl::Convexd>(vertices, static_cast<int>(s.faces.size()), faces);
    }
  }
  return nullptr;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
ShapeSpec ShapeSpec::Box(const Eigen::Vector3d& size) {
  ShapeSpec s;
  s.type = Type::kBox;
  s.size = size;
  return s;
}
ShapeSpec ShapeSpec::Sphere(double radius) {
  ShapeSpec s;
  s.type = Type::kSphere;
  s.radius = radius;
  return s;
}
ShapeSpec ShapeSpec::Cylinder(double radius, double length) {
  ShapeSpec s;
  s.type = Type::kCylinder;
  s.radius = radius;
  s.length = length;
  return s;
}
ShapeSpec ShapeSpec::Capsule(double radius, double length) {
  ShapeSpec s = Cylinder(radius, length);
  s.type = Type::kCapsule;
  return s;
}

ShapeSpec ShapeSpec::ConvexHull(const std::vector<Eigen::Vector3d>& points) {
  const std::size_t n = points.size();
  if (n < 4) throw InputError("convex hull: expected at least 4 points, found " + std::to_string(n));
  Eigen::Vector3d lo = points[0], hi = points[0];
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double eps = 1e-9 * std::max(1e-12, (hi - lo).norm());
  struct Plane {
    Eigen::Vector3d normal;
    double offset;
  };
  std::vector<Plane> planes;
  std::vector<std::vector<int>> faces;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      for (std::size_t k = j + 1; k < n; ++k) {
        Eigen::Vector3d normal = (points[j] - points[i]).cross(points[k] - points[i]);
        if (normal.norm() < eps * eps) continue;
        normal.normalize();
        double offset = normal.dot(points[i]);
        bool below = true, above = true;
        for (const auto& p : points) {
          const double side = normal.dot(p) - offset;
          below = below && side <= eps;
          above = above && side >= -eps;
        }
        if (!below && !above) continue;
        if (!below) {
          normal = -normal;
          offset = -offset;
        }
        bool known = false;
        for (const auto& pl : planes)
          known = known || (pl.normal.dot(normal) > 1 - 1e-9 && std::abs(pl.offset - offset) < eps);
        if (known) continue;
        planes.push_back({normal, offset});
        // The face: the 2D hull of the points in this plane, counter-clockwise seen from outside.
        std::vector<int> on;
        for (std::size_t m = 0; m < n; ++m) {
          if (std::abs(normal.dot(points[m]) - offset) < eps) on.push_back(static_cast<int>(m));
        }
        const Eigen::Vector3d u = (points[j] - points[i]).normalized(), v = normal.cross(u);
        std::vector<Eigen::Vector2d> flat;
        for (int m : on) flat.emplace_back(u.dot(points[m]), v.dot(points[m]));
        std::vector<int> face;
        for (const auto& h : ConvexHull2d(flat)) {
          for (std::size_t q = 0; q < on.size(); ++q) {
            if ((flat[q] - h).norm() < eps) {
              face.push_back(on[q]);
              break;
            }
          }
        }
        faces.push_back(face);
      }
    }
  }
  if (planes.size() < 4)
    throw InputError("convex hull: expected points spanning a volume, found them all in one plane");
  // Keep only the points that are corners of some face (FCL walks the hull's edges).
  std::vector<int> remap(n, -1);
  ShapeSpec s;
  s.type = Type::kConvex;
  for (auto& f : faces) {
    for (int& idx : f) {
      if (remap[static_cast<std::size_t>(idx)] < 0) {
        remap[static_cast<std::size_t>(idx)] = static_cast<int>(s.vertices.size());
        s.vertices.push_back(points[static_cast<std::size_t>(idx)]);
      }
      idx = remap[static_cast<std::size_t>(idx)];
    }
  }
  s.faces = faces;
  return s;
}

ShapeSpec ShapeSpec::RevolvedHull(const std::vector<Eigen::Vector2d>& section, int segments) {
  POURPLAN_DEMAND(segments >= 3 && !section.empty());
  // Hull of the section and its mirror image; its right half, bottom to top, is the profile
  // of the revolved hull.
  std::vector<Eigen::Vector2d> pts;
  for (const auto& p : section) {
    pts.emplace_back(p.x(), p.y());
    pts.emplace_back(-p.x(), p.y());
  }
  const auto hull = ConvexHull2d(pts);
  double zmin = hull[0].y(), zmax = hull[0].y();
  std::vector<Eigen::Vector2d> rings;
  for (const auto& h : hull) {
    zmin = std::min(zmin, h.y());
    zmax = std::max(zmax, h.y());
    if (h.x() > 1e-12) rings.push_back(h);
  }
  std::sort(rings.begin(), rings.end(), [](const auto& a, const auto& b) { return a.y() < b.y(); });
  // Circumscribe: a polygon of `segments` sides through radius r / cos(pi / segments) contains
  // the circle of radius r.
  const double grow = 1.0 / std::cos(kPi / segments);
  ShapeSpec s;
  s.type = Type::kConvex;
  for (const auto& r : rings) {
    for (int k = 0; k < segments; ++k) {
      const double a = 2 * kPi * k / segments;
      s.vertices.emplace_back(grow * r.x() * std::cos(a), grow * r.x() * std::sin(a), r.y());
    }
  }
  const int m = static_cast<int>(rings.size());
  auto idx = [&](int ring, int k) { return ring * segments + (k % segments); };
  for (int ring = 0; ring + 1 < m; ++ring) {
    for (int k = 0; k < segments; ++k)
      s.faces.push_back({idx(ring, k), idx(ring, k + 1), idx(ring + 1, k + 1), idx(ring + 1, k)});
  }
  // Caps: flat when the end ring lies at the end height, else a fan to a pole on the axis.
  auto cap = [&](int ring, double z, bool bottom) {
    if (std::abs(rings[ring].y() - z) < 1e-12) {
      std::vector<int> f;
      for (int k = 0; k < segments; ++k) f.push_back(idx(ring, bottom ? segments - k : k));
      s.faces.push_back(f);
      return;
    }
    const int pole = static_cast<int>(s.vertices.size());
    s.vertices.emplace_back(0.0, 0.0, z);
    for (int k = 0; k < segments; ++k) {
      s.faces.push_back(bottom ? std::vector<int>{pole, idx(ring, k + 1), idx(ring, k)}
                               : std::vector<int>{pole, idx(ring, k), idx(ring, k + 1)});
    }
  };
  cap(0, zmin, true);
  cap(m - 1, zmax, false);
  return s;
}

double ShapeSpec::BoundingRadius() const {
  switch (type) {
    case Type::kSphere: return radius;
    case Type::kBox: return 0.5 * size.norm();
    case Type::kCylinder: return std::hypot(radius, 0.5 * length);
    case Type::kCapsule: return radius + 0.5 * length;
    case Type::kConvex: {
      double r = 0.0;
      for (const auto& v : vertices) r = std::max(r, v.norm());
      return r;
    }
  }
  return 0.0;
}

// ---------------------------------------------------------------------------------------------
struct CollisionWorld::Impl {
  std::vector<Body> bodies;
};

CollisionWorld::CollisionWorld() : impl_(std::make_unique<Impl>()) {}
CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

int CollisionWorld::Add(const std::string& name, const ShapeSpec& shape, const Eigen::Isometry3d& pose) {
  Body b;
  b.name = name;
  b.geometry = MakeGeometry(shape, name);
  b.pose = pose;
  b.bounding_radius = shape.BoundingRadius();
  b.geometry->computeLocalAABB();
  const fcl::AABBd& local = b.geometry->aabb_local;
  b.box_min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  b.box_max = -b.box_min;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d c((corner & 1) ? local.max_.x() : local.min_.x(),
                            (corner & 2) ? local.max_.y() : local.min_.y(),
                            (corner & 4) ? local.max_.z() : local.min_.z());
    const Eigen::Vector3d w = pose * c;
    b.box_min = b.box_min.cwiseMin(w);
    b.box_max = b.box_max.cwiseMax(w);
  }
  impl_->bodies.push_back(std::move(b));
  return static_cast<int>(impl_->bodies.size()) - 1;
}

int CollisionWorld::AddTable(double height, const Eigen::Vector2d& center, const Eigen::Vector2d& size) {
  constexpr double kThickness = 0.04;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(center.x(), center.y(), height - 0.5 * kThickness);
  return Add("table", ShapeSpec::Box(Eigen::Vector3d(size.x(), size.y(), kThickness)), pose);
}

int CollisionWorld::size() const {
  return static_cast<int>(impl_->bodies.size());
}
const std::string& CollisionWorld::name(int i) const {
  return impl_->bodies.at(static_cast<std::size_t>(i)).name;
}
Eigen::AlignedBox3d CollisionWorld::Bounds(int i) const {
  const Body& b = impl_->bodies.at(static_cast<std::size_t>(i));
  return Eigen::AlignedBox3d(b.box_min, b.box_max);
}

// ---------------------------------------------------------------------------------------------
struct RobotCollision::Impl {
  std::vector<Body> bodies;
  std::vector<std::vector<bool>> adjacent;  // over links
};

RobotCollision::RobotCollision(const RobotModel& model) : impl_(std::make_unique<Impl>()) {
  const std::size_t nl = model.links().size();
  impl_->adjacent.assign(nl, std::vector<bool>(nl, false));
  for (std::size_t a = 0; a < nl; ++a) {
    for (std::size_t b = 0; b < nl; ++b)
      impl_->adjacent[a][b] = model.Adjacent(static_cast<int>(a), static_cast<int>(b));
  }
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    const Link& link = model.links()[l];
    for (std::size_t k = 0; k < link.shapes.size(); ++k) {
      const CollisionShape& c = link.shapes[k];
      ShapeSpec s;
      switch (c.type) {
        case CollisionShape::Type::kSphere: s = ShapeSpec::Sphere(c.radius); break;
        case CollisionShape::Type::kBox: s = ShapeSpec::Box(c.size); break;
        case CollisionShape::Type::kCylinder: s = ShapeSpec::Cylinder(c.radius, c.length); break;
        case CollisionShape::Type::kCapsule: s = ShapeSpec::Capsule(c.radius, c.length); break;
      }
      Attach(link.name + "/" + std::to_string(k), static_cast<int>(l), s, c.origin);
    }
  }
}
RobotCollision::~RobotCollision() = default;
RobotCollision::RobotCollision(RobotCollision&&) noexcept = default;
RobotCollision& RobotCollision::operator=(RobotCollision&&) noexcept = default;

int RobotCollision::Attach(const std::string& name, int link, const ShapeSpec& shape,
                           const Eigen::Isometry3d& link_T_shape) {
  Body b;
  b.name = name;
  b.geometry = MakeGeometry(shape, name);
  b.pose = link_T_shape;
  b.bounding_radius = shape.BoundingRadius();
  b.link = link;
  impl_->bodies.push_back(std::move(b));
  return static_cast<int>(impl_->bodies.size()) - 1;
}

int RobotCollision::size() const {
  return static_cast<int>(impl_->bodies.size());
}
const std::string& RobotCollision::name(int body) const {
  return impl_->bodies.at(static_cast<std::size_t>(body)).name;
}
int RobotCollision::link(int body) const {
  return impl_->bodies.at(static_cast<std::size_t>(body)).link;
}

// ---------------------------------------------------------------------------------------------
namespace {

// One signed-distance query between two placed bodies. FCL's penetration solver can throw;
// that is caught and reported as a contact, never passed on.
void Query(const Body& a, const Eigen::Isometry3d& ta, const Body& b, const Eigen::Isometry3d& tb,
           SignedDistance* out) {
  // Apart: GJK (libccd) gives the distance and the witness points. In contact: the
  // penetration from libccd's MPR through a collision query, because the EPA behind FCL 0.7's
  // signed distance can abort the process on an assertion (isOutsidePolytopeFace, seen for
  // a capsule in a box during planning), which no catch can recover from; FCL's own solver
  // (GST_INDEP) gives wrong normals for penetrating primitives. MPR's depth and normal are
  // those of the contact; its witness points are approximate along the contact (mm).
  fcl::DistanceRequestd request(true, false);
  request.gjk_solver_type = fcl::GST_LIBCCD;
  // libccd's default (1e-6) leaves witness points off by ~0.5 mm and distances too noisy for
  // finite-difference checks; 1e-10 costs a few more GJK iterations.
  request.distance_tolerance = 1e-10;
  fcl::DistanceResultd result;
  try {
    fcl::distance(a.geometry.get(), ta, b.geometry.get(), tb, request, result);
  } catch (const std::exception&) {
    out->solver_failed = true;
  }
  const Eigen::Vector3d centres = ta.translation() - tb.translation();
  const Eigen::Vector3d centre_dir =
      centres.norm() > 1e-12 ? Eigen::Vector3d(centres.normalized()) : Eigen::Vector3d::UnitZ();
  const double d = result.min_distance;
  if (!out->solver_failed && std::isfinite(d) && d > 1e-9) {
    out->distance = d;
    out->point_robot = result.nearest_points[0];
    out->point_other = result.nearest_points[1];
    const Eigen::Vector3d diff = out->point_robot - out->point_other;
    // Touching: no direction from the witnesses; use the centres.
    out->normal = std::abs(d) > 1e-9 && diff.norm() > 1e-9
                      ? Eigen::Vector3d(diff.normalized() * (d > 0 ? 1.0 : -1.0))
                      : centre_dir;
    return;
  }
  // In contact (or GJK failed): the penetration depth and its direction.
  fcl::CollisionRequestd creq(1, true);
  creq.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::CollisionResultd cres;
  bool ok = true;
  try {
    fcl::collide(a.geometry.get(), ta, b.geometry.get(), tb, creq, cres);
  } catch (const std::exception&) {
    ok = false;
  }
  if (ok && cres.numContacts() > 0) {
    const auto& c = cres.getContact(0);
    const double depth = std::max(0.0, c.penetration_depth);
    const Eigen::Vector3d n = c.normal.norm() > 1e-12 ? Eigen::Vector3d(c.normal.normalized()) : -centre_dir;
    if (std::isfinite(depth) && n.allFinite() && c.pos.allFinite()) {
      out->solver_failed = false;
      out->distance = -depth;
      // FCL's normal points from a to b: a moves out of b along -n.
      out->normal = -n;
      out->point_robot = c.pos + 0.5 * depth * n;
      out->point_other = c.pos - 0.5 * depth * n;
      return;
    }
  }
  if (ok && cres.numContacts() == 0 && !out->solver_failed && std::isfinite(d)) {
    // GJK says touching, the collision query says apart: a grazing contact.
    out->distance = std::max(d, 0.0);
    out->point_robot = result.nearest_points[0];
    out->point_other = result.nearest_points[1];
    out->normal = centre_dir;
    return;
  }
  out->solver_failed = true;
  out->distance = 0.0;
  out->point_robot = ta.translation();
  out->point_other = tb.translation();
  out->normal = centre_dir;
}

}  // namespace

std::vector<SignedDistance> ComputeDistances(const RobotCollision& robot, const KinematicsData& data,
                                             const CollisionWorld& world, const DistanceOptions& options) {
  std::vector<SignedDistance> out;
  const auto& rb = robot.impl().bodies;
  const auto& wb = world.impl().bodies;
  std::vector<Eigen::Isometry3d> poses(rb.size());
  for (std::size_t i = 0; i < rb.size(); ++i)
    poses[i] = data.link_poses[static_cast<std::size_t>(rb[i].link)] * rb[i].pose;
  for (std::size_t i = 0; i < rb.size(); ++i) {
    for (std::size_t o = 0; o < wb.size(); ++o) {
      const double gap = std::max((poses[i].translation() - wb[o].pose.translation()).norm() -
                                      rb[i].bounding_radius - wb[o].bounding_radius,
                                  GapToBox(wb[o], poses[i].translation(), rb[i].bounding_radius));
      if (gap > options.cutoff) continue;
      SignedDistance d;
      d.robot_body = static_cast<int>(i);
      d.obstacle = static_cast<int>(o);
      Query(rb[i], poses[i], wb[o], wb[o].pose, &d);
      if (d.distance <= options.cutoff) out.push_back(d);
    }
  }
  if (options.self_collision) {
    for (std::size_t i = 0; i < rb.size(); ++i) {
      for (std::size_t j = i + 1; j < rb.size(); ++j) {
        if (robot.impl().adjacent[static_cast<std::size_t>(rb[i].link)][static_cast<std::size_t>(rb[j].link)])
          continue;
        const double gap = (poses[i].translation() - poses[j].translation()).norm() - rb[i].bounding_radius -
                           rb[j].bounding_radius;
        if (gap > options.cutoff) continue;
        SignedDistance d;
        d.robot_body = static_cast<int>(i);
        d.other_body = static_cast<int>(j);
        Query(rb[i], poses[i], rb[j], poses[j], &d);
        if (d.distance <= options.cutoff) out.push_back(d);
      }
    }
  }
  return out;
}

std::vector<SignedDistance> BallDistances(const CollisionWorld& world, const Eigen::Vector3d& center,
                                          double radius, double cutoff) {
  if (!(radius > 0.0) || !std::isfinite(radius) || !center.allFinite())
    throw InputError("ball distance: expected a finite centre and a radius > 0 m, found " +
                     std::to_string(radius));
  Body ball;
  ball.name = "ball";
  ball.geometry = MakeGeometry(ShapeSpec::Sphere(radius), "ball");
  ball.bounding_radius = radius;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = center;
  std::vector<SignedDistance> out;
  const auto& wb = world.impl().bodies;
  for (std::size_t o = 0; o < wb.size(); ++o) {
    const double gap = std::max((center - wb[o].pose.translation()).norm() - radius - wb[o].bounding_radius,
                                GapToBox(wb[o], center, radius));
    if (gap > cutoff) continue;
    SignedDistance d;
    d.obstacle = static_cast<int>(o);
    Query(ball, pose, wb[o], wb[o].pose, &d);
    if (d.distance <= cutoff) out.push_back(d);
  }
  return out;
}

Eigen::VectorXd DistanceGradient(const RobotModel& model, const RobotCollision& robot,
                                 const KinematicsData& data, const SignedDistance& d) {
  Eigen::VectorXd g =
      d.normal.transpose() * PointJacobian(model, data, robot.link(d.robot_body), d.point_robot);
  if (d.other_body >= 0)
    g -= (d.normal.transpose() * PointJacobian(model, data, robot.link(d.other_body), d.point_other))
             .transpose();
  return g;
}

}  // namespace pourplan::robot
