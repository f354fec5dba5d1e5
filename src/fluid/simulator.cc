#include "pourplan/fluid/simulator.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "mac_grid.h"
#include "pourplan/common/error.h"
#include "pourplan/common/format.h"
#include "pourplan/common/math.h"
#include "pressure_solver.h"

namespace pourplan::fluid {
namespace {

constexpr double kFar = 1e9;

// Share of a triangle where a linear function with vertex values a, b, c is negative.
double TriangleInside(double a, double b, double c) {
  const int n = (a < 0) + (b < 0) + (c < 0);
  if (n == 0) return 0.0;
  if (n == 3) return 1.0;
  // Rotate so that the odd one out is first.
  if (n == 1) {
    if (b < 0)
      std::swap(a, b);
    else if (c < 0)
      std::swap(a, c);
    return (a / (a - b)) * (a / (a - c));
  }
  if (b >= 0)
    std::swap(a, b);
  else if (c >= 0)
    std::swap(a, c);
  return 1.0 - (a / (a - b)) * (a / (a - c));
}

// Share of a square face inside the solid, from the solid distance at its corners (in order
// around the square): four triangles around the centre, each exact for a linear field.
double SquareInside(double p0, double p1, double p2, double p3) {
  const double m = 0.25 * (p0 + p1 + p2 + p3);
  return 0.25 * (TriangleInside(p0, p1, m) + TriangleInside(p1, p2, m) + TriangleInside(p2, p3, m) +
                 TriangleInside(p3, p0, m));
}

// How far along from a (inside, phi < 0) to b the surface lies, for the ghost-fluid boundary.
double FractionInside(double a, double b) {
  if (a < 0 && b < 0) return 1.0;
  if (a < 0) return a / (a - b);
  if (b < 0) return b / (b - a);
  return 0.0;
}

}  // namespace

void SimulatorOptions::Validate() const {
  auto fail = [](const std::string& field, const std::string& expected, double found) {
    throw InputError("simulator options: " + field + ": expected " + expected + ", found " +
                     FormatNumber(found));
  };
  if (!(dx > 0)) fail("dx", "a cell size > 0 m", dx);
  if (!(cfl > 0 && cfl <= 5)) fail("cfl", "a number in (0, 5]", cfl);
  if (!(max_dt > 0)) fail("max_dt", "a time > 0 s", max_dt);
  if (!(flip_ratio >= 0 && flip_ratio <= 1)) fail("flip_ratio", "a number in [0, 1]", flip_ratio);
  if (particles_per_cell < 1 || particles_per_cell > 64)
    fail("particles_per_cell", "1 to 64", particles_per_cell);
  if (!(density > 0)) fail("density", "a density > 0 kg/m^3", density);
  if (!(pcg_tolerance > 0 && pcg_tolerance < 1)) fail("pcg_tolerance", "a number in (0, 1)", pcg_tolerance);
  if (pcg_max_iterations < 1) fail("pcg_max_iterations", "at least 1", pcg_max_iterations);
}

struct Simulator::Impl {
  SimulatorOptions options;
  MacGrid grid;
  Eigen::AlignedBox3d domain;
  std::shared_ptr<const ContainerSolid> source, target;
  std::vector<std::shared_ptr<const Solid>> solids;  // source, target (if any), obstacles
  double time = 0.0;
  double particle_volume = 0.0;
  std::vector<Eigen::Vector3d> x, v;
  std::vector<char> alive;      // false once out of the domain
  std::vector<char> in_source;  // at the end of the last step
  std::vector<char> in_solid;
  std::mt19937 rng;

  // ---- helpers ---------------------------------------------------------------------------
  double SolidDistance(const Eigen::Vector3d& p, double t, int* which = nullptr) const {
    double best = kFar;
    for (std::size_t s = 0; s < solids.size(); ++s) {
      const double d = solids[s]->Distance(p, t);
      if (d < best) {
        best = d;
        if (which != nullptr) *which = static_cast<int>(s);
      }
    }
    return best;
  }
  Eigen::Vector3d SolidGradient(const Eigen::Vector3d& p, double t) const {
    const double h = 1e-3 * grid.dx;
    Eigen::Vector3d g;
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[a] = h;
      g[a] = (SolidDistance(p + e, t) - SolidDistance(p - e, t)) / (2 * h);
    }
    const double n = g.norm();
    return n > 1e-12 ? Eigen::Vector3d(g / n) : Eigen::Vector3d::UnitZ();
  }

