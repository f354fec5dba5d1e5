#pragma once
/// \file
/// An axisymmetric container: a solid of revolution about its local +z axis (DESIGN.md).
///
/// Local frame: origin at the inner bottom centre, +z along the axis towards the opening; the
/// opening is the disk at z = H of radius R_lip. The inner wall is the profile polyline r(z);
/// the bottom is the flat disk of radius profile[0].r at z = 0. The solid (what the liquid
/// cannot enter) is the wall, offset outwards from the profile by `wall_thickness` along each
/// segment's normal, plus a flat base of `base_thickness` below z = 0. The bounding volume B
/// is the interior closed by the opening disk.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace pourplan::geometry {

/// What a user writes in a container file (the keys are a contract: name, profile,
/// wall_thickness, base_thickness).
struct ContainerSpec {
  std::string name;
  /// Inner wall points (r, z) [m], from the bottom edge (z = 0) up to the lip; z strictly
  /// increasing, r > 0.
  std::vector<Eigen::Vector2d> profile;
  double wall_thickness = 0.0;  ///< [m], > 0
  double base_thickness = 0.0;  ///< [m], > 0
};

/// A problem found in a spec: the field ("profile[3]", "wall_thickness", ...), its index in
/// the profile (or -1), and "expected X, found Y".
struct SpecProblem {
  std::string field;
  int profile_index = -1;
  std::string message;
};

/// The scale of containers this library builds tables for and simulates [m]: every radius
/// and the lip's height in [kMinContainerSize, kMaxContainerSize] (a cup to a bucket, and
/// well beyond), walls and base at most kMaxWallThickness.
inline constexpr double kMinContainerSize = 0.002;
inline constexpr double kMaxContainerSize = 2.0;
inline constexpr double kMaxWallThickness = 0.1;
/// The longest container name (it becomes part of output file names).
inline constexpr int kMaxContainerNameLength = 64;
/// The most [r, z] points a profile may have (every distance query walks them all).
inline constexpr int kMaxProfilePoints = 1000;

/// Returns the first problem in `spec`, or nothing when it describes a valid container.
std::optional<SpecProblem> CheckContainerSpec(const ContainerSpec& spec);

/// A validated container with its exact signed distance and bounding-volume queries.
class Container {
 public:
  /// Throws InputError ("container 'NAME': FIELD: expected ..., found ...") for a bad spec.
  explicit Container(ContainerSpec spec);

  const ContainerSpec& spec() const { return spec_; }
  const std::string& name() const { return spec_.name; }
  /// Height H of the opening above the inner bottom [m].
  double height() const { return spec_.profile.back().y(); }
  /// Radius of the opening R_lip [m].
  double lip_radius() const { return spec_.profile.back().x(); }
  /// Largest inner radius [m].
  double max_inner_radius() const { return max_inner_radius_; }
  /// Largest outer radius of the solid [m] (for collision hulls and domain boxes).
  double max_outer_radius() const { return max_outer_radius_; }
  /// |B|: volume of the interior closed by the opening disk [m^3] (exact for the polyline).
  double bounding_volume() const { return bounding_volume_; }

  /// Inner radius r(z) [m] for z in [0, H] (clamped outside).
  double RadiusAt(double z) const;

  /// True when local point `p` [m] lies in B (on its boundary counts as inside).
  bool InsideBoundingVolume(const Eigen::Vector3d& p) const;

  /// Exact signed distance [m] from local point `p` to the solid (wall + base): negative
  /// inside the solid, positive in the liquid's space and outside. The optional `gradient`
  /// gets the unit outward direction (d sdf / d p).
  double SignedDistance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient = nullptr) const;

  /// The solid's half cross-section in the (r, z) half-plane, counter-clockwise; its last edge
  /// (from (0, 0) down to (0, -base_thickness)) lies on the axis and is not a surface.
  const std::vector<Eigen::Vector2d>& solid_section() const { return section_; }

  /// Hash of the geometry (profile and thicknesses, not the name), 16 hex digits.
  const std::string& content_hash() const { return content_hash_; }

 private:
  // One surface edge of the section: start, direction, 1 / |direction|^2 (for the distance).
  struct Edge {
    Eigen::Vector2d start, direction;
    double inverse_squared_length;
  };
  ContainerSpec spec_;
  std::vector<Eigen::Vector2d> section_;
  std::vector<Edge> edges_;  // section_'s edges but the axis one
  double max_inner_radius_ = 0.0;
  double max_outer_radius_ = 0.0;
  double bounding_volume_ = 0.0;
  std::string content_hash_;
};

}  // namespace pourplan::geometry
