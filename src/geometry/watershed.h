#pragma once
// The priority flood on the container's axial cross-section (paper §IV-A, DESIGN.md).
//
// Why two dimensions suffice: the container is tilted about the tilt frame's y axis, so the
// height of a point, h = -x sin(theta) + z cos(theta) in local coordinates, does not depend
// on y. Every point of B joins the central slice y = 0 along a segment of constant height
// inside B, and every path in B projects onto that slice with the same heights. So the
// connected parts of {p in B : h(p) <= L} are exactly those of the slice, and the 3D volume
// of a flooded part of the slice is its integral of the chord length 2 sqrt(r(z)^2 - x^2).
//
// The slice is cut into cells; each cell carries the exact 3D volume of B over it. A priority
// flood from the deepest point gives every cell the lowest water level at which the flood
// reaches it (a minimax path over shared cell edges). Inside a cell the flooded share grows
// with the level as the area of the cell below a tilted line does.

#include <vector>

#include "pourplan/geometry/container.h"

namespace pourplan::geometry {

/// The tilt-independent part: the cell grid over the central slice x in [-R_max, R_max],
/// z in [0, H], with each cell's 3D volume of B.
struct SliceGrid {
  int nx = 0;
  int nz = 0;
  double x0 = 0.0;             ///< left edge [m]
  double sx = 0.0;             ///< cell width [m]
  double sz = 0.0;             ///< cell height [m]
  std::vector<double> weight;  ///< 3D volume of B in the cell [m^3], index iz * nx + ix
  /// Inside part of each cell's left edge (x = x0 + ix sx): z range, or empty (lo > hi).
  std::vector<double> vedge_lo, vedge_hi;
  /// Inside part of each cell's bottom edge (z = iz sz): x range, or empty (lo > hi).
  std::vector<double> hedge_lo, hedge_hi;
  double lip_radius = 0.0;
  double height = 0.0;
  double total_weight = 0.0;      ///< sum of weight: |B| after scaling
  double quadrature_total = 0.0;  ///< sum of the cells' quadrature volumes before scaling

  int Index(int ix, int iz) const { return iz * nx + ix; }
};

/// Builds the grid with about `cells` cells across the larger of the diameter and the height.
SliceGrid BuildSliceGrid(const Container& container, int cells);

/// Flooded volume as a function of the water level at one tilt.
struct LevelCurve {
  double level_lo = 0.0;  ///< lowest level sampled [m] (the deepest point)
  double level_step = 0.0;
  std::vector<double> volume;  ///< flooded volume [m^3] at level_lo + k * level_step
  double lip_level = 0.0;      ///< h_lip: height of the lowest rim point [m]
  double spill_level = 0.0;    ///< level at which the flood first reaches the opening [m]
  double capacity = 0.0;       ///< flooded volume at spill_level [m^3]

  /// Level at which the flooded volume equals `vol` (inverse of `volume`, linear in between).
  double LevelForVolume(double vol) const;
};

/// Floods the slice at tilt `theta` [rad, 0..pi], sampling `levels` (>= 2) water levels.
LevelCurve FloodAtTilt(const SliceGrid& grid, double theta, int levels);

}  // namespace pourplan::geometry