  double Seed(const std::function<bool(const Eigen::Vector3d&)>& inside) {
    const int per_axis = static_cast<int>(std::lround(std::cbrt(options.particles_per_cell)));
    const int per_cell = per_axis * per_axis * per_axis;
    particle_volume = std::pow(grid.dx, 3) / per_cell;
    std::uniform_real_distribution<double> jitter(0.0, 1.0);
    int added = 0;
    for (int k = 0; k < grid.nz; ++k)
      for (int j = 0; j < grid.ny; ++j)
        for (int i = 0; i < grid.nx; ++i)
          for (int s = 0; s < per_cell; ++s) {
            const int a = s % per_axis, b = (s / per_axis) % per_axis, c = s / (per_axis * per_axis);
            const Eigen::Vector3d local((a + jitter(rng)) / per_axis, (b + jitter(rng)) / per_axis,
                                        (c + jitter(rng)) / per_axis);
            const Eigen::Vector3d p = grid.origin + grid.dx * (Eigen::Vector3d(i, j, k) + local);
            if (!inside(p) || SolidDistance(p, time) <= 0.0) continue;
            x.push_back(p);
            v.push_back(solids.empty() ? Eigen::Vector3d::Zero() : source->Velocity(p, time));
            alive.push_back(1);
            in_source.push_back(source->InsideBoundingVolume(p, time) ? 1 : 0);
            in_solid.push_back(0);
            ++added;
          }
    return added * particle_volume;
  }

  // ---- the step's stages -----------------------------------------------------------------
  // Moves every particle through the grid velocity (midpoint rule), swept against each solid
  // in the solid's own frame: a path that would enter a solid stops at the last point outside.
  void AdvectParticles(double dt) {
    const double t0 = time, t1 = time + dt;
    std::vector<Eigen::Vector3d> centres(solids.size());
    std::vector<double> radii(solids.size());
    for (std::size_t s = 0; s < solids.size(); ++s) solids[s]->Bounds(t1, &centres[s], &radii[s]);
    tbb::parallel_for(std::size_t{0}, x.size(), [&](std::size_t p) {
      if (!alive[p]) return;
      const Eigen::Vector3d start = x[p];
      const Eigen::Vector3d mid = start + 0.5 * dt * grid.Velocity(start);
      Eigen::Vector3d end = start + dt * grid.Velocity(mid);
      for (std::size_t s = 0; s < solids.size(); ++s) {
        const Solid& solid = *solids[s];
        const double reach = (end - centres[s]).norm() - radii[s];
        if (reach > 2 * grid.dx) continue;
        // Where the particle's start point is carried by the solid's motion: in the solid's
        // frame the particle moves from there to `end`.
        const Eigen::Vector3d from = solid.Carry(start, t0, t1);
        const double len = (end - from).norm();
        const double step = std::max(1e-6, std::min(0.25 * solid.Thinnest(), 0.25 * grid.dx));
        const int samples = std::max(1, static_cast<int>(std::ceil(len / step)));
        Eigen::Vector3d last = from;
        bool hit = false;
        for (int k = 1; k <= samples; ++k) {
          const Eigen::Vector3d q = from + (end - from) * (static_cast<double>(k) / samples);
          if (solid.Distance(q, t1) < 0.0) {
            hit = true;
            break;
          }
          last = q;
        }
        if (hit) end = last;
      }
      // A particle still inside (it started inside, or two solids overlap): push it out.
      for (int it = 0; it < 3; ++it) {
        const double d = SolidDistance(end, t1);
        if (d >= 0.0) break;
        end -= (d - 1e-3 * grid.dx) * SolidGradient(end, t1);
      }
      x[p] = end;
      if (!domain.contains(end)) alive[p] = 0;
    });
  }

