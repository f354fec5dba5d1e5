#include "pourplan/fluid/solids.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "pourplan/common/error.h"
#include "pourplan/common/format.h"

namespace pourplan::fluid {
namespace {

std::atomic<std::uint64_t> next_solid_id{1};

// The simulator asks a container for thousands of points at one time in a row. Interpolating
// the trajectory (a slerp) for each would dominate, so each thread keeps the last few states
// it computed, keyed by the solid's unique id and the time. Thread-local: no locking.
struct CachedState {
  std::uint64_t id = 0;
  double t = 0.0;
  ContainerSolid::State state;
};
constexpr int kCacheSlots = 4;
thread_local CachedState cache[kCacheSlots];
thread_local int cache_next = 0;

}  // namespace

ContainerSolid::ContainerSolid(std::string name, geometry::Container container, PoseTrajectory motion)
    : name_(std::move(name)),
      container_(std::move(container)),
      motion_(std::move(motion)),
      id_(next_solid_id.fetch_add(1)) {
  const double lo = -container_.spec().base_thickness, hi = container_.height();
  bound_centre_ = Eigen::Vector3d(0, 0, 0.5 * (lo + hi));
  bound_radius_ = std::hypot(container_.max_outer_radius(), 0.5 * (hi - lo));
}

const ContainerSolid::State& ContainerSolid::StateAt(double t) const {
  for (const CachedState& c : cache) {
    if (c.id == id_ && c.t == t) return c.state;
  }
  CachedState& c = cache[cache_next];
  cache_next = (cache_next + 1) % kCacheSlots;
  c.id = id_;
  c.t = t;
  c.state.pose = motion_.Pose(t);
  c.state.inverse = c.state.pose.inverse();
  motion_.Twist(t, &c.state.linear, &c.state.angular);
  return c.state;
}

double ContainerSolid::Distance(const Eigen::Vector3d& x, double t) const {
  return container_.SignedDistance(StateAt(t).inverse * x);
}

Eigen::Vector3d ContainerSolid::Velocity(const Eigen::Vector3d& x, double t) const {
  const State& s = StateAt(t);
  return s.linear + s.angular.cross(x - s.pose.translation());
}

double ContainerSolid::Thinnest() const {
  return std::min(container_.spec().wall_thickness, container_.spec().base_thickness);
}

Eigen::Vector3d ContainerSolid::Carry(const Eigen::Vector3d& x, double t0, double t1) const {
  const Eigen::Vector3d local = StateAt(t0).inverse * x;
  return StateAt(t1).pose * local;
}

void ContainerSolid::Bounds(double t, Eigen::Vector3d* centre, double* radius) const {
  *centre = StateAt(t).pose * bound_centre_;
  *radius = bound_radius_;
}

bool ContainerSolid::InsideBoundingVolume(const Eigen::Vector3d& x, double t) const {
  return container_.InsideBoundingVolume(StateAt(t).inverse * x);
}

FixedSolid::FixedSolid(std::string name, LocalDistance distance, const Eigen::Isometry3d& pose, double radius,
                       double thinnest)
    : name_(std::move(name)),
      distance_(std::move(distance)),
      pose_(pose),
      inverse_(pose.inverse()),
      radius_(radius),
      thinnest_(thinnest) {}

namespace {
void RequirePositive(const std::string& name, const char* field, double value) {
  if (!(value > 0)) {
    throw InputError("obstacle '" + name + "': " + field + ": expected a size > 0 m, found " + FormatNumber(value));
  }
}
}  // namespace

std::shared_ptr<FixedSolid> MakeSphereSolid(const std::string& name, double radius, const Eigen::Isometry3d& pose) {
  RequirePositive(name, "radius", radius);
  return std::make_shared<FixedSolid>(
      name, [radius](const Eigen::Vector3d& q) { return q.norm() - radius; }, pose, radius, 2 * radius);
}

std::shared_ptr<FixedSolid> MakeCylinderSolid(const std::string& name, double radius, double length,
                                              const Eigen::Isometry3d& pose) {
  RequirePositive(name, "radius", radius);
  RequirePositive(name, "length", length);
  const double half = 0.5 * length;
  return std::make_shared<FixedSolid>(
      name,
      [radius, half](const Eigen::Vector3d& q) {
        const double a = std::hypot(q.x(), q.y()) - radius, b = std::abs(q.z()) - half;
        return std::hypot(std::max(a, 0.0), std::max(b, 0.0)) + std::min(std::max(a, b), 0.0);
      },
      pose, std::hypot(radius, half), std::min(2 * radius, length));
}

std::shared_ptr<FixedSolid> MakeCapsuleSolid(const std::string& name, double radius, double length,
                                             const Eigen::Isometry3d& pose) {
  RequirePositive(name, "radius", radius);
  RequirePositive(name, "length", length);
  const double half = 0.5 * length;
  return std::make_shared<FixedSolid>(
      name,
      [radius, half](const Eigen::Vector3d& q) {
        const double z = std::clamp(q.z(), -half, half);
        return (q - Eigen::Vector3d(0, 0, z)).norm() - radius;
      },
      pose, radius + half, 2 * radius);
}

std::shared_ptr<FixedSolid> MakeConvexSolid(const std::string& name, std::vector<Eigen::Vector3d> normals,
                                            std::vector<double> offsets,
                                            const std::vector<Eigen::Vector3d>& vertices,
                                            const Eigen::Isometry3d& pose) {
  if (normals.size() < 4 || normals.size() != offsets.size() || vertices.size() < 4) {
    throw InputError("obstacle '" + name + "': convex: expected at least 4 faces and 4 vertices, found " +
                     std::to_string(normals.size()) + " faces and " + std::to_string(vertices.size()) +
                     " vertices");
  }
  double radius = 0.0;
  for (const auto& v : vertices) radius = std::max(radius, v.norm());
  // The thinnest part: the smallest width over the face normals.
  double thinnest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < normals.size(); ++i) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& v : vertices) {
      lo = std::min(lo, normals[i].dot(v));
      hi = std::max(hi, normals[i].dot(v));
    }
    thinnest = std::min(thinnest, hi - lo);
  }
  RequirePositive(name, "convex width", thinnest);
  return std::make_shared<FixedSolid>(
      name,
      [normals = std::move(normals), offsets = std::move(offsets)](const Eigen::Vector3d& q) {
        double d = -std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < normals.size(); ++i) d = std::max(d, normals[i].dot(q) - offsets[i]);
        return d;
      },
      pose, radius, thinnest);
}

BoxSolid::BoxSolid(std::string name, const Eigen::Vector3d& size, const Eigen::Isometry3d& pose)
    : FixedSolid(
          std::move(name),
          [half = Eigen::Vector3d(0.5 * size)](const Eigen::Vector3d& local) {
            const Eigen::Vector3d q = local.cwiseAbs() - half;
            return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
          },
          pose, 0.5 * size.norm(), size.minCoeff()) {}

}  // namespace pourplan::fluid
