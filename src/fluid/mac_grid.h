#pragma once
// The staggered (MAC) grid: pressure and liquid distance at cell centres, velocity
// components on the faces, solid distance at the nodes.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace pourplan::fluid {

struct MacGrid {
  int nx = 0, ny = 0, nz = 0;
  double dx = 0.0;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();

  std::vector<double> face[3];         // velocity component a on its faces
  std::vector<double> face_old[3];     // before forces and projection (for FLIP)
  std::vector<double> face_weight[3];  // open (non-solid) fraction of each face
  std::vector<double> face_solid[3];   // the solid's velocity component at each face
  std::vector<char> face_valid[3];
  std::vector<double> node_solid_phi;  // (nx+1)(ny+1)(nz+1)
  std::vector<double> liquid_phi;      // nx ny nz

  void Resize(int x, int y, int z) {
    nx = x;
    ny = y;
    nz = z;
    for (int a = 0; a < 3; ++a) {
      const std::size_t n = FaceCount(a);
      face[a].assign(n, 0.0);
      face_old[a].assign(n, 0.0);
      face_weight[a].assign(n, 1.0);
      face_solid[a].assign(n, 0.0);
      face_valid[a].assign(n, 0);
    }
    node_solid_phi.assign(static_cast<std::size_t>(nx + 1) * (ny + 1) * (nz + 1), 1.0);
    liquid_phi.assign(static_cast<std::size_t>(nx) * ny * nz, 1.0);
  }
  // Faces of component a: one more along axis a.
  int FaceDim(int a, int axis) const {
    const int n[3] = {nx, ny, nz};
    return n[axis] + (a == axis ? 1 : 0);
  }
  std::size_t FaceCount(int a) const {
    return static_cast<std::size_t>(FaceDim(a, 0)) * FaceDim(a, 1) * FaceDim(a, 2);
  }
  std::size_t FaceIndex(int a, int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(FaceDim(a, 0)) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(FaceDim(a, 1)) * k);
  }
  std::size_t CellIndex(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(nx) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(ny) * k);
  }
  std::size_t NodeIndex(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(nx + 1) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(ny + 1) * k);
  }
  // World position of face (a; i, j, k), of a cell centre, of a node.
  Eigen::Vector3d FacePosition(int a, int i, int j, int k) const {
    Eigen::Vector3d p(i + 0.5, j + 0.5, k + 0.5);
    p[a] -= 0.5;
    return origin + dx * p;
  }
  Eigen::Vector3d CellCentre(int i, int j, int k) const {
    return origin + dx * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
  }
  Eigen::Vector3d NodePosition(int i, int j, int k) const { return origin + dx * Eigen::Vector3d(i, j, k); }

  // The trilinear stencil of component a's faces at world point x: the lower corner i0, the
  // fractions fr along each axis, and which axes are one face wide (flat: fraction 0).
  void FaceStencil(int a, const Eigen::Vector3d& x, int i0[3], double fr[3], bool flat[3]) const {
    Eigen::Vector3d g = (x - origin) / dx - Eigen::Vector3d(0.5, 0.5, 0.5);
    g[a] += 0.5;
    for (int d = 0; d < 3; ++d) {
      const int n = FaceDim(a, d);
      // A non-finite position (never expected: the simulator stops on a blow-up) reads the
      // first face rather than memory outside the grid.
      const double c = std::isfinite(g[d]) ? std::clamp(g[d], 0.0, static_cast<double>(n - 1) - 1e-9) : 0.0;
      i0[d] = std::min(static_cast<int>(c), n - 2 < 0 ? 0 : n - 2);
      fr[d] = c - i0[d];
      flat[d] = n == 1;
      if (flat[d]) {
        i0[d] = 0;
        fr[d] = 0.0;
      }
    }
  }

  // Trilinear interpolation of a face field of component a at world point x.
  double Interpolate(const std::vector<double>& f, int a, const Eigen::Vector3d& x) const {
    int i0[3];
    double fr[3];
    bool flat[3];
    FaceStencil(a, x, i0, fr, flat);
    double v = 0.0;
    for (int dk = 0; dk < 2; ++dk)
      for (int dj = 0; dj < 2; ++dj)
        for (int di = 0; di < 2; ++di) {
          const double w = (di ? fr[0] : 1 - fr[0]) * (dj ? fr[1] : 1 - fr[1]) * (dk ? fr[2] : 1 - fr[2]);
          if (w == 0.0) continue;
          v += w * f[FaceIndex(a, i0[0] + di, i0[1] + dj, i0[2] + dk)];
        }
    return v;
  }
  // Two face fields of component a at x through one stencil (FLIP's new and old velocity);
  // each the same as Interpolate's.
  void InterpolatePair(const std::vector<double>& f, const std::vector<double>& g, int a,
                       const Eigen::Vector3d& x, double* fx, double* gx) const {
    int i0[3];
    double fr[3];
    bool flat[3];
    FaceStencil(a, x, i0, fr, flat);
    double v = 0.0, u = 0.0;
    for (int dk = 0; dk < 2; ++dk)
      for (int dj = 0; dj < 2; ++dj)
        for (int di = 0; di < 2; ++di) {
          const double w = (di ? fr[0] : 1 - fr[0]) * (dj ? fr[1] : 1 - fr[1]) * (dk ? fr[2] : 1 - fr[2]);
          if (w == 0.0) continue;
          const std::size_t at = FaceIndex(a, i0[0] + di, i0[1] + dj, i0[2] + dk);
          v += w * f[at];
          u += w * g[at];
        }
    *fx = v;
    *gx = u;
  }
  // The gradient [1/m] of that interpolant of component a at x (what APIC carries per particle).
  Eigen::Vector3d InterpolateGradient(const std::vector<double>& f, int a, const Eigen::Vector3d& x) const {
    int i0[3];
    double fr[3];
    bool flat[3];
    FaceStencil(a, x, i0, fr, flat);
    Eigen::Vector3d grad = Eigen::Vector3d::Zero();
    for (int dk = 0; dk < 2; ++dk)
      for (int dj = 0; dj < 2; ++dj)
        for (int di = 0; di < 2; ++di) {
          if ((di && flat[0]) || (dj && flat[1]) || (dk && flat[2])) continue;
          const double wx = di ? fr[0] : 1 - fr[0], wy = dj ? fr[1] : 1 - fr[1], wz = dk ? fr[2] : 1 - fr[2];
          const double sx = di ? 1.0 : -1.0, sy = dj ? 1.0 : -1.0, sz = dk ? 1.0 : -1.0;
          const double value = f[FaceIndex(a, i0[0] + di, i0[1] + dj, i0[2] + dk)];
          grad += value * Eigen::Vector3d(flat[0] ? 0.0 : sx * wy * wz, flat[1] ? 0.0 : wx * sy * wz,
                                          flat[2] ? 0.0 : wx * wy * sz);
        }
    return grad / dx;
  }
  Eigen::Vector3d Velocity(const Eigen::Vector3d& x) const {
    return {Interpolate(face[0], 0, x), Interpolate(face[1], 1, x), Interpolate(face[2], 2, x)};
  }
  // Whether Velocity(x) reads only valid faces (liquid or extrapolated ones; face_valid).
  bool VelocityValid(const Eigen::Vector3d& x) const {
    for (int a = 0; a < 3; ++a) {
      int i0[3];
      double fr[3];
      bool flat[3];
      FaceStencil(a, x, i0, fr, flat);
      for (int dk = 0; dk < 2; ++dk)
        for (int dj = 0; dj < 2; ++dj)
          for (int di = 0; di < 2; ++di) {
            const double w = (di ? fr[0] : 1 - fr[0]) * (dj ? fr[1] : 1 - fr[1]) * (dk ? fr[2] : 1 - fr[2]);
            if (w != 0.0 && !face_valid[a][FaceIndex(a, i0[0] + di, i0[1] + dj, i0[2] + dk)]) return false;
          }
    }
    return true;
  }
};

}  // namespace pourplan::fluid