  // Solid distance at the nodes, open fractions and solid velocities on the faces, at time t.
  void UpdateSolids(double t) {
    std::vector<Eigen::Vector3d> centres(solids.size());
    std::vector<double> radii(solids.size());
    for (std::size_t s = 0; s < solids.size(); ++s) solids[s]->Bounds(t, &centres[s], &radii[s]);
    tbb::parallel_for(0, grid.nz + 1, [&](int k) {
      for (int j = 0; j <= grid.ny; ++j)
        for (int i = 0; i <= grid.nx; ++i) {
          const Eigen::Vector3d p = grid.NodePosition(i, j, k);
          double best = kFar;
          for (std::size_t s = 0; s < solids.size(); ++s) {
            const double bound = (p - centres[s]).norm() - radii[s];
            best = std::min(best, bound > 3 * grid.dx ? bound : solids[s]->Distance(p, t));
          }
          grid.node_solid_phi[grid.NodeIndex(i, j, k)] = best;
        }
    });
    double thinnest = grid.dx;
    for (const auto& solid : solids) thinnest = std::min(thinnest, solid->Thinnest());
    const double thin_step = 0.25 * thinnest;
    for (int a = 0; a < 3; ++a) {
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      tbb::parallel_for(0, grid.FaceDim(a, 2), [&](int k) {
        for (int j = 0; j < grid.FaceDim(a, 1); ++j)
          for (int i = 0; i < grid.FaceDim(a, 0); ++i) {
            int n[3] = {i, j, k};
            auto node = [&](int db, int dc) {
              int m[3] = {n[0], n[1], n[2]};
              m[b] += db;
              m[c] += dc;
              return grid.node_solid_phi[grid.NodeIndex(m[0], m[1], m[2])];
            };
            const double c0 = node(0, 0), c1 = node(1, 0), c2 = node(1, 1), c3 = node(0, 1);
            double open = 1.0 - SquareInside(c0, c1, c2, c3);
            // Walls thinner than a cell can slip between the nodes: close a face whenever the
            // segment between the two cell centres it joins passes through a solid. Only faces
            // near a solid need the test (the distance is 1-Lipschitz).
            if (open > 0.0 && std::min(std::min(c0, c1), std::min(c2, c3)) < grid.dx) {
              const Eigen::Vector3d centre = grid.FacePosition(a, i, j, k);
              Eigen::Vector3d axis = Eigen::Vector3d::Zero();
              axis[a] = 0.5 * grid.dx;
              const int samples = std::max(2, static_cast<int>(std::ceil(grid.dx / thin_step)));
              for (int q = 0; q <= samples && open > 0.0; ++q) {
                const Eigen::Vector3d p = centre - axis + (2.0 * q / samples) * axis;
                if (SolidDistance(p, t) < 0.0) open = 0.0;
              }
            }
            if (open < 1e-3) open = 0.0;
            const std::size_t f = grid.FaceIndex(a, i, j, k);
            grid.face_weight[a][f] = open;
            grid.face_solid[a][f] = 0.0;
            if (open < 1.0) {
              const Eigen::Vector3d p = grid.FacePosition(a, i, j, k);
              int which = -1;
              SolidDistance(p, t, &which);
              if (which >= 0)
                grid.face_solid[a][f] = solids[static_cast<std::size_t>(which)]->Velocity(p, t)[a];
            }
            // The domain's walls are open: liquid leaving it is counted as spilled.
          }
      });
    }
  }

  // Particle velocities to the faces (trilinear weights); faces no particle reaches are
  // left invalid for extrapolation.
  void TransferToGrid() {
    for (int a = 0; a < 3; ++a) {
      std::vector<double> sum(grid.FaceCount(a), 0.0), weight(grid.FaceCount(a), 0.0);
      for (std::size_t p = 0; p < x.size(); ++p) {
        if (!alive[p]) continue;
        Eigen::Vector3d g = (x[p] - grid.origin) / grid.dx - Eigen::Vector3d(0.5, 0.5, 0.5);
        g[a] += 0.5;
        int i0[3];
        double fr[3];
        for (int d = 0; d < 3; ++d) {
          i0[d] = static_cast<int>(std::floor(g[d]));
          fr[d] = g[d] - i0[d];
        }
        for (int dk = 0; dk < 2; ++dk)
          for (int dj = 0; dj < 2; ++dj)
            for (int di = 0; di < 2; ++di) {
              const int ii = i0[0] + di, jj = i0[1] + dj, kk = i0[2] + dk;
              if (ii < 0 || jj < 0 || kk < 0 || ii >= grid.FaceDim(a, 0) || jj >= grid.FaceDim(a, 1) ||
                  kk >= grid.FaceDim(a, 2)) {
                continue;
              }
              const double w = (di ? fr[0] : 1 - fr[0]) * (dj ? fr[1] : 1 - fr[1]) * (dk ? fr[2] : 1 - fr[2]);
              const std::size_t f = grid.FaceIndex(a, ii, jj, kk);
              sum[f] += w * v[p][a];
              weight[f] += w;
            }
      }
      for (std::size_t f = 0; f < sum.size(); ++f) {
        grid.face_valid[a][f] = weight[f] > 1e-9;
        grid.face[a][f] = grid.face_valid[a][f] ? sum[f] / weight[f] : 0.0;
      }
    }
    Extrapolate(2);
    for (int a = 0; a < 3; ++a) grid.face_old[a] = grid.face[a];
  }

