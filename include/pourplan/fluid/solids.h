#pragma once
/// \file
/// The solids the liquid meets, as exact signed distances (negative inside the solid) with
/// rigid-body velocities: containers moving along a pose trajectory or fixed, boxes, and the
/// table top.

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pourplan/fluid/pose_trajectory.h"
#include "pourplan/geometry/container.h"

namespace pourplan::fluid {

class Solid {
 public:
  virtual ~Solid() = default;
  /// Signed distance [m] at world point x at time t (negative inside).
  virtual double Distance(const Eigen::Vector3d& x, double t) const = 0;
  /// Velocity [m/s] of the solid's material at world point x at time t.
  virtual Eigen::Vector3d Velocity(const Eigen::Vector3d& x, double t) const = 0;
  /// The thinnest part of the solid [m]: the swept particle test steps at a quarter of it.
  virtual double Thinnest() const = 0;
  /// Moves world point x at time t0 to where the same material point is at time t1.
  virtual Eigen::Vector3d Carry(const Eigen::Vector3d& x, double t0, double t1) const = 0;
  virtual const std::string& name() const = 0;
  /// A sphere enclosing the solid at time t (to skip distance queries far from it).
  virtual void Bounds(double t, Eigen::Vector3d* centre, double* radius) const = 0;
  /// True when the solid never moves (the simulator then computes its cells once).
  virtual bool IsStatic() const { return false; }
  /// A frictionless solid takes no wall friction (SimulatorOptions::wall_friction) whatever
  /// the option says: a plane of symmetry, such as the side walls that make a slab of liquid
  /// stand for a two-dimensional flow.
  bool frictionless() const { return frictionless_; }
  void set_frictionless(bool frictionless) { frictionless_ = frictionless; }

 private:
  bool frictionless_ = false;
};

/// A container (wall + base) whose local frame follows `motion`.
class ContainerSolid : public Solid {
 public:
  ContainerSolid(std::string name, geometry::Container container, PoseTrajectory motion);
  double Distance(const Eigen::Vector3d& x, double t) const override;
  Eigen::Vector3d Velocity(const Eigen::Vector3d& x, double t) const override;
  double Thinnest() const override;
  Eigen::Vector3d Carry(const Eigen::Vector3d& x, double t0, double t1) const override;
  const std::string& name() const override { return name_; }
  void Bounds(double t, Eigen::Vector3d* centre, double* radius) const override;
  bool IsStatic() const override { return motion_.IsConstant(); }

  const geometry::Container& container() const { return container_; }
  const PoseTrajectory& motion() const { return motion_; }
  /// True when world point x is inside the container's bounding volume B at time t.
  bool InsideBoundingVolume(const Eigen::Vector3d& x, double t) const;

  /// The container's frame at one time: pose, its inverse, and twist (world frame).
  struct State {
    Eigen::Isometry3d pose, inverse;
    Eigen::Vector3d linear, angular;
  };
  /// The state at time t. The last few are kept per thread (keyed by this solid's unique id
  /// and t), so that point queries at one time cost no trajectory interpolation.
  const State& StateAt(double t) const;

 private:
  std::string name_;
  geometry::Container container_;
  PoseTrajectory motion_;
  std::uint64_t id_;
  // The bounding sphere in the container's frame (Bounds asks for it at every point query).
  Eigen::Vector3d bound_centre_;
  double bound_radius_ = 0.0;
};

/// A fixed solid of any shape, given by its signed distance in its own frame (negative inside;
/// a lower bound of the true distance outside is enough). The shapes of a scene's obstacles
/// are made by the factories below; tests build tanks and walls from it.
class FixedSolid : public Solid {
 public:
  using LocalDistance = std::function<double(const Eigen::Vector3d& local)>;
  /// `radius`: a sphere about the frame origin that encloses the solid [m]; `thinnest`: its
  /// thinnest part [m] (the swept test steps at a quarter of it).
  FixedSolid(std::string name, LocalDistance distance, const Eigen::Isometry3d& pose, double radius,
             double thinnest);
  double Distance(const Eigen::Vector3d& x, double) const override { return distance_(inverse_ * x); }
  Eigen::Vector3d Velocity(const Eigen::Vector3d&, double) const override { return Eigen::Vector3d::Zero(); }
  double Thinnest() const override { return thinnest_; }
  Eigen::Vector3d Carry(const Eigen::Vector3d& x, double, double) const override { return x; }
  const std::string& name() const override { return name_; }
  void Bounds(double, Eigen::Vector3d* centre, double* radius) const override {
    *centre = pose_.translation();
    *radius = radius_;
  }
  bool IsStatic() const override { return true; }

 private:
  std::string name_;
  LocalDistance distance_;
  Eigen::Isometry3d pose_, inverse_;
  double radius_, thinnest_;
};

/// A fixed box of full extents `size` [m] at `pose` (exact distance).
class BoxSolid : public FixedSolid {
 public:
  BoxSolid(std::string name, const Eigen::Vector3d& size, const Eigen::Isometry3d& pose);
};

/// Fixed obstacles, centred on `pose`; cylinders and capsules along the local z axis. Sizes
/// must be > 0 (InputError otherwise). Sphere, cylinder and capsule distances are exact.
std::shared_ptr<FixedSolid> MakeSphereSolid(const std::string& name, double radius, const Eigen::Isometry3d& pose);
std::shared_ptr<FixedSolid> MakeCylinderSolid(const std::string& name, double radius, double length,
                                              const Eigen::Isometry3d& pose);
std::shared_ptr<FixedSolid> MakeCapsuleSolid(const std::string& name, double radius, double length,
                                             const Eigen::Isometry3d& pose);
/// A convex polytope {x : n_i . x <= d_i} in the obstacle frame (unit outward normals n_i,
/// offsets d_i [m]), with its vertices (for the bounds). The distance is exact inside and on
/// the faces' sides; near edges and corners outside it is the largest plane distance, a lower
/// bound of the true one (enough for the face fractions and the swept test).
std::shared_ptr<FixedSolid> MakeConvexSolid(const std::string& name, std::vector<Eigen::Vector3d> normals,
                                            std::vector<double> offsets,
                                            const std::vector<Eigen::Vector3d>& vertices,
                                            const Eigen::Isometry3d& pose);

}  // namespace pourplan::fluid
