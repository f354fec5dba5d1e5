#pragma once
/// \file
/// Lookup tables of the static liquid state in a tilted container (paper §IV-A, Fig. AFunc):
/// for tilt theta in [0, pi] and volume vol in [0, |B|], the free-surface level h_w, the
/// head over the lip dh, the flooded area A of the opening disk, its centroid e, and the
/// capacity(theta). Built by a priority flood (watershed) on the axial cross-section, so that
/// non-convex interiors (a bottle's shoulder) hold what they really hold.
///
/// Conventions (DESIGN.md): heights are measured in the tilt frame (z up) from the container
/// origin; e is [x, z] in the tilt frame. Where the liquid does not reach the opening
/// (vol <= capacity(theta)), A = 0 and dh = 0, even when the level stands above the lowest
/// rim point (liquid trapped in a shoulder). Otherwise dh = max(0, h_w - h_lip).
///
/// References: Z. Pan, D. Manocha, "Motion Planning for Fluid Manipulation using Simplified
/// Dynamics", §IV-A; R. Barnes, C. Lehman, D. Mulla, "Priority-Flood", Computers &
/// Geosciences 62 (2014).

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pourplan/geometry/container.h"

namespace pourplan::geometry {

/// How finely the tables sample theta and vol, and the flood's cross-section grid.
/// The bounds below keep a build within minutes and its file within ~100 MB (the defaults
/// build in 0.6 s here; the work grows with tilts x slice cells^2).
struct TableOptions {
  double theta_step_deg = 1.0;  ///< theta sampling [deg], in [0.1, 1]; 180 must be a multiple
  int volume_samples = 201;     ///< samples of vol over [0, |B|], 3 to 1001
  int slice_cells = 256;        ///< flood cells across the larger of diameter and height, 16 to 2048
  int flood_levels = 4096;      ///< water levels sampled per tilt when inverting vol(h), 64 to 65536

  /// Throws InputError naming the offending field when an option is out of range.
  void Validate() const;
};

/// One lookup: values and their partial derivatives (of the bilinear interpolant).
struct TableSample {
  double level_m = 0.0;                                          ///< h_w [m]
  double dh_m = 0.0;                                             ///< dh [m]
  double area_m2 = 0.0;                                          ///< A [m^2]
  Eigen::Vector2d centroid_m = Eigen::Vector2d::Zero();          ///< e, [x, z] tilt frame [m]
  double d_level_d_theta = 0.0, d_level_d_vol = 0.0;             ///< [m/rad], [1/m^2]
  double d_dh_d_theta = 0.0, d_dh_d_vol = 0.0;                   ///< [m/rad], [1/m^2]
  double d_area_d_theta = 0.0, d_area_d_vol = 0.0;               ///< [m^2/rad], [1/m]
  Eigen::Vector2d d_centroid_d_theta = Eigen::Vector2d::Zero();  ///< [m/rad]
  Eigen::Vector2d d_centroid_d_vol = Eigen::Vector2d::Zero();    ///< [1/m^2]
};

/// Per-tilt summary of a build.
struct TableBuildSummary {
  double wall_seconds = 0.0;
  int theta_samples = 0;
  int volume_samples = 0;
  int slice_nx = 0, slice_nz = 0;
  std::string BriefReport() const;
};

class ContainerTables {
 public:
  /// Builds the tables for `container` (parallel over theta with oneTBB).
  /// Throws InputError when `options` are invalid.
  static ContainerTables Build(const Container& container, const TableOptions& options = {},
                               TableBuildSummary* summary = nullptr);

  /// Reads a table file written by Save. Throws InputError for a malformed file.
  /// Returns nothing when the file was made for another container geometry or other options
  /// (stale): the caller rebuilds, never silently reuses it.
  static std::optional<ContainerTables> Load(const std::filesystem::path& path, const Container& container,
                                             const TableOptions& options);

  /// Writes the tables as JSON (schema in docs/geometry.md), atomically.
  void Save(const std::filesystem::path& path) const;

  /// Bilinear lookup at tilt `theta` [rad] and volume `vol` [m^3], both clamped to the table
  /// range (derivatives are those of the interpolant; zero across a clamped boundary).
  /// Throws InputError for NaN arguments.
  TableSample Lookup(double theta, double vol) const;

  /// capacity(theta) [m^3], linear in theta; and its derivative [m^3/rad] when asked.
  double Capacity(double theta, double* d_capacity_d_theta = nullptr) const;
  /// h_lip(theta) [m]: height of the lowest rim point (closed form).
  double LipLevel(double theta) const;

  double bounding_volume() const { return bounding_volume_; }
  double height() const { return height_; }            ///< H: the lip's height [m]
  double lip_radius() const { return lip_radius_; }    ///< R_lip [m]
  double theta_step() const { return theta_step_; }    ///< [rad]
  double volume_step() const { return volume_step_; }  ///< [m^3]
  int theta_samples() const { return n_theta_; }
  int volume_samples() const { return n_vol_; }
  /// Hash of the container geometry and the options the tables were built with.
  const std::string& tables_hash() const { return tables_hash_; }
  const std::string& container_name() const { return container_name_; }

  /// Raw samples at grid node (i_theta, j_vol), for plots and tests.
  double LevelAt(int i, int j) const { return level_[Flat(i, j)]; }
  double DhAt(int i, int j) const { return dh_[Flat(i, j)]; }
  double AreaAt(int i, int j) const { return area_[Flat(i, j)]; }
  Eigen::Vector2d CentroidAt(int i, int j) const { return {cx_[Flat(i, j)], cz_[Flat(i, j)]}; }
  double CapacityAt(int i) const { return capacity_[i]; }
  double SpillLevelAt(int i) const { return spill_[i]; }

  /// The hash a table file for (container, options) must carry.
  static std::string HashFor(const Container& container, const TableOptions& options);

 private:
  std::size_t Flat(int i, int j) const {
    return static_cast<std::size_t>(i) * static_cast<std::size_t>(n_vol_) + static_cast<std::size_t>(j);
  }

  std::string container_name_;
  std::string container_hash_;
  std::string tables_hash_;
  TableOptions options_;
  double height_ = 0.0, lip_radius_ = 0.0;
  double bounding_volume_ = 0.0;
  double theta_step_ = 0.0, volume_step_ = 0.0;
  int n_theta_ = 0, n_vol_ = 0;
  std::vector<double> capacity_, spill_;
  std::vector<double> level_, dh_, area_, cx_, cz_;
};

}  // namespace pourplan::geometry