  void ApplyBodyForces(double dt) {
    for (double& w : grid.face[2]) w -= kGravity * dt;
  }

  // Liquid signed distance at cell centres from the particles (each a ball of radius ~0.87 dx).
  // It is not extended into the solids: with walls about a cell thick that would join the
  // liquid to the air outside the container through the wall cells.
  void ComputeLiquidPhi() {
    const double r = 1.01 * grid.dx * std::sqrt(3.0) / 2.0;
    std::fill(grid.liquid_phi.begin(), grid.liquid_phi.end(), 3 * grid.dx);
    for (std::size_t p = 0; p < x.size(); ++p) {
      if (!alive[p]) continue;
      const Eigen::Vector3d g = (x[p] - grid.origin) / grid.dx - Eigen::Vector3d(0.5, 0.5, 0.5);
      const int ci = static_cast<int>(std::floor(g.x())), cj = static_cast<int>(std::floor(g.y())),
                ck = static_cast<int>(std::floor(g.z()));
      for (int k = std::max(0, ck - 1); k <= std::min(grid.nz - 1, ck + 2); ++k)
        for (int j = std::max(0, cj - 1); j <= std::min(grid.ny - 1, cj + 2); ++j)
          for (int i = std::max(0, ci - 1); i <= std::min(grid.nx - 1, ci + 2); ++i) {
            double& phi = grid.liquid_phi[grid.CellIndex(i, j, k)];
            phi = std::min(phi, (x[p] - grid.CellCentre(i, j, k)).norm() - r);
          }
    }
  }

