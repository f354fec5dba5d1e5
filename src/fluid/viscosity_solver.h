#pragma once
// Implicit viscosity in the stress form, as a variational problem on the MAC grid (Batty &
// Bridson 2008): the new face velocities u minimise
//
//   sum_faces (rho / 2 dt) |u - u*|^2 + mu sum_cells w_c (e_xx^2 + e_yy^2 + e_zz^2)
//                                   + mu sum_edges w_e g_e^2 / 2,
//
// e_aa = du_a/dx_a at cell centres, g_e = du_a/dx_b + du_b/dx_a (twice the shear strain) on
// the cell edges, w_c the liquid indicator of the cell and w_e the liquid share of the four
// cells around the edge (zero stress in air: the free surface is traction-free). Its
// optimality condition, (I + (dt mu / rho dx^2) D^T W D) u = u*, is symmetric positive
// definite and couples the three components; it is the backward Euler step of
// rho u_t = div(mu (grad u + grad u^T)), stable for any viscosity and step. Closed (solid)
// faces hold the solid's velocity (no slip).
//
// Reference: C. Batty, R. Bridson, "Accurate viscous free surfaces for buckling, coiling, and
// rotating liquids", SCA 2008.

#include <Eigen/Core>
#include <cstdint>
#include <array>
#include <vector>

#include "mac_grid.h"

namespace pourplan::fluid {

struct ViscosityResult {
  int iterations = 0;
  bool converged = true;
  int unknowns = 0;
};

class ViscositySolver {
 public:
  /// One step of length dt [s] with kinematic viscosity nu [m^2/s] on grid.face, using
  /// grid.liquid_phi, face_weight and face_solid. `implicit` false: one explicit (forward
  /// Euler) step instead, for tests; unstable when dt nu / dx^2 is large.
  /// `box_lo`, `box_hi` (optional): the cells [box_lo, box_hi) that may hold liquid (the simulator's active box).
  ViscosityResult Apply(MacGrid& grid, double dt, double nu, bool implicit, double tolerance, int max_iterations,
                        const int* box_lo = nullptr, const int* box_hi = nullptr);

 private:
  struct Term {
    int component;
    std::size_t face;
    double sign;
  };
  struct Row {
    double weight;
    int first, count;  // into terms_
  };
  std::vector<Term> terms_;
  std::vector<Row> rows_;
  std::vector<int> unknown_[3];  // unknown of each face, or -1 (kept between steps, reset after use)
  std::vector<std::pair<int, std::size_t>> faces_;  // (component, face) of each unknown
  std::vector<std::array<int, 3>> wet_;  // liquid cells of the last Apply
  std::vector<std::uint64_t> edges_;
};

}  // namespace pourplan::fluid