  // Pressure projection: the divergence of (w u + (1 - w) u_solid) vanishes in every liquid
  // cell; air cells are at zero pressure through the ghost-fluid boundary.
  PcgResult Project(double dt, int* liquid_cells) {
    const double dx = grid.dx;
    const double scale = dt / (options.density * dx * dx);
    std::vector<int> row(grid.liquid_phi.size(), -1);
    PoissonSystem sys;
    auto open = [&](int a, int i, int j, int k) { return grid.face_weight[a][grid.FaceIndex(a, i, j, k)]; };
    for (int k = 0; k < grid.nz; ++k)
      for (int j = 0; j < grid.ny; ++j)
        for (int i = 0; i < grid.nx; ++i) {
          if (grid.liquid_phi[grid.CellIndex(i, j, k)] >= 0) continue;
          const double total = open(0, i, j, k) + open(0, i + 1, j, k) + open(1, i, j, k) +
                               open(1, i, j + 1, k) + open(2, i, j, k) + open(2, i, j, k + 1);
          if (total <= 0) continue;
          row[grid.CellIndex(i, j, k)] = sys.size();
          sys.diag.push_back(0.0);
          sys.off.push_back({0, 0, 0, 0, 0, 0});
          sys.nbr.push_back({-1, -1, -1, -1, -1, -1});
          sys.rhs.push_back(0.0);
        }
    *liquid_cells = sys.size();
    for (int k = 0; k < grid.nz; ++k)
      for (int j = 0; j < grid.ny; ++j)
        for (int i = 0; i < grid.nx; ++i) {
          const int r = row[grid.CellIndex(i, j, k)];
          if (r < 0) continue;
          const double phi_c = grid.liquid_phi[grid.CellIndex(i, j, k)];
          double& diag = sys.diag[static_cast<std::size_t>(r)];
          double& rhs = sys.rhs[static_cast<std::size_t>(r)];
          for (int d = 0; d < 6; ++d) {
            const int a = d / 2, side = d % 2;  // side 0: the lower face, 1: the upper face
            int f[3] = {i, j, k};
            if (side == 1) f[a] += 1;
            const std::size_t fi = grid.FaceIndex(a, f[0], f[1], f[2]);
            const double w = grid.face_weight[a][fi];
            const double flux = w * grid.face[a][fi] + (1 - w) * grid.face_solid[a][fi];
            rhs += (side == 1 ? -1.0 : 1.0) * flux / dx;
            if (w <= 0) continue;
            int n[3] = {i, j, k};
            n[a] += side == 1 ? 1 : -1;
            const bool inside =
                n[0] >= 0 && n[1] >= 0 && n[2] >= 0 && n[0] < grid.nx && n[1] < grid.ny && n[2] < grid.nz;
            const double phi_n = inside ? grid.liquid_phi[grid.CellIndex(n[0], n[1], n[2])] : 3 * dx;
            const int rn = inside ? row[grid.CellIndex(n[0], n[1], n[2])] : -1;
            if (phi_n < 0 && rn >= 0) {
              diag += w * scale;
              sys.off[static_cast<std::size_t>(r)][static_cast<std::size_t>(d)] = -w * scale;
              sys.nbr[static_cast<std::size_t>(r)][static_cast<std::size_t>(d)] = rn;
            } else {
              const double theta = std::max(0.01, FractionInside(phi_c, phi_n));
              diag += w * scale / theta;
            }
          }
        }
    std::vector<double> pressure;
    const PcgResult result = SolvePcg(sys, options.pcg_tolerance, options.pcg_max_iterations, &pressure);
    // Subtract the pressure gradient on every open face next to liquid.
    for (int a = 0; a < 3; ++a) {
      std::fill(grid.face_valid[a].begin(), grid.face_valid[a].end(), 0);
      for (int k = 0; k < grid.FaceDim(a, 2); ++k)
        for (int j = 0; j < grid.FaceDim(a, 1); ++j)
          for (int i = 0; i < grid.FaceDim(a, 0); ++i) {
            const std::size_t fi = grid.FaceIndex(a, i, j, k);
            if (grid.face_weight[a][fi] <= 0) continue;
            int lo[3] = {i, j, k};
            lo[a] -= 1;
            const bool has_lo = lo[a] >= 0, has_hi = (a == 0   ? i
                                                      : a == 1 ? j
                                                               : k) < (a == 0   ? grid.nx
                                                                       : a == 1 ? grid.ny
                                                                                : grid.nz);
            const double phi_lo = has_lo ? grid.liquid_phi[grid.CellIndex(lo[0], lo[1], lo[2])] : 3 * dx;
            const double phi_hi = has_hi ? grid.liquid_phi[grid.CellIndex(i, j, k)] : 3 * dx;
            if (!(phi_lo < 0 || phi_hi < 0)) continue;
            const int r_lo = has_lo ? row[grid.CellIndex(lo[0], lo[1], lo[2])] : -1;
            const int r_hi = has_hi ? row[grid.CellIndex(i, j, k)] : -1;
            const double p_lo = r_lo >= 0 ? pressure[static_cast<std::size_t>(r_lo)] : 0.0;
            const double p_hi = r_hi >= 0 ? pressure[static_cast<std::size_t>(r_hi)] : 0.0;
            double theta = 1.0;
            if (phi_lo >= 0 || phi_hi >= 0) theta = std::max(0.01, FractionInside(phi_lo, phi_hi));
            grid.face[a][fi] -= scale * dx * (p_hi - p_lo) / theta;
            grid.face_valid[a][fi] = 1;
          }
    }
    return result;
  }

  // Carries valid face velocities outwards by `layers` faces (averaging valid neighbours),
  // then gives closed faces the solid's velocity.
  void Extrapolate(int layers) {
    for (int a = 0; a < 3; ++a) {
      const int nx = grid.FaceDim(a, 0), ny = grid.FaceDim(a, 1), nz = grid.FaceDim(a, 2);
      std::vector<char> valid = grid.face_valid[a];
      for (int layer = 0; layer < layers; ++layer) {
        std::vector<char> next = valid;
        std::vector<double> value = grid.face[a];
        for (int k = 0; k < nz; ++k)
          for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
              const std::size_t f = grid.FaceIndex(a, i, j, k);
              if (valid[f]) continue;
              double sum = 0;
              int count = 0;
              const int nb[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k},
                                    {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
              for (const auto& n : nb) {
                if (n[0] < 0 || n[1] < 0 || n[2] < 0 || n[0] >= nx || n[1] >= ny || n[2] >= nz) continue;
                const std::size_t g = grid.FaceIndex(a, n[0], n[1], n[2]);
                if (valid[g]) {
                  sum += grid.face[a][g];
                  ++count;
                }
              }
              if (count > 0) {
                value[f] = sum / count;
                next[f] = 1;
              }
            }
        grid.face[a] = value;
        valid = next;
      }
      for (std::size_t f = 0; f < grid.face[a].size(); ++f) {
        if (grid.face_weight[a][f] <= 0) grid.face[a][f] = grid.face_solid[a][f];
      }
    }
  }

  void TransferToParticles() {
    const double alpha = options.flip_ratio;
    tbb::parallel_for(std::size_t{0}, x.size(), [&](std::size_t p) {
      if (!alive[p]) return;
      const Eigen::Vector3d u_new = grid.Velocity(x[p]);
      const Eigen::Vector3d u_old = grid.OldVelocity(x[p]);
      v[p] = (1 - alpha) * u_new + alpha * (v[p] + u_new - u_old);
    });
  }

  double MaxSpeed() const {
    double m = 0.0;
    for (std::size_t p = 0; p < v.size(); ++p) {
      if (alive[p]) m = std::max(m, v[p].norm());
    }
    return m;
  }

  double MaxWallSpeed(double t) const {
    double m = 0.0;
    for (const auto& s : solids) {
      Eigen::Vector3d c;
      double r;
      s->Bounds(t, &c, &r);
      // The fastest point of a rigid body within its bounding sphere: |v| + |w| r.
      Eigen::Vector3d probe[7] = {c,
                                  c + r * Eigen::Vector3d::UnitX(),
                                  c - r * Eigen::Vector3d::UnitX(),
                                  c + r * Eigen::Vector3d::UnitY(),
                                  c - r * Eigen::Vector3d::UnitY(),
                                  c + r * Eigen::Vector3d::UnitZ(),
                                  c - r * Eigen::Vector3d::UnitZ()};
      for (const auto& q : probe) m = std::max(m, s->Velocity(q, t).norm());
    }
    return m;
  }
};

Simulator::Simulator(const SimulatorOptions& options, const Eigen::AlignedBox3d& domain,
                     std::shared_ptr<const ContainerSolid> source,
                     std::shared_ptr<const ContainerSolid> target,
                     std::vector<std::shared_ptr<const Solid>> obstacles)
    : impl_(std::make_unique<Impl>()) {
  options.Validate();
  if (!source) throw InputError("simulator: a source container is required");
  if (domain.isEmpty() || domain.volume() <= 0) throw InputError("simulator: the domain box is empty");
  Impl& m = *impl_;
  m.options = options;
  m.rng.seed(options.seed);
  const Eigen::Vector3d size = domain.sizes();
  const int nx = std::max(2, static_cast<int>(std::ceil(size.x() / options.dx)));
  const int ny = std::max(2, static_cast<int>(std::ceil(size.y() / options.dx)));
  const int nz = std::max(2, static_cast<int>(std::ceil(size.z() / options.dx)));
  const double cells = static_cast<double>(nx) * ny * nz;
  if (cells > 6e7) {
    throw InputError("simulator: dx: expected at most 6e7 cells in the domain, found " + FormatNumber(cells) +
                     " (use a larger dx or a smaller domain)");
  }
  m.grid.dx = options.dx;
  m.grid.origin = domain.min();
  m.grid.Resize(nx, ny, nz);
  m.domain = Eigen::AlignedBox3d(m.grid.origin, m.grid.origin + options.dx * Eigen::Vector3d(nx, ny, nz));
  m.source = std::move(source);
  m.target = std::move(target);
  m.solids.push_back(m.source);
  if (m.target) m.solids.push_back(m.target);
  for (auto& o : obstacles) m.solids.push_back(std::move(o));
  m.time = m.source->motion().start_time();
  m.UpdateSolids(m.time);
}

Simulator::~Simulator() = default;

double Simulator::FillSource(double volume) {
  Impl& m = *impl_;
  const auto& c = m.source->container();
  if (!(volume > 0 && volume <= c.bounding_volume())) {
    throw InputError("simulator: fill volume: expected (0, " + FormatNumber(c.bounding_volume()) +
                     "] m^3, found " + FormatNumber(volume));
  }
  // The level along the axis that holds `volume` (frustum sums, bisection).
  auto held = [&](double h) {
    double sum = 0.0;
    const auto& p = c.spec().profile;
    for (std::size_t i = 0; i + 1 < p.size() && p[i].y() < h; ++i) {
      const double z1 = std::min(h, p[i + 1].y());
      const double r0 = p[i].x(), r1 = c.RadiusAt(z1), dz = z1 - p[i].y();
      sum += kPi * dz * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0;
    }
    return sum;
  };
  double lo = 0.0, hi = c.height();
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (held(mid) < volume ? lo : hi) = mid;
  }
  const double level = 0.5 * (lo + hi);
  const Eigen::Isometry3d inv = m.source->motion().Pose(m.time).inverse();
  return m.Seed([&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = inv * p;
    return q.z() <= level && c.InsideBoundingVolume(q);
  });
}

double Simulator::FillBox(const Eigen::AlignedBox3d& box) {
  return impl_->Seed([&](const Eigen::Vector3d& p) { return box.contains(p); });
}

StepReport Simulator::Step(double max_dt) {
  Impl& m = *impl_;
  StepReport report;
  const double speed = m.MaxSpeed() + m.MaxWallSpeed(m.time);
  double dt = std::min(max_dt, m.options.max_dt);
  if (speed > 0) dt = std::min(dt, m.options.cfl * m.grid.dx / speed);
  dt = std::max(dt, 1e-6);
  using Clock = std::chrono::steady_clock;
  auto since = [](Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  auto t0 = Clock::now();
  m.AdvectParticles(dt);
  report.seconds_advect = since(t0);
  m.time += dt;
  t0 = Clock::now();
  m.UpdateSolids(m.time);
  report.seconds_solids = since(t0);
  t0 = Clock::now();
  m.TransferToGrid();
  report.seconds_transfer = since(t0);
  m.ApplyBodyForces(dt);
  t0 = Clock::now();
  m.ComputeLiquidPhi();
  const PcgResult pcg = m.Project(dt, &report.liquid_cells);
  report.seconds_pressure = since(t0);
  m.Extrapolate(3);
  t0 = Clock::now();
  m.TransferToParticles();
  report.seconds_transfer += since(t0);

  report.time = m.time;
  report.dt = dt;
  report.pressure_iterations = pcg.iterations;
  report.pressure_residual = pcg.residual;
  report.pressure_converged = pcg.converged;
  double out_speed = 0.0;
  for (std::size_t p = 0; p < m.x.size(); ++p) {
    const bool now = m.alive[p] && m.source->InsideBoundingVolume(m.x[p], m.time);
    if (m.in_source[p] && !now) {
      ++report.left_source;
      out_speed += m.v[p].norm();
    }
    m.in_source[p] = now ? 1 : 0;
  }
  report.v_out = report.left_source > 0 ? out_speed / report.left_source : 0.0;
  report.counts = Count();
  report.volume_in_source = report.counts.in_source * m.particle_volume;
  report.max_speed = m.MaxSpeed();
  return report;
}

double Simulator::time() const {
  return impl_->time;
}
const Eigen::AlignedBox3d& Simulator::domain() const {
  return impl_->domain;
}
double Simulator::particle_volume() const {
  return impl_->particle_volume;
}
const std::vector<Eigen::Vector3d>& Simulator::positions() const {
  return impl_->x;
}
const std::vector<Eigen::Vector3d>& Simulator::velocities() const {
  return impl_->v;
}

ParticleCounts Simulator::Count() const {
  const Impl& m = *impl_;
  ParticleCounts c;
  c.total = static_cast<int>(m.x.size());
  for (std::size_t p = 0; p < m.x.size(); ++p) {
    if (!m.alive[p]) {
      ++c.spilled;
      continue;
    }
    if (m.SolidDistance(m.x[p], m.time) < -0.1 * m.grid.dx) ++c.in_solid;
    if (m.source->InsideBoundingVolume(m.x[p], m.time)) {
      ++c.in_source;
    } else if (m.target && m.target->InsideBoundingVolume(m.x[p], m.time)) {
      ++c.in_target;
    } else {
      ++c.in_flight;
    }
  }
  return c;
}

double Simulator::MeanSpeedRelativeTo(const Solid& solid) const {
  const Impl& m = *impl_;
  double sum = 0.0;
  int n = 0;
  for (std::size_t p = 0; p < m.x.size(); ++p) {
    if (!m.alive[p]) continue;
    sum += (m.v[p] - solid.Velocity(m.x[p], m.time)).norm();
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

}  // namespace pourplan::fluid
