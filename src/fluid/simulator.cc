#include "pourplan/fluid/simulator.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>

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
#include "pourplan/fluid/outflow.h"
#include "pressure_solver.h"
#include "viscosity_solver.h"

namespace pourplan::fluid {
namespace {

constexpr double kFar = 1e9;
// The density ratio is reported only when its standard error is below this (relative), and
// only over at least this many interior cells: the spread of a handful of cells says nothing
// of the standard error (two cells of 7 particles each "measured" a 14 % drift exactly).
constexpr double kDensityRatioError = 0.004;
constexpr int kDensityRatioMinCells = 64;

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

// Share of a cube outside the solid, from the solid distance at its eight corners (corner q
// at offsets (q & 1, q >> 1 & 1, q >> 2 & 1)): the trilinear field sampled at the centres of
// 4 x 4 x 4 sub-cubes, each counted outside where the field is >= 0. 1 when no corner is
// inside.
double CubeOutside(const double (&corner)[8]) {
  if (*std::min_element(corner, corner + 8) >= 0.0) return 1.0;
  constexpr int kN = 4;
  double along_x[4][kN];  // the four x edges (by y and z corner), at the sub-cubes' x
  for (int e = 0; e < 4; ++e)
    for (int s = 0; s < kN; ++s) {
      const double u = (s + 0.5) / kN;
      along_x[e][s] = (1 - u) * corner[2 * e] + u * corner[2 * e + 1];
    }
  int outside = 0;
  for (int sy = 0; sy < kN; ++sy) {
    const double w = (sy + 0.5) / kN;
    for (int sx = 0; sx < kN; ++sx) {
      const double bottom = (1 - w) * along_x[0][sx] + w * along_x[1][sx];  // z = 0
      const double top = (1 - w) * along_x[2][sx] + w * along_x[3][sx];     // z = 1
      for (int sz = 0; sz < kN; ++sz) {
        const double z = (sz + 0.5) / kN;
        if ((1 - z) * bottom + z * top >= 0.0) ++outside;
      }
    }
  }
  return static_cast<double>(outside) / (kN * kN * kN);
}

// A particle's path through a step: its points and their times, `chords` chords (one, or the
// sub-steps of an outlier, SimulatorOptions::cfl_outliers), each chord's velocity.
struct SubPath {
  static constexpr int kMost = 8;
  int chords = 1;
  Eigen::Vector3d point[kMost + 1];
  double time[kMost + 1];
  Eigen::Vector3d velocity[kMost];
};

// How far along from a (inside, phi < 0) to b the surface lies, for the ghost-fluid boundary.
double FractionInside(double a, double b) {
  if (a < 0 && b < 0) return 1.0;
  if (a < 0) return a / (a - b);
  if (b < 0) return b / (b - a);
  return 0.0;
}

// Walks the segment a -> b by sphere tracing on a signed distance `distance` (a lower bound
// of the true distance is enough), with steps of at least `min_step`. True when a sample is
// inside (negative); *last is then the sample before it (a when a itself is inside), and b
// otherwise.
template <class Distance>
bool MarchHits(Distance&& distance, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double min_step,
               Eigen::Vector3d* last) {
  const double len = (b - a).norm();
  *last = a;
  double s = 0.0;
  while (true) {
    const Eigen::Vector3d q = len > 0 ? Eigen::Vector3d(a + (b - a) * (s / len)) : a;
    const double d = distance(q);
    if (d < 0.0) return true;
    *last = q;
    if (s >= len) return false;
    if (s == 0.0 && d >= len) {  // the whole segment lies within the first sample's ball
      *last = b;
      return false;
    }
    s = std::min(len, s + std::max(d, min_step));
  }
}

}  // namespace

void RethrowNamingDx(const InputError& e, const std::string& origin, double dx) {
  const std::string m = e.what(), option = "simulator options: dx: ", cells = "simulator: dx: ";
  if (m.rfind(option, 0) == 0) throw InputError(origin + ": " + m.substr(option.size()));
  if (m.rfind(cells, 0) == 0)
    throw InputError(origin + " " + FormatNumber(dx) + ": " + m.substr(cells.size()));
  throw e;
}

void SimulatorOptions::Validate() const {
  auto fail = [](const std::string& field, const std::string& expected, double found) {
    throw InputError("simulator options: " + field + ": expected " + expected + ", found " +
                     FormatNumber(found));
  };
  if (!(dx > 0) || !std::isfinite(dx)) fail("dx", "a cell size > 0 m", dx);
  if (!(cfl > 0 && cfl <= 5)) fail("cfl", "a number in (0, 5]", cfl);
  if (!(max_dt > 0)) fail("max_dt", "a time > 0 s", max_dt);
  if (!(cfl_outliers >= 0 && cfl_outliers <= kMaxCflOutliers))
    fail("cfl_outliers", "a share in [0, " + FormatNumber(kMaxCflOutliers) + "]", cfl_outliers);
  if (!(flip_ratio >= 0 && flip_ratio <= 1)) fail("flip_ratio", "a number in [0, 1]", flip_ratio);
  if (particles_per_cell < 1 || particles_per_cell > 64)
    fail("particles_per_cell", "1 to 64", particles_per_cell);
  if (!(density > 0 && density <= kMaxLiquidDensity))
    fail("density", "a density in (0, " + FormatNumber(kMaxLiquidDensity) + "] kg/m^3", density);
  if (!(viscosity >= 0 && viscosity <= kMaxLiquidViscosity))
    fail("viscosity", "a dynamic viscosity in [0, " + FormatNumber(kMaxLiquidViscosity) + "] Pa s",
         viscosity);
  if (!(pcg_tolerance > 0 && pcg_tolerance < 1)) fail("pcg_tolerance", "a number in (0, 1)", pcg_tolerance);
  if (pcg_max_iterations < 1) fail("pcg_max_iterations", "at least 1", pcg_max_iterations);
  if (!(density_correction >= 0 && density_correction <= 1))
    fail("density_correction", "a share in [0, 1]", density_correction);
  if (max_separation_passes < 1) fail("max_separation_passes", "at least 1", max_separation_passes);
  if (!(wall_friction >= 0 && wall_friction <= 1))
    fail("wall_friction", "a skin-friction coefficient in [0, 1]", wall_friction);
  if (!(wall_friction_band >= 0 && wall_friction_band <= 0.1))
    fail("wall_friction_band", "a depth in [0, 0.1] m", wall_friction_band);
  if (pressure_predictor && reflection)
    throw InputError(
        "simulator options: pressure_predictor: expected off with reflection (each is a way "
        "of taking the splitting's loss away; pick one)");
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
  std::vector<Eigen::Matrix3d> affine;  // APIC: row a = the gradient of velocity component a [1/s]
  std::vector<char> alive;              // false once out of the domain
  std::vector<char> in_source;          // at the end of the last step
  std::vector<char> in_solid;
  std::vector<char> now_in_source;  // scratch of Step
  // The grid velocity at each particle as the last TransferToParticles found it: where the
  // next advection starts (nothing moves a particle or changes the grid in between).
  std::vector<Eigen::Vector3d> grid_v;
  bool grid_v_ready = false;
  std::mt19937 rng;
  std::vector<double> transfer_weight[3];  // scratch of TransferToGrid, kept between steps
  std::vector<std::vector<std::pair<std::size_t, double>>> friction_changes[3];  // scratch, per z layer
  std::vector<double> rough_static_phi;   // the fixed solids but the frictionless ones, at the nodes
  std::vector<int> extrapolate_stamp[3];  // scratch of Extrapolate
  int stamp_generation[3] = {0, 0, 0};
  // The closed faces (open fraction 0) of the active box, in index order, found by UpdateSolids;
  // ConstrainClosedFaces' values for them.
  std::vector<std::size_t> closed_faces[3];
  // Cells released from a wall by the last projection (separating walls), listed and marked.
  std::vector<std::size_t> released_list;
  std::vector<char> released_mark;
  std::vector<std::vector<std::size_t>> closed_by_layer[3];  // scratch of ComputeFaces: per z layer
  std::vector<double> constrained[3];
  // Per closed face, the wall's velocity and normal at this step's time: both calls of a step
  // ask for the same ones (0: not yet asked since UpdateSolids).
  std::vector<char> closed_ready[3];
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> closed_wall[3];
  std::vector<int> project_row;                        // scratch of Project: unknown of each cell or -1
  std::vector<std::size_t> project_wet;                // scratch of Project: cells with liquid_phi < 0
  std::vector<std::vector<std::size_t>> wet_by_layer;  // scratch of Project: those per z layer
  std::vector<int> cell_count;                         // particles per cell after advection
  std::vector<int> cell_particle;                      // one particle of each cell with any
  std::vector<int> particle_cell_k;                    // each live particle's cell along z, after advection
  std::vector<int> slab_cut;                           // ForSlabs' cell layers, cut by UpdateActiveBox
  std::vector<double> nearest_sq;  // scratch of ComputeLiquidPhi: squared distance per cell
  std::vector<int> nearest_p;      // scratch of ComputeLiquidPhi: the nearest particle per cell
  std::vector<char> across;        // scratch of ComputeLiquidPhi: the nearest lies across a solid
  // Scratch of ComputeLiquidPhi: the cells round the marked ones (flags, all 0 between calls,
  // and their list) and the particles in them as (cell, particle), sorted.
  std::vector<char> near_marked;
  std::vector<std::size_t> near_marked_list;
  std::vector<std::pair<std::size_t, int>> near_members;
  double max_wall_speed = 0.0;     // over the motion [m/s]
  double speed_limit = 0.0;        // a particle faster than this is a blow-up [m/s]
  std::string failure;             // why the run stopped (a blow-up); empty while it runs
  // UpdateSolids: the fixed solids' node distances and face fractions, made once.
  bool static_done = false;
  double solids_time = -1e300;               // the time grid.node_solid_phi is for
  std::vector<char> static_normal_ready[3];  // ConstrainClosedFaces: fixed walls' normals, kept
  std::vector<Eigen::Vector3d> static_normal[3];
  std::vector<const Solid*> static_solids, moving_solids, all_solid_list;
  std::vector<double> static_node_phi, moving_node_phi;
  std::vector<double> static_face_weight[3];
  std::vector<std::size_t> static_closed[3];  // faces the fixed solids alone close, in index order
  std::vector<char> node_block_near;          // scratch of NodeDistances
  ViscositySolver viscosity;
  PoissonSystem project_sys;    // the last pressure system (CorrectDensity reuses it)
  double project_factor = 0.0;  // its gradient factor
  std::vector<double> project_solution, correction_solution;
  // The density correction's solve (CorrectDensity), done beside the pressure's when Project
  // could (correction_ready), and the last system's preconditioner, which both use.
  std::vector<double> correction_rhs;
  MicPreconditioner project_preconditioner;
  PcgResult correction_result;
  bool correction_ready = false;
  static constexpr double kCorrectionTolerance = 1e-3;
  static constexpr int kCorrectionMaxIterations = 200;
  // Extrapolate's valid faces by z layer, per component.
  std::vector<std::vector<std::size_t>> extrapolate_layers[3];
  std::vector<char> project_state;  // scratch of Project
  std::vector<std::size_t> project_unknown, project_unknown_wet;
  std::vector<double> correction[3];  // scratch of CorrectDensity: displacement on the faces
  std::vector<double> speed_scratch;  // StepSpeed's squared speeds
  int seeded_per_cell = 8;
  // Pressure predictor (SimulatorOptions::pressure_predictor): the acceleration the last
  // projection gave each face between two liquid cells [m/s^2], and the faces it was given on.
  std::vector<double> press_accel[3], prev_accel[3];  // this step's and the step before's
  std::vector<std::size_t> accel_faces[3], prev_faces[3];
  int accel_records = 0;
  double accel_interval = 1.0;      // the time between the two records [s]
  bool record_accel = false;        // while the step's final projection records (BeginAccelRecord)
  double record_dt = 1.0;           // that projection's step
  double blend_steps = 1.0;  // this step's length in the FLIP blend's units (SimulatorOptions::flip_ratio)
  std::vector<char> accel_mark[3];  // scratch of ExtendAccel

  // ---- the active box ----------------------------------------------------------------------
  // Cells [act_lo, act_hi) along each axis: every live particle lies inside with ActiveMargin()
  // cells to spare. Outside it every field keeps its default (no liquid, no velocity, the
  // fixed solids' faces and distances, no moving solid), so a step's work follows the
  // liquid's extent, not the domain's (a plan's box covers the cup's whole path and the
  // target; the liquid fills a few percent of it). No stage reads outside the box: particle
  // stencils reach 2 cells, the extrapolation 3 faces, the next advection cfl cells.
  struct Range3 {
    int lo[3], hi[3];  // half-open
    bool Contains(int i, int j, int k) const {
      return i >= lo[0] && i < hi[0] && j >= lo[1] && j < hi[1] && k >= lo[2] && k < hi[2];
    }
    bool Empty() const { return hi[0] <= lo[0] || hi[1] <= lo[1] || hi[2] <= lo[2]; }
  };
  int act_lo[3] = {0, 0, 0}, act_hi[3] = {0, 0, 0};
  // The faces the last per-step pass for the moving solids visited (UpdateSolids).
  Range3 moving_faces[3] = {{{0, 0, 0}, {0, 0, 0}}, {{0, 0, 0}, {0, 0, 0}}, {{0, 0, 0}, {0, 0, 0}}};
  int ActiveMargin() const { return 6 + static_cast<int>(std::ceil(options.cfl)); }
  Range3 CellRange() const { return {{act_lo[0], act_lo[1], act_lo[2]}, {act_hi[0], act_hi[1], act_hi[2]}}; }
  // Faces of component a bounding the box's cells; nodes at the box's cell corners.
  Range3 FaceRange(int a) const {
    Range3 r = CellRange();
    if (!r.Empty()) r.hi[a] += 1;
    return r;
  }
  Range3 NodeRange() const {
    Range3 r = CellRange();
    if (!r.Empty())
      for (int d = 0; d < 3; ++d) r.hi[d] += 1;
    return r;
  }
  // f(i, j, k) over r in index order (k, then j, then i).
  template <typename F>
  static void ForEach(const Range3& r, F&& f) {
    if (r.Empty()) return;
    for (int k = r.lo[2]; k < r.hi[2]; ++k)
      for (int j = r.lo[1]; j < r.hi[1]; ++j)
        for (int i = r.lo[0]; i < r.hi[0]; ++i) f(i, j, k);
  }
  // f(i, j, k) over r, the z layers in parallel: for work where each point writes only its own.
  template <typename F>
  static void ParallelForEach(const Range3& r, F&& f) {
    if (r.Empty()) return;
    tbb::parallel_for(r.lo[2], r.hi[2], [&](int k) {
      for (int j = r.lo[1]; j < r.hi[1]; ++j)
        for (int i = r.lo[0]; i < r.hi[0]; ++i) f(i, j, k);
    });
  }
  // f(k_begin, k_end) over the slabs of the box's cell layers along z (slab_cut), in
  // parallel. The scattering stages visit every particle in index order in each slab and
  // write only the slab's own cells or faces, so each sum runs in the order of one serial
  // pass: the result is the same for any split and thread count.
  template <typename F>
  void ForSlabs(F&& f) const {
    if (slab_cut.size() < 2) return;
    tbb::parallel_for(std::size_t{0}, slab_cut.size() - 1,
                      [&](std::size_t s) { f(slab_cut[s], slab_cut[s + 1]); });
  }
  // Cuts the box's cell layers into slabs holding about equal shares of the live particles.
  void CutSlabs() {
    slab_cut.clear();
    const int lo = act_lo[2], hi = act_hi[2];
    if (hi <= lo) return;
    const int slabs = std::min(hi - lo, 2 * tbb::this_task_arena::max_concurrency());
    std::vector<long long> below(static_cast<std::size_t>(hi - lo) + 1, 0);
    for (std::size_t p = 0; p < x.size(); ++p) {
      if (!alive[p]) continue;
      const int k = std::clamp(particle_cell_k[p], lo, hi - 1);
      ++below[static_cast<std::size_t>(k - lo) + 1];
    }
    for (std::size_t k = 1; k < below.size(); ++k) below[k] += below[k - 1];
    slab_cut.assign(static_cast<std::size_t>(slabs) + 1, lo);
    slab_cut.back() = hi;
    for (int s = 1; s < slabs; ++s) {
      const long long share = below.back() * s / slabs;
      int k = slab_cut[static_cast<std::size_t>(s) - 1] + 1;
      while (k < hi - (slabs - s) && below[static_cast<std::size_t>(k - lo)] < share) ++k;
      slab_cut[static_cast<std::size_t>(s)] = k;
    }
  }
  // The box around the live particles (after advection); what leaves it returns to defaults.
  void UpdateActiveBox() {
    const int n[3] = {grid.nx, grid.ny, grid.nz};
    // Each live particle's cell, and the box round them (a min/max: the same for any split).
    particle_cell_k.resize(x.size());
    struct Bounds {
      int lo[3], hi[3];
      bool any;
    };
    const Bounds none{{n[0], n[1], n[2]}, {0, 0, 0}, false};
    const Bounds found = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, x.size(), 1024), none,
        [&](const tbb::blocked_range<std::size_t>& range, Bounds b) {
          for (std::size_t p = range.begin(); p != range.end(); ++p) {
            if (!alive[p]) continue;
            b.any = true;
            const Eigen::Vector3d g = (x[p] - grid.origin) / grid.dx;
            for (int d = 0; d < 3; ++d) {
              const int c = std::clamp(static_cast<int>(std::floor(g[d])), 0, n[d] - 1);
              b.lo[d] = std::min(b.lo[d], c);
              b.hi[d] = std::max(b.hi[d], c + 1);
            }
            particle_cell_k[p] = std::clamp(static_cast<int>(std::floor(g[2])), 0, n[2] - 1);
          }
          return b;
        },
        [](Bounds a, const Bounds& b) {
          for (int d = 0; d < 3; ++d) {
            a.lo[d] = std::min(a.lo[d], b.lo[d]);
            a.hi[d] = std::max(a.hi[d], b.hi[d]);
          }
          a.any = a.any || b.any;
          return a;
        });
    int lo[3] = {found.lo[0], found.lo[1], found.lo[2]}, hi[3] = {found.hi[0], found.hi[1], found.hi[2]};
    const bool any = found.any;
    const int margin = ActiveMargin();
    for (int d = 0; d < 3; ++d) {
      if (!any) {
        lo[d] = hi[d] = 0;
        continue;
      }
      lo[d] = std::max(0, lo[d] - margin);
      hi[d] = std::min(n[d], hi[d] + margin);
    }
    if (std::equal(lo, lo + 3, act_lo) && std::equal(hi, hi + 3, act_hi)) return;
    const Range3 old_cells = CellRange(), old_nodes = NodeRange();
    Range3 old_faces[3] = {FaceRange(0), FaceRange(1), FaceRange(2)};
    std::copy(lo, lo + 3, act_lo);
    std::copy(hi, hi + 3, act_hi);
    const Range3 new_cells = CellRange(), new_nodes = NodeRange();
    ForEach(old_cells, [&](int i, int j, int k) {
      if (new_cells.Contains(i, j, k)) return;
      const std::size_t c = grid.CellIndex(i, j, k);
      grid.liquid_phi[c] = 3 * grid.dx;
      if (c < cell_count.size()) cell_count[c] = 0;
    });
    ForEach(old_nodes, [&](int i, int j, int k) {
      if (new_nodes.Contains(i, j, k)) return;
      const std::size_t nd = grid.NodeIndex(i, j, k);
      grid.node_solid_phi[nd] = static_node_phi[nd];
      if (nd < moving_node_phi.size()) moving_node_phi[nd] = kFar;
    });
    for (int a = 0; a < 3; ++a) {
      const Range3 new_faces = FaceRange(a);
      ForEach(old_faces[a], [&](int i, int j, int k) {
        if (new_faces.Contains(i, j, k)) return;
        const std::size_t f = grid.FaceIndex(a, i, j, k);
        grid.face[a][f] = 0.0;
        grid.face_old[a][f] = 0.0;
        grid.face_valid[a][f] = 0;
        grid.face_weight[a][f] = static_face_weight[a][f];
        grid.face_solid[a][f] = 0.0;
      });
    }
  }

  // ---- helpers ---------------------------------------------------------------------------
  // The cell of nodes holding p (clamped to the grid): its lower node and p's fractions in it.
  void NodeCell(const Eigen::Vector3d& p, int i0[3], double fr[3]) const {
    const Eigen::Vector3d g = (p - grid.origin) / grid.dx;
    const int n[3] = {grid.nx, grid.ny, grid.nz};
    for (int d = 0; d < 3; ++d) {
      const double c = std::clamp(g[d], 0.0, n[d] - 1e-9);
      i0[d] = std::min(static_cast<int>(c), n[d] - 1);
      fr[d] = c - i0[d];
    }
  }
  // The gradient of that interpolant in the cell holding p, times dx (for its direction).
  Eigen::Vector3d NodeGradient(const std::vector<double>& phi, const Eigen::Vector3d& p) const {
    int i0[3];
    double fr[3];
    NodeCell(p, i0, fr);
    Eigen::Vector3d grad = Eigen::Vector3d::Zero();
    for (int dk = 0; dk < 2; ++dk)
      for (int dj = 0; dj < 2; ++dj)
        for (int di = 0; di < 2; ++di) {
          const double wx = di ? fr[0] : 1 - fr[0], wy = dj ? fr[1] : 1 - fr[1], wz = dk ? fr[2] : 1 - fr[2];
          const double value = phi[grid.NodeIndex(i0[0] + di, i0[1] + dj, i0[2] + dk)];
          grad += value * Eigen::Vector3d((di ? 1.0 : -1.0) * wy * wz, wx * (dj ? 1.0 : -1.0) * wz,
                                          wx * wy * (dk ? 1.0 : -1.0));
        }
    return grad;
  }
  // Trilinear interpolation of a node field (clamped to the grid). For a distance field f with
  // exact values near surfaces and lower bounds of |f| elsewhere, f(p) >= value - 0.87 dx.
  double InterpolateNodes(const std::vector<double>& phi, const Eigen::Vector3d& p) const {
    int i0[3];
    double fr[3];
    NodeCell(p, i0, fr);
    double sum = 0.0;
    for (int dk = 0; dk < 2; ++dk)
      for (int dj = 0; dj < 2; ++dj)
        for (int di = 0; di < 2; ++di) {
          const double w = (di ? fr[0] : 1 - fr[0]) * (dj ? fr[1] : 1 - fr[1]) * (dk ? fr[2] : 1 - fr[2]);
          sum += w * phi[grid.NodeIndex(i0[0] + di, i0[1] + dj, i0[2] + dk)];
        }
    return sum;
  }
  // True when x is deeper than `depth` (< 0) inside some solid; skips far solids by their
  // bounding spheres, and everything when the node distances (at this time) put the point
  // more than a cell from every solid.
  bool InsideASolid(const Eigen::Vector3d& p, double t, double depth) const {
    if (static_done && t == solids_time && InterpolateNodes(grid.node_solid_phi, p) > grid.dx) return false;
    for (const auto& solid : solids) {
      Eigen::Vector3d c;
      double r;
      solid->Bounds(t, &c, &r);
      if ((p - c).squaredNorm() > r * r) continue;
      if (solid->Distance(p, t) < depth) return true;
    }
    return false;
  }
  // Distance to the nearest solid; solids whose bounding sphere is farther than the best so
  // far are skipped (the sphere's distance bounds theirs from below).
  double SolidDistance(const Eigen::Vector3d& p, double t, int* which = nullptr) const {
    double best = kFar;
    for (std::size_t s = 0; s < solids.size(); ++s) {
      Eigen::Vector3d c;
      double r;
      solids[s]->Bounds(t, &c, &r);
      if ((p - c).norm() - r > best) continue;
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

  // A particle stopped at a wall keeps no velocity into it (relative to the wall): without
  // this its FLIP velocity would keep gathering gravity while the wall holds it in place.
  // Unit gradient of one solid's distance (pointing out of it); zero where it vanishes.
  Eigen::Vector3d SurfaceNormal(const Solid& solid, const Eigen::Vector3d& at, double t) const {
    const double h = 1e-3 * grid.dx;
    Eigen::Vector3d n;
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[a] = h;
      n[a] = solid.Distance(at + e, t) - solid.Distance(at - e, t);
    }
    const double norm = n.norm();
    return norm > 0 ? Eigen::Vector3d(n / norm) : Eigen::Vector3d::Zero();
  }
  void RemoveInflow(const Solid& solid, const Eigen::Vector3d& at, double t, Eigen::Vector3d* vel) const {
    const Eigen::Vector3d n = SurfaceNormal(solid, at, t);
    if (n.isZero()) return;
    const Eigen::Vector3d wall = solid.Velocity(at, t);
    const double into = (*vel - wall).dot(n);
    if (into < 0) *vel -= into * n;
  }

  double Seed(const std::function<bool(const Eigen::Vector3d&)>& inside) {
    const int per_axis = static_cast<int>(std::lround(std::cbrt(options.particles_per_cell)));
    const int per_cell = per_axis * per_axis * per_axis;
    seeded_per_cell = per_cell;
    particle_volume = std::pow(grid.dx, 3) / per_cell;
    std::uniform_real_distribution<double> jitter(0.0, 1.0);
    int added = 0;
    grid_v_ready = false;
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
            v.push_back(source ? source->Velocity(p, time) : Eigen::Vector3d::Zero());
            affine.push_back(Eigen::Matrix3d::Zero());
            alive.push_back(1);
            in_source.push_back(source && source->InsideBoundingVolume(p, time) ? 1 : 0);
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
    const bool predict = options.pressure_predictor && accel_records >= 2;
    auto accel_at = [&](const std::vector<double>(&f)[3], const Eigen::Vector3d& q) {
      return Eigen::Vector3d(grid.Interpolate(f[0], 0, q), grid.Interpolate(f[1], 1, q),
                             grid.Interpolate(f[2], 2, q));
    };
    constexpr double kLimit = 0.25;  // the largest correction, as a share of the acceleration
    // Time from the older record to the newer (the last step's length), in this step's units.
    const double ahead = predict ? dt / accel_interval : 0.0;
    // The projection gives a particle the pressure's acceleration where it ends the step;
    // the predictor moves that to the path's middle: a turning flow's velocity turns with it.
    auto predictor = [&](std::size_t p, const Eigen::Vector3d& mid, const Eigen::Vector3d& end) {
      if (!predict) return;
      // The pressure's acceleration at the middle of the step and of the path against the
      // end's, each extrapolated in time from the last two steps' fields A1 (last) and A0,
      // h apart: A1 + (dt / 2h)(A1 - A0) at mid, A1 + (dt / h)(A1 - A0) at end. A field that
      // moves with the liquid then gives nothing (to second order), a still one its change
      // along the path. A change of more than kLimit of the acceleration itself is an
      // impact, not a turn: cut to that.
      const Eigen::Vector3d a_mid = accel_at(press_accel, mid), a_end = accel_at(press_accel, end);
      Eigen::Vector3d corr = a_mid + 0.5 * ahead * (a_mid - accel_at(prev_accel, mid)) - a_end -
                             ahead * (a_end - accel_at(prev_accel, end));
      const double bound = kLimit * a_end.norm(), size = corr.norm();
      if (size > bound) corr *= size > 0 ? bound / size : 0.0;
      v[p] += dt * corr;
    };
    std::vector<Eigen::Vector3d> centres(solids.size());
    std::vector<double> radii(solids.size());
    for (std::size_t s = 0; s < solids.size(); ++s) solids[s]->Bounds(t1, &centres[s], &radii[s]);
    const bool sub_step = options.cfl_outliers > 0;
    const double sub_length = options.cfl * grid.dx;
    tbb::parallel_for(std::size_t{0}, x.size(), [&](std::size_t p) {
      if (!alive[p]) return;
      const Eigen::Vector3d start = x[p];
      const Eigen::Vector3d mid = start + 0.5 * dt * (grid_v_ready ? grid_v[p] : grid.Velocity(start));
      Eigen::Vector3d end = start + dt * grid.Velocity(mid);
      // The path: one chord, or for a particle faster than the step follows (an outlier,
      // SimulatorOptions::cfl_outliers) sub-steps of at most cfl cells, each a midpoint step
      // through the field, or a straight line on from the last velocity where the field is
      // not valid (beyond the extrapolated band around the liquid).
      SubPath path;
      path.point[0] = start;
      path.point[1] = end;
      path.time[0] = t0;
      path.time[1] = t1;
      double travel = (end - start).norm();
      if (sub_step && travel > sub_length) {
        const int n = std::min(SubPath::kMost, static_cast<int>(std::ceil(travel / sub_length)));
        const double h = dt / n;
        Eigen::Vector3d y = start, last_v = grid_v_ready ? grid_v[p] : v[p];
        travel = 0.0;
        for (int k = 0; k < n; ++k) {
          const Eigen::Vector3d v1 = k == 0 ? last_v : grid.VelocityValid(y) ? grid.Velocity(y) : last_v;
          const Eigen::Vector3d ym = y + 0.5 * h * v1;
          last_v = path.velocity[k] = grid.VelocityValid(ym) ? grid.Velocity(ym) : v1;
          const Eigen::Vector3d next = y + h * last_v;
          travel += (next - y).norm();
          y = next;
          path.point[k + 1] = y;
          path.time[k + 1] = k + 1 == n ? t1 : t0 + (k + 1) * h;
        }
        path.chords = n;
        end = y;
      }
      // The node distances bound how near the path comes to a solid (the trilinear value is
      // within 0.87 dx of a lower bound): the fixed solids', and all of them while those are
      // for this step's start. Seen from a moving solid the particle starts where Carry puts
      // it, at most the fastest wall's travel from `start` (twice the sampled fastest, for
      // what the samples miss). `travel` is the path's length.
      const bool nodes_now = static_done && solids_time == t0;
      if (nodes_now && InterpolateNodes(grid.node_solid_phi, start) - grid.dx >
                           travel + 2 * max_wall_speed * dt + grid.dx) {
        // No path from any solid's view enters it, and the end lies outside every one.
        predictor(p, mid, end);
        x[p] = end;
        if (!domain.contains(end)) alive[p] = 0;
        return;
      }
      const bool far_from_fixed =
          static_done && InterpolateNodes(static_node_phi, start) - grid.dx > travel + grid.dx;
      // Without a hit the end lies outside every solid: outside the marched ones' (their
      // march ended there), beyond the bounding spheres of the others, or farther from the
      // fixed ones than the path is long.
      bool any_hit = false;
      for (std::size_t s = 0; s < solids.size(); ++s) {
        const Solid& solid = *solids[s];
        // The path, in the solid's frame from where its motion carries the start to the end,
        // keeps within its length and the wall's travel of the end: an end beyond the solid's
        // bounding sphere by more than that needs no march. (Against the end alone, a path
        // longer than two cells could cross a wall unseen.)
        const double reach = (end - centres[s]).norm() - radii[s];
        if (reach > travel + 2 * max_wall_speed * dt + 2 * grid.dx) continue;
        if (far_from_fixed && solid.IsStatic()) continue;
        // Where the particle's start point is carried by the solid's motion: in the solid's
        // frame the particle moves from there to `end` (through the sub-steps' points, each
        // carried from its own time).
        const Eigen::Vector3d from = solid.Carry(start, t0, t1);
        const double step = std::max(1e-6, std::min(0.25 * solid.Thinnest(), 0.25 * grid.dx));
        Eigen::Vector3d last, chord_end = end;
        bool hit = false;
        int hit_chord = 0;
        Eigen::Vector3d chord_from = from;
        for (int k = 0; k < path.chords && !hit; ++k) {
          chord_end = k + 1 == path.chords ? end : solid.Carry(path.point[k + 1], path.time[k + 1], t1);
          hit = MarchHits([&](const Eigen::Vector3d& q) { return solid.Distance(q, t1); }, chord_from,
                          chord_end, step, &last);
          hit_chord = k;
          chord_from = chord_end;
        }
        if (hit) {
          any_hit = true;
          const Eigen::Vector3d intended = end;
          // Slide: keep the part of the rest of the path along the wall, if that stays out. On
          // the inside of a concave wall the slid point lies in the wall: the particle stays
          // where it hit. Where the slid point is out but the slide's own path meets the solid
          // (a floor sliding into a wall thinner than the path, the edge of a rim), the slide
          // goes on from there along that surface, at most kSlides times: an end tested alone
          // let particles slide along a cup's floor and out through its wall.
          constexpr int kSlides = 3;
          Eigen::Vector3d at = last, rest = chord_end - last;
          end = last;
          for (int slide = 0; slide < kSlides; ++slide) {
            const Eigen::Vector3d n = SurfaceNormal(solid, at, t1);
            rest -= rest.dot(n) * n;
            const Eigen::Vector3d slid = at + rest;
            if (solid.Distance(slid, t1) < 0.0) break;
            Eigen::Vector3d reached;
            if (!MarchHits([&](const Eigen::Vector3d& q) { return solid.Distance(q, t1); }, at, slid, step,
                           &reached)) {
              end = slid;
              break;
            }
            end = at = reached;
            rest = slid - reached;
          }
          // The particle's own (FLIP) velocity could keep gathering what the wall stops;
          // restart it from the grid velocity that moved it, without its part into the wall.
          // One that barely moved is caught (in a corner, where sliding along one wall runs
          // into another): it takes the wall's velocity, or gravity alone would keep
          // speeding it up, step after step, where it stands.
          const double meant = (intended - from).norm();
          if ((end - from).norm() < 0.1 * meant) {
            v[p] = solid.Velocity(end, t1);
          } else {
            v[p] = path.chords == 1 ? grid.Velocity(mid) : path.velocity[hit_chord];
            RemoveInflow(solid, end, t1, &v[p]);
          }
          // The path ends on the chord that met the solid, where the slide ended.
          path.chords = hit_chord + 1;
          path.point[path.chords] = end;
          path.time[path.chords] = t1;
          // APIC's affine part described the field the particle left; a wall has just changed
          // its velocity, so it starts again from none (kept, it fed back through the walls'
          // faces and flung the last particles of an emptying cup out at 10 m/s).
          affine[p].setZero();
        }
      }
      // A particle still inside (it started inside, or two solids overlap): push it out.
      for (int it = 0; it < 3 && any_hit; ++it) {
        int which = -1;
        const double d = SolidDistance(end, t1, &which);
        if (d >= 0.0) break;
        end -= (d - 1e-3 * grid.dx) * SolidGradient(end, t1);
        RemoveInflow(*solids[static_cast<std::size_t>(which)], end, t1, &v[p]);
        affine[p].setZero();
      }
      predictor(p, mid, end);
      x[p] = end;
      if (!domain.contains(end)) alive[p] = 0;
    });
  }

  // Solid distance at the nodes, open fractions and solid velocities on the faces, at time t.
  // Fixed solids (the target, obstacles, the table) are done once, at the start: their node
  // distances and the faces they alone decide are kept; each step recomputes only the moving
  // solids' node distances and the faces within 2 dx of a moving solid.
  void UpdateSolids(double t) {
    if (!static_done) {
      for (const auto& s : solids) {
        (s->IsStatic() ? static_solids : moving_solids).push_back(s.get());
        all_solid_list.push_back(s.get());
      }
      const Range3 all{{0, 0, 0}, {grid.nx + 1, grid.ny + 1, grid.nz + 1}};
      static_node_phi.assign(grid.node_solid_phi.size(), kFar);
      NodeDistances(static_solids, t, all, &static_node_phi);
      moving_node_phi.assign(grid.node_solid_phi.size(), kFar);
      // The faces as the fixed solids alone make them.
      grid.node_solid_phi = static_node_phi;
      for (int a = 0; a < 3; ++a) {
        static_face_weight[a].assign(grid.FaceCount(a), 1.0);
        Range3 faces = all;
        for (int d = 0; d < 3; ++d) faces.hi[d] = grid.FaceDim(a, d);
        ComputeFaces(a, static_solids, t, faces, nullptr, &static_face_weight[a], nullptr);
        // Every face the moving solids' pass does not visit keeps these.
        grid.face_weight[a] = static_face_weight[a];
        static_closed[a].clear();
        for (std::size_t f = 0; f < static_face_weight[a].size(); ++f)
          if (static_face_weight[a][f] <= 0) static_closed[a].push_back(f);
      }
      static_done = true;
    }
    const Range3 nodes = NodeRange();
    Range3 near{{0, 0, 0}, {0, 0, 0}};
    NodeDistances(moving_solids, t, nodes, &moving_node_phi, &near);
    if (!nodes.Empty()) {
      tbb::parallel_for(nodes.lo[2], nodes.hi[2], [&](int k) {
        for (int j = nodes.lo[1]; j < nodes.hi[1]; ++j)
          for (int i = nodes.lo[0]; i < nodes.hi[0]; ++i) {
            const std::size_t n = grid.NodeIndex(i, j, k);
            grid.node_solid_phi[n] = std::min(static_node_phi[n], moving_node_phi[n]);
          }
      });
    }
    for (int a = 0; a < 3; ++a) {
      // Only faces with a corner node in a block near a moving solid can differ from the
      // fixed solids' kept faces (a face's corners: its node and the nodes one along the other
      // two axes); the rest of the box keeps those, and the faces the last pass visited but
      // this one does not get them back.
      const Range3 faces = FaceRange(a);
      Range3 visit{{0, 0, 0}, {0, 0, 0}};
      if (!near.Empty() && !faces.Empty())
        for (int d = 0; d < 3; ++d) {
          visit.lo[d] = std::max(faces.lo[d], near.lo[d] - (d == a ? 0 : 1));
          visit.hi[d] = std::min(faces.hi[d], near.hi[d]);
        }
      ForEach(moving_faces[a], [&](int i, int j, int k) {
        if (visit.Contains(i, j, k)) return;
        const std::size_t f = grid.FaceIndex(a, i, j, k);
        grid.face_weight[a][f] = static_face_weight[a][f];
        grid.face_solid[a][f] = 0.0;
      });
      moving_faces[a] = visit;
      ComputeFaces(a, all_solid_list, t, visit, &moving_node_phi, &grid.face_weight[a], &grid.face_solid[a]);
      // The closed faces of the box: those the pass found, and the fixed solids' elsewhere.
      const std::size_t fx = static_cast<std::size_t>(grid.FaceDim(a, 0)),
                        fy = static_cast<std::size_t>(grid.FaceDim(a, 1));
      for (std::size_t f : static_closed[a]) {
        const int i = static_cast<int>(f % fx), j = static_cast<int>((f / fx) % fy),
                  k = static_cast<int>(f / (fx * fy));
        if (faces.Contains(i, j, k) && !visit.Contains(i, j, k)) closed_faces[a].push_back(f);
      }
      closed_ready[a].assign(closed_faces[a].size(), 0);
      closed_wall[a].resize(closed_faces[a].size());
    }
    solids_time = t;
  }
  // True when a moving solid comes within 2 dx of a corner of face (a; i, j, k).
  bool NearMovingSolid(int a, int i, int j, int k) const {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (int db = 0; db < 2; ++db)
      for (int dc = 0; dc < 2; ++dc) {
        int m[3] = {i, j, k};
        m[b] += db;
        m[c] += dc;
        if (moving_node_phi[grid.NodeIndex(m[0], m[1], m[2])] < 2 * grid.dx) return true;
      }
    return false;
  }

  // How far from a wall friction acts (ApplyWallFriction), 0 without friction.
  double FrictionBand() const {
    return options.wall_friction > 0 ? std::max(grid.dx, options.wall_friction_band) : 0.0;
  }
  // Distance to the nearest of `list` at every node. Exact distances are needed only near the
  // surfaces. Nodes are visited in blocks of 4 x 4 x 4: when the distance at a block's centre
  // exceeds its half-diagonal by 2 dx, every node of the block lies more than 2 dx from the
  // surface on the same side, and gets that bound (the distance is 1-Lipschitz) instead of
  // an exact value. Consumers only use exact values within a cell of the surface.
  void NodeDistances(const std::vector<const Solid*>& list, double t, const Range3& nodes,
                     std::vector<double>* out, Range3* near_box = nullptr) {
    out->resize(grid.node_solid_phi.size(), kFar);
    if (near_box != nullptr) *near_box = Range3{{0, 0, 0}, {0, 0, 0}};
    if (nodes.Empty()) return;
    std::vector<Eigen::Vector3d> centres(list.size());
    std::vector<double> radii(list.size());
    for (std::size_t s = 0; s < list.size(); ++s) list[s]->Bounds(t, &centres[s], &radii[s]);
    constexpr int kB = 4;
    const double half_diagonal = std::sqrt(3.0) * 0.5 * (kB - 1) * grid.dx;
    // Exact within 2 dx of a surface, and as far as friction acts plus two cells.
    const double reach = std::max(2 * grid.dx, FrictionBand() + 2 * grid.dx);
    const int* lo = nodes.lo;
    const int bx = (nodes.hi[0] - lo[0] + kB - 1) / kB, by = (nodes.hi[1] - lo[1] + kB - 1) / kB,
              bz = (nodes.hi[2] - lo[2] + kB - 1) / kB;
    std::vector<char>& block_near = node_block_near;
    block_near.assign(static_cast<std::size_t>(bx) * by * bz, 0);
    tbb::parallel_for(0, bx * by * bz, [&](int b) {
      const int i0 = lo[0] + kB * (b % bx), j0 = lo[1] + kB * ((b / bx) % by),
                k0 = lo[2] + kB * (b / (bx * by));
      const int i1 = std::min(nodes.hi[0] - 1, i0 + kB - 1), j1 = std::min(nodes.hi[1] - 1, j0 + kB - 1),
                k1 = std::min(nodes.hi[2] - 1, k0 + kB - 1);
      const Eigen::Vector3d mid = 0.5 * (grid.NodePosition(i0, j0, k0) + grid.NodePosition(i1, j1, k1));
      // Which solids can come near this block, and the far bound for the others.
      double far = kFar;
      thread_local std::vector<char> near;
      const std::size_t ns = list.size();
      near.assign(ns, 0);
      bool any_near = false;
      for (std::size_t s = 0; s < ns; ++s) {
        const double bound = (mid - centres[s]).norm() - radii[s];
        double d = bound;
        if (bound <= half_diagonal + reach) d = list[s]->Distance(mid, t);
        near[s] = std::abs(d) <= half_diagonal + reach;
        any_near = any_near || near[s];
        if (!near[s]) far = std::min(far, d > 0 ? d - half_diagonal : d + half_diagonal);
      }
      block_near[static_cast<std::size_t>(b)] = any_near;
      for (int k = k0; k <= k1; ++k)
        for (int j = j0; j <= j1; ++j)
          for (int i = i0; i <= i1; ++i) {
            double best = far;
            if (any_near) {
              const Eigen::Vector3d p = grid.NodePosition(i, j, k);
              for (std::size_t s = 0; s < ns; ++s) {
                if (near[s]) best = std::min(best, list[s]->Distance(p, t));
              }
            }
            (*out)[grid.NodeIndex(i, j, k)] = best;
          }
    });
    if (near_box == nullptr) return;
    // The nodes of the blocks near a solid: every other node is more than `reach` from all.
    Range3 box{{nodes.hi[0], nodes.hi[1], nodes.hi[2]}, {lo[0], lo[1], lo[2]}};
    for (int b = 0; b < bx * by * bz; ++b) {
      if (!block_near[static_cast<std::size_t>(b)]) continue;
      const int i0 = lo[0] + kB * (b % bx), j0 = lo[1] + kB * ((b / bx) % by),
                k0 = lo[2] + kB * (b / (bx * by));
      const int b0[3] = {i0, j0, k0};
      for (int d = 0; d < 3; ++d) {
        box.lo[d] = std::min(box.lo[d], b0[d]);
        box.hi[d] = std::max(box.hi[d], std::min(nodes.hi[d], b0[d] + kB));
      }
    }
    if (!box.Empty()) *near_box = box;
  }

  // Open fraction (and, when `velocity` is given, the solid's velocity) of every face of
  // component a, from grid.node_solid_phi and the solids in `list`. With `moving_phi`, faces
  // whose four corners all lie 2 dx or more from every moving solid take the fixed solids'
  // kept result instead (no moving solid can reach their cell-centre segment).
  void ComputeFaces(int a, const std::vector<const Solid*>& list, double t, const Range3& faces,
                    const std::vector<double>* moving_phi, std::vector<double>* weight,
                    std::vector<double>* velocity) {
    if (faces.Empty()) {
      if (velocity != nullptr) closed_faces[a].clear();
      return;
    }
    double thinnest = grid.dx;
    for (const Solid* solid : list) thinnest = std::min(thinnest, solid->Thinnest());
    const double thin_step = 0.25 * thinnest;
    const bool edge_segments = options.edge_faces;
    std::vector<Eigen::Vector3d> centres(list.size());
    std::vector<double> radii(list.size());
    for (std::size_t s = 0; s < list.size(); ++s) list[s]->Bounds(t, &centres[s], &radii[s]);
    auto distance = [&](const Eigen::Vector3d& q, int* which) {
      double best = kFar;
      for (std::size_t s = 0; s < list.size(); ++s) {
        if ((q - centres[s]).norm() - radii[s] > best) continue;
        const double d = list[s]->Distance(q, t);
        if (d < best) {
          best = d;
          if (which != nullptr) *which = static_cast<int>(s);
        }
      }
      return best;
    };
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    // The per-step pass (the one with velocities) lists the closed faces, layer by layer.
    std::vector<std::vector<std::size_t>>& layers = closed_by_layer[a];
    if (velocity != nullptr) layers.resize(static_cast<std::size_t>(faces.hi[2] - faces.lo[2]));
    tbb::parallel_for(faces.lo[2], faces.hi[2], [&](int k) {
      std::vector<std::size_t>* closed =
          velocity != nullptr ? &layers[static_cast<std::size_t>(k - faces.lo[2])] : nullptr;
      if (closed != nullptr) closed->clear();
      // A face's corners: its node (i, j, k) and the nodes one along b, along b and c, along c.
      const std::size_t stride[3] = {
          1, static_cast<std::size_t>(grid.nx) + 1,
          (static_cast<std::size_t>(grid.nx) + 1) * (static_cast<std::size_t>(grid.ny) + 1)};
      const std::size_t off[4] = {0, stride[b], stride[b] + stride[c], stride[c]};
      for (int j = faces.lo[1]; j < faces.hi[1]; ++j)
        for (int i = faces.lo[0]; i < faces.hi[0]; ++i) {
          const std::size_t node = grid.NodeIndex(i, j, k);
          auto corner = [&](const std::vector<double>& phi, int which_corner) {
            return phi[node + off[which_corner]];
          };
          const std::size_t f = grid.FaceIndex(a, i, j, k);
          if (moving_phi != nullptr) {
            const double m0 = corner(*moving_phi, 0), m1 = corner(*moving_phi, 1),
                         m2 = corner(*moving_phi, 2), m3 = corner(*moving_phi, 3);
            if (std::min(std::min(m0, m1), std::min(m2, m3)) >= 2 * grid.dx) {
              (*weight)[f] = static_face_weight[a][f];
              if (velocity != nullptr) (*velocity)[f] = 0.0;  // fixed solids do not move
              if (closed != nullptr && (*weight)[f] <= 0) closed->push_back(f);
              continue;
            }
          }
          const std::vector<double>& phi = grid.node_solid_phi;
          const double c0 = corner(phi, 0), c1 = corner(phi, 1), c2 = corner(phi, 2), c3 = corner(phi, 3);
          double open = 1.0 - SquareInside(c0, c1, c2, c3);
          const Eigen::Vector3d centre = grid.FacePosition(a, i, j, k);
          int which = -1;  // the solid nearest the face's centre, once asked
          // Walls thinner than a cell can slip between the nodes: close a face whenever the
          // segment between the two cell centres it joins passes through a solid. Only faces
          // near a solid need the test (the distance is 1-Lipschitz): none whose corners are a
          // cell away, and no segment whose midpoint (the face's centre) is half a cell away.
          if (open > 0.0 && std::min(std::min(c0, c1), std::min(c2, c3)) < grid.dx) {
            const double d_centre = distance(centre, &which);
            if (d_centre < 0.0 && !edge_segments) {
              open = 0.0;
            } else if (d_centre < 0.5 * grid.dx) {
              Eigen::Vector3d axis = Eigen::Vector3d::Zero();
              axis[a] = 0.5 * grid.dx;
              Eigen::Vector3d last;
              auto crosses = [&](const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
                return MarchHits([&](const Eigen::Vector3d& q) { return distance(q, nullptr); }, from, to,
                                 thin_step, &last);
              };
              // A face whose centre lies in a solid is crossed there.
              if (d_centre < 0.0 || crosses(centre - axis, centre + axis)) {
                open = 0.0;
                // A wall that ends within the face (a rim's edge) does not part the cells where
                // a segment parallel to the centres' one, through a quarter of the face, passes it:
                // also where the edge lies over the face's centre (a lip's crest just above it).
                if (edge_segments && distance(centre - axis, nullptr) >= 0 &&
                    distance(centre + axis, nullptr) >= 0) {
                  // A segment that passes joins the cells only if each cell's centre reaches its
                  // end freely too: at coarse cells a segment offset from a tilted wall thinner
                  // than the offset can pass beside it, the wall still between the centres.
                  auto free_at = [&](double ob, double oc) {
                    Eigen::Vector3d o = Eigen::Vector3d::Zero();
                    o[b] = ob * grid.dx;
                    o[c] = oc * grid.dx;
                    return !crosses(centre + o - axis, centre + o + axis) &&
                           !crosses(centre - axis, centre + o - axis) &&
                           !crosses(centre + axis, centre + o + axis);
                  };
                  bool any = false;
                  for (int q = 0; q < 4 && !any; ++q)
                    any = free_at(q & 1 ? 0.25 : -0.25, q & 2 ? 0.25 : -0.25);
                  if (any) {
                    // The face is open by the share of 4 x 4 parallel segments that pass.
                    int passing = 0;
                    for (int u = 0; u < 4; ++u)
                      for (int w = 0; w < 4; ++w)
                        passing += free_at((u + 0.5) / 4 - 0.5, (w + 0.5) / 4 - 0.5);
                    open = std::min(1.0 - SquareInside(c0, c1, c2, c3), passing / 16.0);
                  }
                }
              }
            }
          }
          if (open < 1e-3) open = 0.0;
          (*weight)[f] = open;
          if (velocity == nullptr) continue;
          if (open <= 0) closed->push_back(f);
          (*velocity)[f] = 0.0;
          if (open < 1.0) {
            if (which < 0) distance(centre, &which);
            if (which >= 0) (*velocity)[f] = list[static_cast<std::size_t>(which)]->Velocity(centre, t)[a];
          }
          // The domain's walls are open: liquid leaving it is counted as spilled.
        }
    });
    if (velocity != nullptr) {
      closed_faces[a].clear();
      for (const auto& layer : layers)
        closed_faces[a].insert(closed_faces[a].end(), layer.begin(), layer.end());
    }
  }

  // Particle velocities to the faces (trilinear weights); faces no particle reaches are
  // left invalid for extrapolation. Slabs along z run in parallel, every face summing its
  // particles in index order, so the result does not depend on the thread count.
  void TransferToGrid() {
    const bool apic = options.transfer == SimulatorOptions::Transfer::kApic;
    for (int a = 0; a < 3; ++a) transfer_weight[a].resize(grid.FaceCount(a), 0.0);
    // In slabs along z, the three components together (ForSlabs: every face sums its
    // particles in index order). Faces of every component lie in the cells' z range but for
    // the top layer of z faces, which the last slab takes.
    const Range3 faces[3] = {FaceRange(0), FaceRange(1), FaceRange(2)};
    const int top = faces[2].hi[2];
    ForSlabs([&](int kb, int ke) {
      const bool last = ke == faces[0].hi[2];
      int k_lo[3], k_hi[3], dim[3][3];
      for (int a = 0; a < 3; ++a) {
        k_lo[a] = kb;
        k_hi[a] = a == 2 && last ? top : ke;
        for (int d = 0; d < 3; ++d) dim[a][d] = grid.FaceDim(a, d);
        Range3 slab = faces[a];
        slab.lo[2] = k_lo[a];
        slab.hi[2] = k_hi[a];
        ForEach(slab, [&](int i, int j, int k) {
          const std::size_t f = grid.FaceIndex(a, i, j, k);
          grid.face[a][f] = 0.0;
          transfer_weight[a][f] = 0.0;
        });
      }
      for (std::size_t p = 0; p < x.size(); ++p) {
        if (!alive[p]) continue;
        // Every stencil's faces along z lie within a cell of the particle's own.
        const int pk = particle_cell_k[p];
        if (pk + 2 < kb || pk - 1 >= k_hi[2]) continue;
        const Eigen::Vector3d base = (x[p] - grid.origin) / grid.dx - Eigen::Vector3d(0.5, 0.5, 0.5);
        for (int a = 0; a < 3; ++a) {
          std::vector<double>& sum = grid.face[a];
          std::vector<double>& weight = transfer_weight[a];
          Eigen::Vector3d g = base;
          g[a] += 0.5;
          int i0[3];
          double fr[3];
          for (int d = 0; d < 3; ++d) {
            i0[d] = static_cast<int>(std::floor(g[d]));
            fr[d] = g[d] - i0[d];
          }
          if (i0[2] + 1 < k_lo[a] || i0[2] >= k_hi[a]) continue;
          const double va = v[p][a];
          // APIC: the particle's velocity at the face, v + c (x_face - x_p); FLIP: v.
          const Eigen::Vector3d ca =
              apic ? Eigen::Vector3d(grid.dx * affine[p].row(a).transpose()) : Eigen::Vector3d::Zero();
          // The stencil's corners inside the grid across, and in this slab along z.
          const double wx[2] = {1 - fr[0], fr[0]}, wy[2] = {1 - fr[1], fr[1]}, wz[2] = {1 - fr[2], fr[2]};
          const int di_lo = std::max(0, -i0[0]), di_hi = std::min(1, dim[a][0] - 1 - i0[0]);
          const int dj_lo = std::max(0, -i0[1]), dj_hi = std::min(1, dim[a][1] - 1 - i0[1]);
          for (int dk = 0; dk < 2; ++dk) {
            const int kk = i0[2] + dk;
            if (kk < k_lo[a] || kk >= k_hi[a]) continue;
            for (int dj = dj_lo; dj <= dj_hi; ++dj) {
              const double wjk = wz[dk] * wy[dj];
              for (int di = di_lo; di <= di_hi; ++di) {
                const double w = wjk * wx[di];
                const std::size_t f = grid.FaceIndex(a, i0[0] + di, i0[1] + dj, kk);
                sum[f] += w * (va + ca.x() * (di - fr[0]) + ca.y() * (dj - fr[1]) + ca.z() * (dk - fr[2]));
                weight[f] += w;
              }
            }
          }
        }
      }
      for (int a = 0; a < 3; ++a) {
        Range3 slab = faces[a];
        slab.lo[2] = k_lo[a];
        slab.hi[2] = k_hi[a];
        std::vector<char>& valid = grid.face_valid[a];
        ForEach(slab, [&](int i, int j, int k) {
          const std::size_t f = grid.FaceIndex(a, i, j, k);
          valid[f] = transfer_weight[a][f] > 1e-9;
          grid.face[a][f] = valid[f] ? grid.face[a][f] / transfer_weight[a][f] : 0.0;
        });
      }
    });
    Extrapolate(2);
    for (int a = 0; a < 3; ++a)
      ParallelForEach(FaceRange(a), [&](int i, int j, int k) {
        const std::size_t f = grid.FaceIndex(a, i, j, k);
        grid.face_old[a][f] = grid.face[a][f];
      });
  }

  void ApplyBodyForces(double dt) {
    ParallelForEach(FaceRange(2),
                    [&](int i, int j, int k) { grid.face[2][grid.FaceIndex(2, i, j, k)] -= kGravity * dt; });
  }

  // Wall friction (SimulatorOptions::wall_friction): the quadratic wall stress
  // tau = rho c_f |u_t| u_t / 2 on the liquid's velocity along a wall, relative to the wall
  // (the normal from the node distances, exact that far: NodeDistances). It is spread over
  // the liquid within L of the wall, L the band (max(dx, wall_friction_band)) or, where less,
  // the liquid's own depth there (the wall distance plus the liquid distance at the face, at
  // least a cell): a face at distance d takes the share 2 / L (1 - d / L), whose sum over the
  // faces of a column is 1 / dx for any whole number of cells, divided by the liquid it
  // stands for (its particles' transfer weight over the count per cell, at least a quarter),
  // so a sheet thinner than a cell slows at its own rate. Spread over a band, what a flow
  // loses to the wall does not depend on dx. Backward Euler in |u_t|: the tangential speed
  // is divided by 1 + dt c_f |u_t| share / 2, which never reverses it. Every change is found
  // from the velocities as they were, then written: the result does not depend on the
  // thread count.
  void ApplyWallFriction(double dt) {
    const double cf = options.wall_friction;
    if (!(cf > 0)) return;
    const double dx = grid.dx, per_cell = static_cast<double>(options.particles_per_cell);
    const double band = FrictionBand();
    const Range3 cells = CellRange();
    if (cells.Empty()) return;
    // The fixed solids' distances without the frictionless ones (computed once).
    const std::vector<double>* rough_phi = &static_node_phi;
    if (std::any_of(static_solids.begin(), static_solids.end(),
                    [](const Solid* s) { return s->frictionless(); })) {
      if (rough_static_phi.empty()) {
        std::vector<const Solid*> rough;
        for (const Solid* s : static_solids)
          if (!s->frictionless()) rough.push_back(s);
        const Range3 all{{0, 0, 0}, {grid.nx + 1, grid.ny + 1, grid.nz + 1}};
        rough_static_phi.assign(grid.node_solid_phi.size(), kFar);
        NodeDistances(rough, time, all, &rough_static_phi);
      }
      rough_phi = &rough_static_phi;
    }
    for (int a = 0; a < 3; ++a) {
      const Range3 faces = FaceRange(a);
      const int layers = faces.hi[2] - faces.lo[2];
      if (layers <= 0) {
        friction_changes[a].clear();
        continue;
      }
      friction_changes[a].resize(static_cast<std::size_t>(layers));
      tbb::parallel_for(faces.lo[2], faces.hi[2], [&](int k) {
        std::vector<std::pair<std::size_t, double>>& out =
            friction_changes[a][static_cast<std::size_t>(k - faces.lo[2])];
        out.clear();
        for (int j = faces.lo[1]; j < faces.hi[1]; ++j)
          for (int i = faces.lo[0]; i < faces.hi[0]; ++i) {
            const std::size_t f = grid.FaceIndex(a, i, j, k);
            const double weight = transfer_weight[a][f];
            if (!grid.face_valid[a][f] || !(grid.face_weight[a][f] > 0) || !(weight > 1e-9)) continue;
            const Eigen::Vector3d p = grid.FacePosition(a, i, j, k);
            const double ds = InterpolateNodes(*rough_phi, p);
            const double dm = moving_solids.empty() ? kFar : InterpolateNodes(moving_node_phi, p);
            const bool moving = dm < ds;
            const double d = std::min(ds, dm);
            if (!(d >= 0 && d < band)) continue;
            Eigen::Vector3d normal = NodeGradient(moving ? moving_node_phi : *rough_phi, p);
            const double norm = normal.norm();
            if (!(norm > 1e-9)) continue;
            normal /= norm;
            Eigen::Vector3d wall = Eigen::Vector3d::Zero();
            if (moving) {
              const Solid* nearest = moving_solids.front();
              if (moving_solids.size() > 1) {
                double best = kFar;
                for (const Solid* s : moving_solids) {
                  const double ds_s = s->Distance(p, time);
                  if (ds_s < best) best = ds_s, nearest = s;
                }
              }
              if (nearest->frictionless()) continue;
              wall = nearest->Velocity(p, time);
            }
            Eigen::Vector3d rel = grid.Velocity(p) - wall;
            rel -= rel.dot(normal) * normal;
            const double speed = rel.norm();
            if (!(speed > 0)) continue;
            // The liquid's depth over the wall here: from the wall to the free surface.
            const int lo_cell[3] = {std::max(0, i - (a == 0)), std::max(0, j - (a == 1)),
                                    std::max(0, k - (a == 2))};
            const int hi_cell[3] = {std::min(grid.nx - 1, i), std::min(grid.ny - 1, j),
                                    std::min(grid.nz - 1, k)};
            const double phi = 0.5 * (grid.liquid_phi[grid.CellIndex(lo_cell[0], lo_cell[1], lo_cell[2])] +
                                      grid.liquid_phi[grid.CellIndex(hi_cell[0], hi_cell[1], hi_cell[2])]);
            const double spread = std::clamp(d + std::max(0.0, -phi), dx, band);
            if (!(d < spread)) continue;
            // The share of the stress at this distance: 2 / L (1 - d / L) over [0, L), whose
            // sum over the faces of a column is 1 / dx for any whole number of cells; over
            // the liquid this face stands for (its transfer weight over the count per cell).
            const double share = 2 / spread * (1 - d / spread) * std::min(4.0, per_cell / weight);
            const double k_drag = dt * cf * speed / 2 * share;
            out.emplace_back(f, -rel[a] * k_drag / (1 + k_drag));
          }
      });
    }
    // Written only now: every component's change was found from the same velocities.
    for (int a = 0; a < 3; ++a) {
      for (const auto& layer : friction_changes[a])
        for (const auto& [f, change] : layer) grid.face[a][f] += change;
    }
  }

  // Viscous stress, implicitly (backward Euler), in the stress form: viscosity_solver.h.
  int ApplyViscosity(double dt) {
    const ViscosityResult r = viscosity.Apply(grid, dt, options.viscosity / options.density,
                                              options.viscosity_implicit, 1e-6, 500, act_lo, act_hi);
    return r.iterations;
  }

  // Liquid signed distance at cell centres from the particles (each a ball of radius ~0.87 dx).
  // It is not extended into the solids: with walls about a cell thick that would join the
  // liquid to the air outside the container through the wall cells. With own_side_liquid a
  // cell without particles of its own whose nearest particle lies across a solid (the segment
  // between them marched against the solids) takes the distance to the nearest particle on its
  // own side, or is air when none is within reach: a ball reaches through a thin wall.
  void ComputeLiquidPhi() {
    const double r = 1.01 * grid.dx * std::sqrt(3.0) / 2.0;
    const double far = 3 * grid.dx;
    cell_count.resize(grid.liquid_phi.size(), 0);
    nearest_sq.resize(grid.liquid_phi.size(), 0.0);
    const bool own_side = options.own_side_liquid;
    if (own_side) {
      cell_particle.resize(grid.liquid_phi.size(), -1);
      nearest_p.resize(grid.liquid_phi.size(), -1);
      across.resize(grid.liquid_phi.size(), 0);
    }
    double thinnest_solid = grid.dx;
    for (const auto& solid : solids) thinnest_solid = std::min(thinnest_solid, solid->Thinnest());
    const Range3 cells = CellRange();
    // min over particles of (|x - c| - r) is sqrt(min |x - c|^2) - r: one root per cell, and
    // a min, so the same in any order.
    ForSlabs([&](int kb, int ke) {
      Range3 slab = cells;
      slab.lo[2] = kb;
      slab.hi[2] = ke;
      ForEach(slab, [&](int i, int j, int k) {
        const std::size_t c = grid.CellIndex(i, j, k);
        nearest_sq[c] = kFar;
        cell_count[c] = 0;
      });
      for (std::size_t p = 0; p < x.size(); ++p) {
        if (!alive[p]) continue;
        const int pk = particle_cell_k[p];
        if (pk + 2 < kb || pk - 2 >= ke) continue;
        const Eigen::Vector3d g = (x[p] - grid.origin) / grid.dx - Eigen::Vector3d(0.5, 0.5, 0.5);
        const int ci = static_cast<int>(std::floor(g.x())), cj = static_cast<int>(std::floor(g.y())),
                  ck = static_cast<int>(std::floor(g.z()));
        const int hi = static_cast<int>(std::floor(g.x() + 0.5)),
                  hj = static_cast<int>(std::floor(g.y() + 0.5)),
                  hk = static_cast<int>(std::floor(g.z() + 0.5));
        if (hi >= 0 && hj >= 0 && hk >= kb && hi < grid.nx && hj < grid.ny && hk < ke) {
          const std::size_t own = grid.CellIndex(hi, hj, hk);
          ++cell_count[own];
          if (own_side) cell_particle[own] = static_cast<int>(p);
        }
        // Squared offsets to the centres of cells c - 1 .. c + 2 along each axis, summed per
        // cell in the order (x + y) + z that |x - centre|^2 takes.
        double e[3][4];
        const int c0[3] = {ci - 1, cj - 1, ck - 1};
        for (int d = 0; d < 3; ++d)
          for (int t = 0; t < 4; ++t) {
            const double o = x[p][d] - (grid.origin[d] + grid.dx * (static_cast<double>(c0[d] + t) + 0.5));
            e[d][t] = o * o;
          }
        const int i_lo = std::max(0, ci - 1), i_hi = std::min(grid.nx - 1, ci + 2);
        for (int k = std::max(kb, ck - 1); k <= std::min(ke - 1, ck + 2); ++k)
          for (int j = std::max(0, cj - 1); j <= std::min(grid.ny - 1, cj + 2); ++j) {
            double* row = &nearest_sq[grid.CellIndex(0, j, k)];
            const double ey = e[1][j - c0[1]], ez = e[2][k - c0[2]];
            if (!own_side) {
              for (int i = i_lo; i <= i_hi; ++i) row[i] = std::min(row[i], (e[0][i - c0[0]] + ey) + ez);
              continue;
            }
            int* who = &nearest_p[grid.CellIndex(0, j, k)];
            for (int i = i_lo; i <= i_hi; ++i) {
              const double d2 = (e[0][i - c0[0]] + ey) + ez;
              if (d2 < row[i]) {
                row[i] = d2;
                who[i] = static_cast<int>(p);
              }
            }
          }
      }
      ForEach(slab, [&](int i, int j, int k) {
        const std::size_t c = grid.CellIndex(i, j, k);
        grid.liquid_phi[c] = nearest_sq[c] < kFar ? std::min(far, std::sqrt(nearest_sq[c]) - r) : far;
        if (!own_side || grid.liquid_phi[c] >= 0 || cell_count[c] > 0) return;
        // A cell with no particle of its own is liquid only on its nearest particle's side of
        // every solid: a particle's ball reaches through a wall thinner than itself.
        const std::size_t n0 = grid.NodeIndex(i, j, k), sy = static_cast<std::size_t>(grid.nx) + 1,
                          sz = sy * (static_cast<std::size_t>(grid.ny) + 1);
        double corner = kFar;
        for (std::size_t o : {std::size_t{0}, std::size_t{1}, sy, sy + 1, sz, sz + 1, sz + sy, sz + sy + 1})
          corner = std::min(corner, grid.node_solid_phi[n0 + o]);
        if (corner >= 2 * grid.dx) return;  // the centre is more than the ball's reach from all
        const Eigen::Vector3d centre = grid.CellCentre(i, j, k);
        const double d_centre = SolidDistance(centre, time);
        if (d_centre < 0) return;  // a cell centred in a solid has no open face
        Eigen::Vector3d last;
        const Eigen::Vector3d& q = x[static_cast<std::size_t>(nearest_p[c])];
        // The whole segment within the centre's free ball (MarchHits' own first test).
        if (d_centre >= (q - centre).norm()) return;
        if (MarchHits([&](const Eigen::Vector3d& y) { return SolidDistance(y, time); }, centre, q,
                      0.25 * thinnest_solid, &last)) {
          grid.liquid_phi[c] = 1e-3 * grid.dx;
          across[c] = 1;
        }
      });
    });
    if (!own_side) return;
    // The cells whose nearest particle lies across a solid take the distance to the nearest on
    // their own side, if one is within the ball's reach (a sheet over a rim lies beside the
    // liquid just inside it): the particles listed by cell, those of the 3 x 3 x 3 cells around.
    std::vector<std::size_t> marked;
    ForEach(cells, [&](int i, int j, int k) {
      const std::size_t c = grid.CellIndex(i, j, k);
      if (across[c]) marked.push_back(c);
    });
    if (marked.empty()) return;
    // The particles of the 3 x 3 x 3 cells round each marked cell, listed by cell: only those
    // cells are flagged (and unflagged after), so the cost follows the marked cells.
    const std::size_t ncell = grid.liquid_phi.size();
    const std::size_t sy = static_cast<std::size_t>(grid.nx), sz = sy * static_cast<std::size_t>(grid.ny);
    if (near_marked.size() != ncell) near_marked.assign(ncell, 0);
    near_marked_list.clear();
    for (std::size_t c : marked) {
      const int i = static_cast<int>(c % sy),
                j = static_cast<int>((c / sy) % static_cast<std::size_t>(grid.ny)),
                k = static_cast<int>(c / sz);
      for (int e = std::max(0, k - 1); e <= std::min(grid.nz - 1, k + 1); ++e)
        for (int b = std::max(0, j - 1); b <= std::min(grid.ny - 1, j + 1); ++b)
          for (int a = std::max(0, i - 1); a <= std::min(grid.nx - 1, i + 1); ++a) {
            const std::size_t n = grid.CellIndex(a, b, e);
            if (!near_marked[n]) {
              near_marked[n] = 1;
              near_marked_list.push_back(n);
            }
          }
    }
    near_members.clear();
    for (std::size_t p = 0; p < x.size(); ++p) {
      if (!alive[p]) continue;
      const Eigen::Vector3d g = (x[p] - grid.origin) / grid.dx;
      const int ci = static_cast<int>(std::floor(g.x())), cj = static_cast<int>(std::floor(g.y())),
                ck = static_cast<int>(std::floor(g.z()));
      if (ci < 0 || cj < 0 || ck < 0 || ci >= grid.nx || cj >= grid.ny || ck >= grid.nz) continue;
      const std::size_t own = grid.CellIndex(ci, cj, ck);
      if (near_marked[own]) near_members.push_back({own, static_cast<int>(p)});
    }
    for (std::size_t n : near_marked_list) near_marked[n] = 0;
    std::sort(near_members.begin(), near_members.end());
    tbb::parallel_for(std::size_t{0}, marked.size(), [&](std::size_t m) {
      const std::size_t c = marked[m];
      across[c] = 0;
      const int i = static_cast<int>(c % sy),
                j = static_cast<int>((c / sy) % static_cast<std::size_t>(grid.ny)),
                k = static_cast<int>(c / sz);
      const Eigen::Vector3d centre = grid.CellCentre(i, j, k);
      std::vector<std::pair<double, int>> near;
      for (int dk = -1; dk <= 1; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int a = i + di, b = j + dj, e = k + dk;
            if (a < 0 || b < 0 || e < 0 || a >= grid.nx || b >= grid.ny || e >= grid.nz) continue;
            const std::size_t n = grid.CellIndex(a, b, e);
            auto t = std::lower_bound(near_members.begin(), near_members.end(), std::make_pair(n, -1));
            for (; t != near_members.end() && t->first == n; ++t) {
              const int p = t->second;
              if (p == nearest_p[c]) continue;  // across a solid, as found above
              const double d2 = (x[static_cast<std::size_t>(p)] - centre).squaredNorm();
              if (d2 < r * r) near.push_back({d2, p});
            }
          }
      std::sort(near.begin(), near.end());
      Eigen::Vector3d last;
      for (const auto& [d2, p] : near) {
        if (MarchHits([&](const Eigen::Vector3d& y) { return SolidDistance(y, time); }, centre,
                      x[static_cast<std::size_t>(p)], 0.25 * thinnest_solid, &last))
          continue;
        grid.liquid_phi[c] = std::sqrt(d2) - r;
        break;
      }
    });
  }

  // How densely the particles fill the liquid's interior, relative to the seeding density: the
  // mean particle count of the interior cells (the cell and its six neighbours hold particles,
  // and its six faces are fully open) over the count seeded per cell. A mean, so the random
  // counts of single cells average out; 1 at the start; above 1 the particles have crowded
  // together and the liquid they stand for takes up less room (1 / ratio of its volume).
  // NaN when the mean is not known to within kDensityRatioError (its standard error, from the
  // spread of the counts) or fewer than kDensityRatioMinCells cells are interior.
  double DensityRatio() const {
    struct Sums {
      long long sum = 0, sum_sq = 0, cells = 0;
    };
    const int k_lo = std::max(1, act_lo[2]), k_hi = std::min(grid.nz - 1, act_hi[2]);
    // Integer sums: the same for any split.
    const Sums total = tbb::parallel_reduce(
        tbb::blocked_range<int>(k_lo, std::max(k_lo, k_hi)), Sums{},
        [&](const tbb::blocked_range<int>& layers, Sums part) {
          for (int k = layers.begin(); k != layers.end(); ++k)
            for (int j = std::max(1, act_lo[1]); j < std::min(grid.ny - 1, act_hi[1]); ++j)
              for (int i = std::max(1, act_lo[0]); i < std::min(grid.nx - 1, act_hi[0]); ++i) {
                const std::size_t c = grid.CellIndex(i, j, k);
                if (cell_count[c] == 0) continue;
                if (cell_count[c - 1] == 0 || cell_count[c + 1] == 0) continue;
                const std::size_t sy = static_cast<std::size_t>(grid.nx),
                                  sz = sy * static_cast<std::size_t>(grid.ny);
                if (cell_count[c - sy] == 0 || cell_count[c + sy] == 0 || cell_count[c - sz] == 0 ||
                    cell_count[c + sz] == 0)
                  continue;
                if (grid.face_weight[0][grid.FaceIndex(0, i, j, k)] < 1 ||
                    grid.face_weight[0][grid.FaceIndex(0, i + 1, j, k)] < 1 ||
                    grid.face_weight[1][grid.FaceIndex(1, i, j, k)] < 1 ||
                    grid.face_weight[1][grid.FaceIndex(1, i, j + 1, k)] < 1 ||
                    grid.face_weight[2][grid.FaceIndex(2, i, j, k)] < 1 ||
                    grid.face_weight[2][grid.FaceIndex(2, i, j, k + 1)] < 1)
                  continue;
                part.sum += cell_count[c];
                part.sum_sq += static_cast<long long>(cell_count[c]) * cell_count[c];
                ++part.cells;
              }
          return part;
        },
        [](Sums a, const Sums& b) {
          a.sum += b.sum;
          a.sum_sq += b.sum_sq;
          a.cells += b.cells;
          return a;
        });
    const long long sum = total.sum, sum_sq = total.sum_sq, cells = total.cells;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (cells < kDensityRatioMinCells) return nan;
    const double n = static_cast<double>(cells), mean = static_cast<double>(sum) / n;
    const double variance = std::max(0.0, (static_cast<double>(sum_sq) - n * mean * mean) / (n - 1));
    if (std::sqrt(variance / n) / mean > kDensityRatioError) return nan;
    return mean / seeded_per_cell;
  }

  struct ProjectStats {
    int iterations = 0, solves = 0, released = 0;
  };
  // Pressure projection: the divergence of (w u + (1 - w) u_solid) vanishes in every liquid
  // cell; air cells are at zero pressure through the ghost-fluid boundary. With separating
  // walls, a liquid cell touching a wall whose pressure comes out negative is released: held
  // at zero pressure (no equation; its neighbours see it as the free surface, at its centre)
  // and the system solved again: Chandrasekaran's method (1970) for the complementarity
  // problem of a Stieltjes matrix, whose released set only grows. A released cell's free
  // surface sits at its centre, which moves its neighbours' coefficients a little between
  // solves, so the last solve is near that problem's solution rather than exactly it.
  // Pressure is what holds a liquid to a wall here (there is no surface tension), so a film
  // over a lip or under a wall now falls away as it should.
  // with_correction: the density correction follows this projection (CorrectDensity); where
  // the system is solved once (no separating walls), its solve runs beside the pressure's.
  PcgResult Project(double dt, int* liquid_cells, ProjectStats* stats, bool with_correction = false) {
    const double dx = grid.dx;
    const double scale = dt / (options.density * dx * dx);
    for (std::size_t c : released_list) released_mark[c] = 0;
    released_list.clear();
    released_mark.resize(grid.liquid_phi.size(), 0);
    // Liquid cells in lexicographic order (the order MIC(0) assumes); the unknowns are those
    // with at least one open face.
    std::vector<int>& row = project_row;
    row.resize(grid.liquid_phi.size(), -1);
    std::vector<std::size_t>& wet = project_wet;
    wet.clear();
    const Range3 cells = CellRange();
    wet_by_layer.resize(static_cast<std::size_t>(std::max(0, cells.hi[2] - cells.lo[2])));
    for (auto& layer : wet_by_layer) layer.clear();
    ParallelForEach(cells, [&](int i, int j, int k) {
      const std::size_t c = grid.CellIndex(i, j, k);
      row[c] = -1;
      if (grid.liquid_phi[c] < 0) wet_by_layer[static_cast<std::size_t>(k - cells.lo[2])].push_back(c);
    });
    if (!cells.Empty())
      for (const auto& layer : wet_by_layer) wet.insert(wet.end(), layer.begin(), layer.end());
    const std::size_t sy = static_cast<std::size_t>(grid.nx), sz = sy * static_cast<std::size_t>(grid.ny);
    auto cell_ijk = [&](std::size_t c, int* i, int* j, int* k) {
      *i = static_cast<int>(c % sy);
      *j = static_cast<int>((c / sy) % static_cast<std::size_t>(grid.ny));
      *k = static_cast<int>(c / sz);
    };
    auto open = [&](int a, int i, int j, int k) { return grid.face_weight[a][grid.FaceIndex(a, i, j, k)]; };
    // What each wet cell (by its index in `wet`) is to the solve.
    enum : char { kInterior, kByWall, kReleased, kClosed };
    std::vector<char>& state = project_state;
    state.resize(wet.size());
    tbb::parallel_for(std::size_t{0}, wet.size(), [&](std::size_t q) {
      int i, j, k;
      cell_ijk(wet[q], &i, &j, &k);
      const double faces[6] = {open(0, i, j, k), open(0, i + 1, j, k), open(1, i, j, k),
                               open(1, i, j + 1, k), open(2, i, j, k), open(2, i, j, k + 1)};
      double total = 0.0, least = 1.0;
      for (double f : faces) {
        total += f;
        least = std::min(least, f);
      }
      state[q] = total <= 0 ? kClosed : least < 1.0 ? kByWall : kInterior;
    });
    std::vector<std::size_t>& unknown = project_unknown;
    // Which `wet` entry each unknown is.
    std::vector<std::size_t>& unknown_wet = project_unknown_wet;
    PoissonSystem sys;
    PcgResult result;
    std::vector<double>& pressure = project_solution;
    const int passes = options.separating_walls ? options.max_separation_passes : 1;
    for (int pass = 0; pass < passes; ++pass) {
      unknown.clear();
      unknown_wet.clear();
      for (std::size_t q = 0; q < wet.size(); ++q) {
        const std::size_t c = wet[q];
        row[c] = -1;
        if (state[q] == kReleased || state[q] == kClosed) continue;
        row[c] = static_cast<int>(unknown.size());
        unknown.push_back(c);
        unknown_wet.push_back(q);
      }
      const std::size_t n = unknown.size();
      sys.Reset(n, 0.0);
      *liquid_cells = static_cast<int>(n);
      tbb::parallel_for(std::size_t{0}, n, [&](std::size_t r) {
        const std::size_t c = unknown[r];
        int i, j, k;
        cell_ijk(c, &i, &j, &k);
        const double phi_c = grid.liquid_phi[c];
        double diag = 0.0, rhs = 0.0;
        for (int d = 0; d < 6; ++d) {
          const int a = d / 2, side = d % 2;  // side 0: the lower face, 1: the upper face
          int f[3] = {i, j, k};
          if (side == 1) f[a] += 1;
          const std::size_t fi = grid.FaceIndex(a, f[0], f[1], f[2]);
          const double w = grid.face_weight[a][fi];
          const double flux = w * grid.face[a][fi] + (1 - w) * grid.face_solid[a][fi];
          rhs += (side == 1 ? -1.0 : 1.0) * flux / dx;
          if (w <= 0) continue;
          int nb[3] = {i, j, k};
          nb[a] += side == 1 ? 1 : -1;
          const bool inside =
              nb[0] >= 0 && nb[1] >= 0 && nb[2] >= 0 && nb[0] < grid.nx && nb[1] < grid.ny && nb[2] < grid.nz;
          const std::size_t cn = inside ? grid.CellIndex(nb[0], nb[1], nb[2]) : 0;
          const double phi_n = inside ? grid.liquid_phi[cn] : 3 * dx;
          const int rn = inside ? row[cn] : -1;
          if (phi_n < 0 && rn >= 0) {
            diag += w * scale;
            sys.off[r][static_cast<std::size_t>(d)] = -w * scale;
            sys.nbr[r][static_cast<std::size_t>(d)] = rn;
          } else {
            // Air, or liquid held at zero pressure (released, or with every face closed):
            // the free surface, at the crossing of the liquid distance (at the neighbour's
            // centre when both are liquid).
            const double theta = std::max(0.01, FractionInside(phi_c, phi_n));
            diag += w * scale / theta;
          }
        }
        sys.diag[r] = diag;
        sys.rhs[r] = rhs;
      });
      // One preconditioner per system, kept with it: the density correction solves the last
      // system again for its own right-hand side (CorrectDensity).
      MicPreconditioner& pre = project_preconditioner;
      BuildMicPreconditioner(sys, &pre);
      if (passes == 1 && with_correction && options.density_correction > 0 && n > 0) {
        // The correction's right-hand side reads only the cell counts and the liquid cells:
        // both solves at once (each serial, the same arithmetic as one after the other).
        tbb::parallel_invoke(
            [&] {
              result =
                  SolvePcg(sys, sys.rhs, pre, options.pcg_tolerance, options.pcg_max_iterations, &pressure);
            },
            [&] {
              SolveCorrection(sys, pre);
              correction_ready = true;
            });
      } else {
        result = SolvePcg(sys, sys.rhs, pre, options.pcg_tolerance, options.pcg_max_iterations, &pressure);
      }
      if (stats != nullptr) {
        stats->iterations += result.iterations;
        ++stats->solves;
      }
      if (pass + 1 == passes) break;
      int released = 0;
      for (std::size_t r = 0; r < n; ++r) {
        const std::size_t q = unknown_wet[r];
        if (state[q] == kByWall && pressure[r] < 0) {
          state[q] = kReleased;
          // Air from here on (the free surface at its centre): the next solve's ghost-fluid
          // ratios and SubtractGradient's must be the same, or the gradient it applies is
          // not the one solved for (up to 1 / 0.01 times it by a cell whose centre is
          // nearly at the surface) and it kicks the liquid.
          grid.liquid_phi[unknown[r]] = 1e-3 * dx;
          released_list.push_back(unknown[r]);
          released_mark[unknown[r]] = 1;
          ++released;
        }
      }
      if (released == 0) break;
    }
    // Released cells are air for the rest of the step (the free surface at their centres, as
    // the last system had it): the pressure gradient reaches their faces only from liquid
    // beside them, the extrapolation gives the others the velocity of the liquid around
    // them, and the density correction treats the liquid beside them as surface.
    if (stats != nullptr) stats->released += static_cast<int>(released_list.size());
    if (!released_list.empty()) {
      std::size_t kept = 0;
      for (std::size_t q = 0; q < wet.size(); ++q)
        if (state[q] != kReleased) wet[kept++] = wet[q];
      wet.resize(kept);
    }
    for (int a = 0; a < 3; ++a)
      ParallelForEach(FaceRange(a),
                      [&](int i, int j, int k) { grid.face_valid[a][grid.FaceIndex(a, i, j, k)] = 0; });
    project_factor = scale * dx;
    SubtractGradient(pressure, project_factor, grid.face, true);
    project_sys = std::move(sys);
    return result;
  }

  // Pressure predictor: the last record becomes the one before, and the projection of a step
  // dt long records afresh (SubtractGradient lists the faces and their accelerations).
  void BeginAccelRecord(double dt) {
    for (int a = 0; a < 3; ++a) {
      press_accel[a].resize(grid.FaceCount(a), 0.0);
      prev_accel[a].resize(grid.FaceCount(a), 0.0);
      for (std::size_t f : prev_faces[a]) prev_accel[a][f] = 0.0;
      for (std::size_t f : accel_faces[a]) prev_accel[a][f] = press_accel[a][f];
      prev_faces[a].swap(accel_faces[a]);
      for (std::size_t f : prev_faces[a]) press_accel[a][f] = 0.0;
      accel_faces[a].clear();
    }
    ++accel_records;
    accel_interval = dt;
    record_dt = dt;
    record_accel = true;
  }

  // Pressure predictor: the acceleration recorded between liquid cells carried `layers` faces
  // outwards (the mean of the recorded neighbours), so that it does not drop to zero at the
  // liquid's surface and walls (a particle crossing that band would be kicked).
  void ExtendAccel(int layers) {
    for (int a = 0; a < 3; ++a) {
      std::vector<char>& mark = accel_mark[a];
      mark.assign(grid.FaceCount(a), 0);
      for (std::size_t f : accel_faces[a]) mark[f] = 1;
      ExtrapolateField(a, layers, FaceRange(a), &press_accel[a], &mark, accel_faces[a], &accel_faces[a]);
    }
  }

  // field -= factor * (ghost-fluid gradient of q) on every open face next to liquid, q given
  // on Project's unknowns (zero in air, outside the grid and in closed cells). Each liquid cell
  // takes its lower faces, and its upper faces where the cell above is not liquid, so every
  // such face is visited once.
  void SubtractGradient(const std::vector<double>& q, double factor, std::vector<double> (&field)[3],
                        bool mark_valid) {
    const double dx = grid.dx;
    const std::vector<int>& row = project_row;
    const std::size_t sy = static_cast<std::size_t>(grid.nx), sz = sy * static_cast<std::size_t>(grid.ny);
    const bool record = record_accel && mark_valid;
    auto phi_at = [&](int i, int j, int k, std::size_t* c) {
      if (i < 0 || j < 0 || k < 0 || i >= grid.nx || j >= grid.ny || k >= grid.nz) return 3 * dx;
      *c = grid.CellIndex(i, j, k);
      return grid.liquid_phi[*c];
    };
    auto q_at = [&](int i, int j, int k) {
      std::size_t c = 0;
      if (phi_at(i, j, k, &c) >= 0) return 0.0;
      const int r = row[c];
      return r >= 0 ? q[static_cast<std::size_t>(r)] : 0.0;
    };
    // The face of component a at (i, j, k), between the cell one below along a and this cell.
    auto update = [&](int a, int i, int j, int k) {
      const std::size_t fi = grid.FaceIndex(a, i, j, k);
      if (grid.face_weight[a][fi] <= 0) return;
      int lo[3] = {i, j, k};
      lo[a] -= 1;
      std::size_t unused = 0;
      const double phi_lo = phi_at(lo[0], lo[1], lo[2], &unused);
      const double phi_hi = phi_at(i, j, k, &unused);
      double theta = 1.0;
      if (phi_lo >= 0 || phi_hi >= 0) theta = std::max(0.01, FractionInside(phi_lo, phi_hi));
      const double change = -factor * (q_at(i, j, k) - q_at(lo[0], lo[1], lo[2])) / theta;
      field[a][fi] += change;
      if (mark_valid) grid.face_valid[a][fi] = 1;
      if (record && theta == 1.0 && grid.face_weight[a][fi] >= 1.0) {
        accel_faces[a].push_back(fi);
        press_accel[a][fi] = change / record_dt;
      }
    };
    auto visit = [&](std::size_t c) {
      const int i = static_cast<int>(c % sy),
                j = static_cast<int>((c / sy) % static_cast<std::size_t>(grid.ny)),
                k = static_cast<int>(c / sz);
      for (int a = 0; a < 3; ++a) {
        update(a, i, j, k);
        int up[3] = {i, j, k};
        up[a] += 1;
        std::size_t unused = 0;
        if (phi_at(up[0], up[1], up[2], &unused) >= 0) update(a, up[0], up[1], up[2]);
      }
    };
    if (record) {
      // The recorded faces are listed in the cells' order.
      for (std::size_t c : project_wet) visit(c);
    } else {
      // Every face is one cell's alone: the cells in parallel.
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, project_wet.size(), 1024),
                        [&](const tbb::blocked_range<std::size_t>& range) {
                          for (std::size_t w = range.begin(); w != range.end(); ++w) visit(project_wet[w]);
                        });
    }
  }

  // The share of cell (i, j, k) (index c) that its liquid can fill: of 4 x 4 x 4 sub-cells,
  // those whose centres lie outside every solid (the exact distance) and that join the sub-cell
  // of one of its particles through faces of such sub-cells, so that the far side of a wall
  // thinner than the cell does not count. All that lie outside when it has no particle there.
  // `corner`: the node distances at its corners, for the estimate where more solids reach it.
  double LiquidSideShare(int i, int j, int k, std::size_t c, const double (&corner)[8]) const {
    const double half_diagonal = 0.5 * std::sqrt(3.0) * grid.dx;
    const Eigen::Vector3d lo = grid.origin + grid.dx * Eigen::Vector3d(i, j, k);
    const Eigen::Vector3d centre = lo + Eigen::Vector3d::Constant(0.5 * grid.dx);
    // Only the solids that reach into the cell can close a sub-cell.
    constexpr int kMostReaching = 4;
    const Solid* reaching[kMostReaching];
    int n_reaching = 0;
    for (const auto& solid : solids) {
      const double d = solid->Distance(centre, time);
      if (d <= -half_diagonal) return 0.0;
      if (d >= half_diagonal) continue;
      if (n_reaching == kMostReaching) return CubeOutside(corner);
      reaching[n_reaching++] = solid.get();
    }
    if (n_reaching == 0) return 1.0;
    constexpr int kN = 4, kAll = kN * kN * kN;
    char open[kAll];
    int open_count = 0;
    // By octants: one whose centre lies farther than its half-diagonal from every reaching
    // solid is all open (or all closed inside one), else its 8 sub-cells are tested.
    for (int oct = 0; oct < 8; ++oct) {
      const int o[3] = {2 * (oct & 1), 2 * ((oct >> 1) & 1), 2 * ((oct >> 2) & 1)};
      const Eigen::Vector3d oc =
          lo + grid.dx * Eigen::Vector3d((o[0] + 1.0) / kN, (o[1] + 1.0) / kN, (o[2] + 1.0) / kN);
      double nearest = kFar;
      for (int r = 0; r < n_reaching; ++r) nearest = std::min(nearest, reaching[r]->Distance(oc, time));
      const int whole = nearest >= 0.5 * half_diagonal ? 1 : nearest <= -0.5 * half_diagonal ? 0 : -1;
      for (int t = 0; t < 8; ++t) {
        const int a = o[0] + (t & 1), b = o[1] + ((t >> 1) & 1), e = o[2] + ((t >> 2) & 1);
        const int sub = a + kN * (b + kN * e);
        bool outside = whole == 1;
        if (whole < 0) {
          const Eigen::Vector3d q =
              lo + grid.dx * Eigen::Vector3d((a + 0.5) / kN, (b + 0.5) / kN, (e + 0.5) / kN);
          outside = true;
          for (int r = 0; r < n_reaching && outside; ++r) outside = reaching[r]->Distance(q, time) >= 0.0;
        }
        open[sub] = outside;
        open_count += outside;
      }
    }
    const int p = cell_particle[c];
    if (cell_count[c] == 0 || p < 0) return static_cast<double>(open_count) / kAll;
    int seed_at[3];
    for (int d = 0; d < 3; ++d)
      seed_at[d] =
          std::clamp(static_cast<int>(std::floor((x[static_cast<std::size_t>(p)][d] - lo[d]) / grid.dx * kN)),
                     0, kN - 1);
    const int seed = seed_at[0] + kN * (seed_at[1] + kN * seed_at[2]);
    if (!open[seed]) return static_cast<double>(open_count) / kAll;
    char seen[kAll] = {};
    int stack[kAll], top = 0, reached = 0;
    stack[top++] = seed;
    seen[seed] = 1;
    while (top > 0) {
      const int s = stack[--top];
      ++reached;
      const int at[3] = {s % kN, (s / kN) % kN, s / (kN * kN)};
      for (int d = 0; d < 3; ++d)
        for (int side = -1; side <= 1; side += 2) {
          int n[3] = {at[0], at[1], at[2]};
          n[d] += side;
          if (n[d] < 0 || n[d] >= kN) continue;
          const int m = n[0] + kN * (n[1] + kN * n[2]);
          if (!open[m] || seen[m]) continue;
          seen[m] = 1;
          stack[top++] = m;
        }
    }
    return static_cast<double>(reached) / kAll;
  }

  // The density correction's right-hand side on Project's n unknowns: k (rho - 1) per liquid
  // cell, rho its particle count over the count it holds at the seeded density (CorrectDensity).
  void CorrectionRhs(std::size_t n, std::vector<double>* rhs_out) {
    const double k = options.density_correction;
    const bool own_side = options.own_side_liquid;
    std::vector<double>& rhs = *rhs_out;
    rhs.assign(n, 0.0);
    const std::size_t sy = static_cast<std::size_t>(grid.nx), sz = sy * static_cast<std::size_t>(grid.ny);
    // Each row's right-hand side is its own: the rows in parallel.
    tbb::parallel_for(std::size_t{0}, project_wet.size(), [&](std::size_t w) {
      const std::size_t c = project_wet[w];
      const int row = project_row[c];
      if (row < 0) return;
      const int i = static_cast<int>(c % sy),
                j = static_cast<int>((c / sy) % static_cast<std::size_t>(grid.ny)),
                kk = static_cast<int>(c / sz);
      // The count this cell would hold at the seeded density: in a cell a wall cuts, only
      // its share outside the solids (at least a quarter, so that a sliver's few particles
      // do not read as a crowd).
      double expected = seeded_per_cell;
      if (options.cut_cell_density) {
        double corner[8];
        for (int q = 0; q < 8; ++q)
          corner[q] =
              grid.node_solid_phi[grid.NodeIndex(i + (q & 1), j + ((q >> 1) & 1), kk + ((q >> 2) & 1))];
        const double nearest = *std::min_element(corner, corner + 8);
        // An empty cell reads 0 whatever its share.
        expected *= std::max(0.25, own_side && nearest < 2 * grid.dx && cell_count[c] > 0
                                       ? LiquidSideShare(i, j, kk, c, corner)
                                       : CubeOutside(corner));
      }
      const double rho = static_cast<double>(cell_count[c]) / expected;
      bool surface = i == 0 || j == 0 || kk == 0 || i + 1 == grid.nx || j + 1 == grid.ny || kk + 1 == grid.nz;
      if (!surface && own_side) {
        // Air beyond a closed face (the far side of a wall) is not a free surface.
        const int at[3] = {i, j, kk};
        const std::size_t stride[3] = {1, sy, sz};
        for (int a = 0; a < 3 && !surface; ++a)
          for (int side = 0; side < 2 && !surface; ++side) {
            const std::size_t beside = side ? c + stride[a] : c - stride[a];
            if (grid.liquid_phi[beside] < 0) continue;
            int f[3] = {at[0], at[1], at[2]};
            if (side) f[a] += 1;
            surface = grid.face_weight[a][grid.FaceIndex(a, f[0], f[1], f[2])] > 0;
          }
      } else if (!surface) {
        surface = grid.liquid_phi[c - 1] >= 0 || grid.liquid_phi[c + 1] >= 0 ||
                  grid.liquid_phi[c - sy] >= 0 || grid.liquid_phi[c + sy] >= 0 ||
                  grid.liquid_phi[c - sz] >= 0 || grid.liquid_phi[c + sz] >= 0;
      }
      const double excess = std::min(0.5, rho - 1.0);
      rhs[static_cast<std::size_t>(row)] = k * (surface ? std::max(0.0, excess) : std::max(-0.5, excess));
    });
  }

  // The density correction's solve on Project's system `sys` and its preconditioner `pre`.
  void SolveCorrection(const PoissonSystem& sys, const MicPreconditioner& pre) {
    CorrectionRhs(static_cast<std::size_t>(sys.size()), &correction_rhs);
    correction_result = SolvePcg(sys, correction_rhs, pre, kCorrectionTolerance, kCorrectionMaxIterations,
                                 &correction_solution);
  }

  // FLIP particles drift together where the interpolated velocity is not exactly divergence-
  // free, so the liquid they stand for would slowly shrink. Moves them apart (positions only,
  // velocities untouched): a displacement d = -grad q with div d = k (rho - 1) in each liquid
  // cell of density rho (particles over the count the cell holds at the seeded density: in a
  // cell a wall cuts, its open share of it; SimulatorOptions::cut_cell_density), through the
  // pressure's own system (the same walls and free surface). Cells at the surface are only
  // spread, never pulled in. Returns the CG iterations.
  int CorrectDensity() {
    const double k = options.density_correction;
    if (!(k > 0) || project_sys.size() == 0) {
      correction_ready = false;
      return 0;
    }
    if (!correction_ready) SolveCorrection(project_sys, project_preconditioner);
    correction_ready = false;
    const PcgResult result = correction_result;
    for (int a = 0; a < 3; ++a) {
      correction[a].resize(grid.FaceCount(a), 0.0);
      ParallelForEach(FaceRange(a),
                      [&](int i, int j, int kk) { correction[a][grid.FaceIndex(a, i, j, kk)] = 0.0; });
    }
    SubtractGradient(correction_solution, project_factor, correction, false);
    const double limit = 0.5 * grid.dx;
    tbb::parallel_for(std::size_t{0}, x.size(), [&](std::size_t p) {
      if (!alive[p]) return;
      Eigen::Vector3d d(grid.Interpolate(correction[0], 0, x[p]), grid.Interpolate(correction[1], 1, x[p]),
                        grid.Interpolate(correction[2], 2, x[p]));
      const double n = d.norm();
      if (n == 0.0) return;
      if (n > limit) d *= limit / n;
      const Eigen::Vector3d moved = x[p] + d;
      if (domain.contains(moved) && !InsideASolid(moved, time, 0.0)) x[p] = moved;
    });
    return result.iterations;
  }

  // One face field of component a carried outwards by `layers` faces from the valid faces
  // `frontier`, within `box`: each layer visits only the invalid neighbours of the faces the
  // layer before made valid, computes all their values (the mean of their valid neighbours)
  // from the valid set as it was, then writes them, so the order of visits does not matter.
  // The faces it makes valid are appended to `added` when given.
  void ExtrapolateField(int a, int layers, const Range3& box, std::vector<double>* field,
                        std::vector<char>* valid_in, std::vector<std::size_t> frontier,
                        std::vector<std::size_t>* added) {
    const int nx = grid.FaceDim(a, 0), ny = grid.FaceDim(a, 1);
    std::vector<double>& face = *field;
    std::vector<char>& valid = *valid_in;
    std::vector<int>& stamp = extrapolate_stamp[a];
    stamp.resize(face.size(), 0);
    std::vector<std::size_t> candidates;
    std::vector<double> values;
    const std::size_t sx = 1, sy = static_cast<std::size_t>(nx), sz = static_cast<std::size_t>(nx) * ny;
    auto neighbours = [&](std::size_t f, auto&& visit) {
      const int i = static_cast<int>(f % sy), j = static_cast<int>((f / sy) % ny),
                k = static_cast<int>(f / sz);
      if (i > box.lo[0]) visit(f - sx);
      if (i + 1 < box.hi[0]) visit(f + sx);
      if (j > box.lo[1]) visit(f - sy);
      if (j + 1 < box.hi[1]) visit(f + sy);
      if (k > box.lo[2]) visit(f - sz);
      if (k + 1 < box.hi[2]) visit(f + sz);
    };
    for (int layer = 0; layer < layers; ++layer) {
      ++stamp_generation[a];
      const int gen = stamp_generation[a];
      candidates.clear();
      for (std::size_t f : frontier) {
        neighbours(f, [&](std::size_t g) {
          if (!valid[g] && stamp[g] != gen) {
            stamp[g] = gen;
            candidates.push_back(g);
          }
        });
      }
      values.resize(candidates.size());
      // Each value reads only the valid set as it was: in parallel, then written.
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, candidates.size(), 512),
                        [&](const tbb::blocked_range<std::size_t>& range) {
                          for (std::size_t c = range.begin(); c != range.end(); ++c) {
                            double sum = 0;
                            int count = 0;
                            neighbours(candidates[c], [&](std::size_t g) {
                              if (valid[g]) {
                                sum += face[g];
                                ++count;
                              }
                            });
                            values[c] = sum / count;
                          }
                        });
      for (std::size_t c = 0; c < candidates.size(); ++c) {
        face[candidates[c]] = values[c];
        valid[candidates[c]] = 1;
      }
      if (added != nullptr) added->insert(added->end(), candidates.begin(), candidates.end());
      frontier.swap(candidates);
    }
  }

  // Carries valid face velocities outwards by `layers` faces within the active box (which
  // ends more than `layers` faces from any particle; ExtrapolateField), then gives closed
  // faces the solid's velocity.
  void Extrapolate(int layers, bool constrain = true) {
    tbb::parallel_for(0, 3, [&](int a) {
      std::vector<char>& valid = grid.face_valid[a];
      const Range3 box = FaceRange(a);
      // The valid faces in index order, gathered by z layer in parallel.
      std::vector<std::vector<std::size_t>>& layer = extrapolate_layers[a];
      layer.resize(static_cast<std::size_t>(std::max(0, box.hi[2] - box.lo[2])));
      std::vector<std::size_t> frontier;
      if (!box.Empty()) {
        tbb::parallel_for(box.lo[2], box.hi[2], [&](int k) {
          std::vector<std::size_t>& mine = layer[static_cast<std::size_t>(k - box.lo[2])];
          mine.clear();
          for (int j = box.lo[1]; j < box.hi[1]; ++j)
            for (int i = box.lo[0]; i < box.hi[0]; ++i) {
              const std::size_t f = grid.FaceIndex(a, i, j, k);
              if (valid[f]) mine.push_back(f);
            }
        });
        std::size_t total = 0;
        for (const auto& l : layer) total += l.size();
        frontier.reserve(total);
        for (const auto& l : layer) frontier.insert(frontier.end(), l.begin(), l.end());
      }
      ExtrapolateField(a, layers, box, &grid.face[a], &valid, std::move(frontier), nullptr);
    });
    if (constrain) ConstrainClosedFaces();
  }

  // Which of the two cells face (i, j, k) of component a joins is liquid, when only one is:
  // 0 the one below it along a, 1 the one above; -1 when both or neither are.
  int LiquidSide(int a, int i, int j, int k) const {
    const int n[3] = {grid.nx, grid.ny, grid.nz};
    int cell[3] = {i, j, k};
    const bool above = cell[a] < n[a] && grid.liquid_phi[grid.CellIndex(cell[0], cell[1], cell[2])] < 0;
    cell[a] -= 1;
    const bool below = cell[a] >= 0 && grid.liquid_phi[grid.CellIndex(cell[0], cell[1], cell[2])] < 0;
    return above == below ? -1 : above ? 1 : 0;
  }

  // Closed (solid) faces: no flow into the wall, free slip along it. Where the extrapolation
  // reached a closed face, the full velocity there is interpolated, its part into the solid
  // (relative to the wall, along the distance gradient) removed, and component a kept; faces
  // it did not reach take the solid's velocity. Liquid may leave a wall but not enter it, and
  // slides along it instead of sticking to it.
  void ConstrainClosedFaces() {
    for (int a = 0; a < 3; ++a) {
      if (static_normal_ready[a].size() != grid.FaceCount(a)) {
        static_normal_ready[a].assign(grid.FaceCount(a), 0);
        static_normal[a].resize(grid.FaceCount(a));
      }
    }
    // Every value is found from the velocities as they were, then written.
    for (int a = 0; a < 3; ++a) {
      const std::vector<std::size_t>& list = closed_faces[a];
      std::vector<double>& out = constrained[a];
      out.resize(list.size());
      const std::size_t fx = static_cast<std::size_t>(grid.FaceDim(a, 0)),
                        fy = static_cast<std::size_t>(grid.FaceDim(a, 1));
      tbb::parallel_for(std::size_t{0}, list.size(), [&](std::size_t q) {
        const std::size_t f = list[q];
        if (!grid.face_valid[a][f] || !options.free_slip) {
          out[q] = grid.face_solid[a][f];
          return;
        }
        const int i = static_cast<int>(f % fx), j = static_cast<int>((f / fx) % fy),
                  k = static_cast<int>(f / (fx * fy));
        const Eigen::Vector3d p = grid.FacePosition(a, i, j, k);
        // The wall's normal as the liquid beside the face meets it: where only one of the two
        // cells the face joins is liquid, at that cell's centre (if it lies outside the
        // solids). At the face itself, inside a wall thinner than a cell, the nearest surface
        // can be the wall's far side, whose normal points into the liquid's side: the face
        // then kept a velocity into the wall there, and particles beside it were driven in.
        const int side = LiquidSide(a, i, j, k);
        auto normal_at = [&](int s) -> Eigen::Vector3d {
          if (s >= 0) {
            int cell[3] = {i, j, k};
            cell[a] -= 1 - s;
            const Eigen::Vector3d centre = grid.CellCentre(cell[0], cell[1], cell[2]);
            if (SolidDistance(centre, time) >= 0) return SolidGradient(centre, time);
          }
          return SolidGradient(p, time);  // out of the solid
        };
        Eigen::Vector3d wall = Eigen::Vector3d::Zero(), normal;
        if (!NearMovingSolid(a, i, j, k)) {
          // Only fixed solids here: their wall does not move and its normal is kept, for the
          // side it was found from (1: the face; 2, 3: the cell below, above).
          const char want = static_cast<char>(side < 0 ? 1 : 2 + side);
          if (static_normal_ready[a][f] != want) {
            static_normal[a][f] = normal_at(side);
            static_normal_ready[a][f] = want;
          }
          normal = static_normal[a][f];
        } else {
          auto& [wall_velocity, wall_normal] = closed_wall[a][q];
          if (!closed_ready[a][q]) {
            int which = -1;
            SolidDistance(p, time, &which);
            wall_velocity = solids[static_cast<std::size_t>(std::max(0, which))]->Velocity(p, time);
            wall_normal = normal_at(side);
            closed_ready[a][q] = 1;
          }
          wall = wall_velocity;
          normal = wall_normal;
        }
        Eigen::Vector3d rel = grid.Velocity(p) - wall;
        const double into = rel.dot(normal);
        if (into < 0) rel -= into * normal;
        out[q] = wall[a] + rel[a];
      });
    }
    for (int a = 0; a < 3; ++a)
      for (std::size_t q = 0; q < closed_faces[a].size(); ++q)
        grid.face[a][closed_faces[a][q]] = constrained[a][q];
  }

  // Grid velocities to the particles: FLIP/PIC blend or APIC. `reflect` (advection-
  // reflection, between the half steps): the particles take the reflected field
  // u_r = 2 u - u~ (u~ the transferred field, u its projection: the pressure's increment
  // applied twice) as they would take u, closed faces keeping u (the wall's own velocity).
  // grid_v is u either way: the advection that follows moves them through it.
  // share: the part of the step since the last transfer to the particles (1, or 1/2 for each
  // of a reflected step's halves), for the blend's exponent (SimulatorOptions::flip_ratio).
  void TransferToParticles(double share, bool reflect = false) {
    grid_v.resize(x.size());
    grid_v_ready = true;
    if (reflect)
      for (int a = 0; a < 3; ++a)
        for (std::size_t f : closed_faces[a]) grid.face_old[a][f] = grid.face[a][f];
    const bool apic = options.transfer == SimulatorOptions::Transfer::kApic;
    // FLIP's share per blend unit, compounded over this transfer's units (SimulatorOptions::flip_ratio).
    const double units = share * blend_steps;
    const double alpha =
        options.flip_blend_per_step ? options.flip_ratio : std::pow(options.flip_ratio, units);
    tbb::parallel_for(std::size_t{0}, x.size(), [&](std::size_t p) {
      if (!alive[p]) return;
      if (apic && !reflect) {
        // APIC: the grid's velocity and its gradient at the particle (that of the trilinear
        // interpolant, which for multilinear weights is APIC's affine part).
        v[p] = grid_v[p] = grid.Velocity(x[p]);
        for (int a = 0; a < 3; ++a)
          affine[p].row(a) = grid.InterpolateGradient(grid.face[a], a, x[p]).transpose();
        return;
      }
      Eigen::Vector3d u, old;
      for (int a = 0; a < 3; ++a)
        grid.InterpolatePair(grid.face[a], grid.face_old[a], a, x[p], &u[a], &old[a]);
      grid_v[p] = u;
      if (apic) {  // reflected
        v[p] = 2 * u - old;
        for (int a = 0; a < 3; ++a)
          affine[p].row(a) = (2 * grid.InterpolateGradient(grid.face[a], a, x[p]) -
                              grid.InterpolateGradient(grid.face_old[a], a, x[p]))
                                 .transpose();
        return;
      }
      if (!released_list.empty() && InReleasedCell(x[p])) {
        // A cell released from a wall has no pressure and its faces were extrapolated from
        // the liquid around it, not evolved from its own: FLIP's increment (new minus old)
        // there is no change of this liquid's velocity, and adding it step after step drove
        // a film falling beside a wall to 15 g (docs/fluid.md, step 6). Its particles take
        // the grid's velocity (PIC), as APIC's do everywhere; in a reflected half step too,
        // since a released cell has no pressure to reflect.
        v[p] = u;
        return;
      }
      v[p] = reflect ? Eigen::Vector3d((1 - alpha) * (2 * u - old) + alpha * (v[p] + 2 * (u - old)))
                     : Eigen::Vector3d((1 - alpha) * u + alpha * (v[p] + u - old));
    });
  }

  bool InReleasedCell(const Eigen::Vector3d& q) const {
    const Eigen::Vector3d g = (q - grid.origin) / grid.dx;
    const int i = static_cast<int>(std::floor(g.x())), j = static_cast<int>(std::floor(g.y())),
              k = static_cast<int>(std::floor(g.z()));
    if (i < 0 || j < 0 || k < 0 || i >= grid.nx || j >= grid.ny || k >= grid.nz) return false;
    return released_mark[grid.CellIndex(i, j, k)] != 0;
  }

  // in_source_now: whether each particle is in the source now, when already known.
  ParticleCounts CountParticles(const std::vector<char>* in_source_now) const {
    auto add = [](ParticleCounts a, const ParticleCounts& b) {
      a.in_source += b.in_source;
      a.in_target += b.in_target;
      a.spilled += b.spilled;
      a.in_flight += b.in_flight;
      a.in_solid += b.in_solid;
      return a;
    };
    // Integer sums: the same for any split across threads.
    ParticleCounts c = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, x.size()), ParticleCounts{},
        [&](const tbb::blocked_range<std::size_t>& range, ParticleCounts part) {
          for (std::size_t p = range.begin(); p != range.end(); ++p) {
            if (!alive[p]) {
              ++part.spilled;
              continue;
            }
            if (InsideASolid(x[p], time, -0.1 * grid.dx)) ++part.in_solid;
            if (in_source_now != nullptr ? (*in_source_now)[p] != 0
                                         : source && source->InsideBoundingVolume(x[p], time)) {
              ++part.in_source;
            } else if (target && target->InsideBoundingVolume(x[p], time)) {
              ++part.in_target;
            } else {
              ++part.in_flight;
            }
          }
          return part;
        },
        add);
    c.total = static_cast<int>(x.size());
    return c;
  }

  double MaxSpeed() const {
    return std::sqrt(tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, v.size()), 0.0,
        [&](const tbb::blocked_range<std::size_t>& range, double m) {
          for (std::size_t p = range.begin(); p != range.end(); ++p) {
            if (!alive[p]) continue;
            // A non-finite velocity counts as infinitely fast (std::max would pass a NaN over).
            const double s2 = v[p].squaredNorm();
            m = std::isfinite(s2) ? std::max(m, s2) : std::numeric_limits<double>::infinity();
          }
          return m;
        },
        [](double a, double b) { return std::max(a, b); }));
  }

  // The speed the step follows: the fastest live particle's once the fastest
  // options.cfl_outliers share of them is set aside (all of them for a share of 0).
  double StepSpeed(double max_speed) {
    if (!(options.cfl_outliers > 0)) return max_speed;
    speed_scratch.clear();
    for (std::size_t p = 0; p < v.size(); ++p)
      if (alive[p]) speed_scratch.push_back(v[p].squaredNorm());
    const std::size_t skip =
        static_cast<std::size_t>(options.cfl_outliers * static_cast<double>(speed_scratch.size()));
    if (skip == 0) return max_speed;
    // The (skip + 1)-th fastest: nth_element is deterministic for the same input.
    const auto at = speed_scratch.begin() + static_cast<std::ptrdiff_t>(skip);
    std::nth_element(speed_scratch.begin(), at, speed_scratch.end(), std::greater<double>());
    return std::sqrt(*at);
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
  if (domain.isEmpty() || domain.volume() <= 0) throw InputError("simulator: the domain box is empty");
  Impl& m = *impl_;
  m.options = options;
  m.rng.seed(options.seed);
  const Eigen::Vector3d size = domain.sizes();
  if (!size.allFinite()) throw InputError("simulator: the domain box is not finite");
  // Counted in doubles before any cast: a huge domain or a tiny dx must not overflow an int.
  const Eigen::Vector3d counts = (size / options.dx).array().ceil().max(2.0).matrix();
  const double cells = counts.prod();
  if (!(cells <= kMaxCells)) {
    throw InputError("simulator: dx: expected at most " + FormatNumber(kMaxCells) +
                     " cells in the domain, found " + FormatNumber(cells) + " in a domain of " +
                     FormatNumber(size.x()) + " x " + FormatNumber(size.y()) + " x " +
                     FormatNumber(size.z()) + " m (use a larger dx or a smaller domain)");
  }
  const int nx = static_cast<int>(counts.x()), ny = static_cast<int>(counts.y()),
            nz = static_cast<int>(counts.z());
  m.grid.dx = options.dx;
  m.grid.origin = domain.min();
  m.grid.Resize(nx, ny, nz);
  m.domain = Eigen::AlignedBox3d(m.grid.origin, m.grid.origin + options.dx * Eigen::Vector3d(nx, ny, nz));
  m.source = std::move(source);
  m.target = std::move(target);
  if (m.source) m.solids.push_back(m.source);
  if (m.target) m.solids.push_back(m.target);
  for (auto& o : obstacles) m.solids.push_back(std::move(o));
  m.time = m.source ? m.source->motion().start_time() : 0.0;
  // Walls faster than the simulator can follow are a mistake in the motion's timing (a tilt
  // over 1e-9 s): refused here, before the steps shrink to nothing.
  {
    double t_begin = m.time, t_end = m.time;
    for (const auto& c : {m.source, m.target})
      if (c) {
        t_begin = std::min(t_begin, c->motion().start_time());
        t_end = std::max(t_end, c->motion().end_time());
      }
    // Uniform times, and the middle of every segment of a sampled motion (a whole turn in one
    // short segment would fall between uniform samples).
    constexpr int kSamples = 4000;
    std::vector<double> when;
    for (int i = 0; i <= kSamples; ++i) when.push_back(t_begin + (t_end - t_begin) * i / kSamples);
    for (const auto& c : {m.source, m.target})
      if (c) {
        const std::vector<double>& knots = c->motion().times();
        for (std::size_t i = 1; i < knots.size(); ++i) when.push_back(0.5 * (knots[i - 1] + knots[i]));
      }
    for (const double t : when) {
      const double w = m.MaxWallSpeed(t);
      if (!(w <= kMaxWallSpeed)) {
        throw InputError("simulator: motion: a wall moves at " + FormatNumber(w) +
                         " m/s at t = " + FormatNumber(t) + " s; expected at most " +
                         FormatNumber(kMaxWallSpeed) + " m/s (is the motion's duration right?)");
      }
      m.max_wall_speed = std::max(m.max_wall_speed, w);
    }
    // The fastest any liquid can move: falling the domain's height, flung by the fastest
    // wall; three times that, and 1 m/s, before a step is called a blow-up.
    const double fall = std::sqrt(2.0 * kGravity * std::max(m.domain.sizes().maxCoeff(), options.dx));
    m.speed_limit = 3.0 * (fall + 2.0 * m.max_wall_speed) + 1.0;
  }
  // The whole grid is active until the first step has particles to bound.
  m.act_hi[0] = nx;
  m.act_hi[1] = ny;
  m.act_hi[2] = nz;
  m.UpdateSolids(m.time);
}

Simulator::~Simulator() = default;

double Simulator::FillSource(double volume) {
  Impl& m = *impl_;
  if (!m.source) throw InputError("simulator: FillSource: this simulation has no source container");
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
  if (!m.failure.empty()) {
    report.time = m.time;
    report.failure = m.failure;
    return report;
  }
  const double particle_speed = m.MaxSpeed();
  if (!(particle_speed <= m.speed_limit)) {
    // A blow-up: stop here, before non-finite positions reach the grid.
    m.failure = "the simulation blew up at t = " + FormatNumber(m.time) + " s: a particle moves at " +
                FormatNumber(particle_speed) + " m/s, more than the " + FormatNumber(m.speed_limit) +
                " m/s that falling through the domain and the fastest wall can give";
    report.time = m.time;
    report.failure = m.failure;
    report.counts = Count();
    return report;
  }
  const double wall_speed = m.MaxWallSpeed(m.time);
  const double speed = m.StepSpeed(particle_speed) + wall_speed;
  // The step as the options make it, then cut by the caller's max_dt; the first in the FLIP
  // blend's units (SimulatorOptions::flip_ratio), exactly 1 with the defaults (CFL 1,
  // kDefaultMaxDt), so that a frame end does not change the damping. The outliers the step
  // does not follow move at most twice cfl cells.
  double uncut = speed > 0 ? std::min(m.options.max_dt, m.options.cfl * m.grid.dx / speed) : m.options.max_dt;
  if (m.options.cfl_outliers > 0 && particle_speed + wall_speed > 0)
    uncut = std::min(uncut, 2 * m.options.cfl * m.grid.dx / (particle_speed + wall_speed));
  const double dt = std::max(std::min(max_dt, uncut), 1e-6);
  m.blend_steps = uncut / (speed > 0 ? std::min(kDefaultMaxDt, m.grid.dx / speed) : kDefaultMaxDt);
  using Clock = std::chrono::steady_clock;
  auto since = [](Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  // Moves the particles for h, brings the solids to the new time and transfers to the grid.
  auto advect_and_transfer = [&](double h) {
    auto t0 = Clock::now();
    m.AdvectParticles(h);
    m.UpdateActiveBox();
    m.CutSlabs();
    report.seconds_advect += since(t0);
    m.time += h;
    t0 = Clock::now();
    m.UpdateSolids(m.time);
    report.seconds_solids += since(t0);
    t0 = Clock::now();
    m.TransferToGrid();
    report.seconds_transfer += since(t0);
  };
  // Reflection: the step's first half, to the reflected velocity (SimulatorOptions::reflection).
  // Only the advected field is projected and reflected: gravity and viscosity act once, in the
  // second half, for the whole step (reflecting the pressure that holds liquid up against
  // gravity would stir a liquid at rest).
  Impl::ProjectStats stats;
  double half = dt;
  if (m.options.reflection) {
    half = 0.5 * dt;
    advect_and_transfer(half);
    auto t0 = Clock::now();
    m.ComputeLiquidPhi();
    int cells = 0;
    m.Project(half, &cells, &stats);
    report.seconds_pressure += since(t0);
    t0 = Clock::now();
    m.Extrapolate(3);
    report.seconds_correct += since(t0);
    t0 = Clock::now();
    m.TransferToParticles(0.5, true);
    report.seconds_transfer += since(t0);
  }
  advect_and_transfer(half);
  m.ApplyBodyForces(dt);
  auto t0 = Clock::now();
  m.ComputeLiquidPhi();
  report.density_ratio = m.DensityRatio();
  report.viscosity_iterations += m.ApplyViscosity(dt);
  if (m.options.pressure_predictor) m.BeginAccelRecord(dt);
  const PcgResult pcg = m.Project(dt, &report.liquid_cells, &stats, true);
  if (m.record_accel) {
    m.record_accel = false;
    m.ExtendAccel(2);
  }
  report.seconds_pressure += since(t0);
  t0 = Clock::now();
  report.density_iterations = m.CorrectDensity();
  if (m.options.wall_friction > 0) {
    // Friction acts on the step's final velocities, extrapolated ones included: a cell
    // released from a wall (separating walls) takes its faces from the liquid around it, and
    // friction applied before the projection would be lost there. The closed faces are then
    // constrained from the slowed velocities, so particles by a wall see it too.
    m.Extrapolate(3, false);
    m.ApplyWallFriction(dt);
    m.ConstrainClosedFaces();
  } else {
    m.Extrapolate(3);
  }
  report.seconds_correct += since(t0);
  t0 = Clock::now();
  m.TransferToParticles(m.options.reflection ? 0.5 : 1.0);
  report.seconds_transfer += since(t0);

  report.time = m.time;
  report.dt = dt;
  report.pressure_iterations = stats.iterations;
  report.pressure_solves = stats.solves;
  report.separated_cells = stats.released;
  report.pressure_residual = pcg.residual;
  report.pressure_converged = pcg.converged;
  m.now_in_source.resize(m.x.size());
  tbb::parallel_for(std::size_t{0}, m.x.size(), [&](std::size_t p) {
    m.now_in_source[p] = m.alive[p] && m.source && m.source->InsideBoundingVolume(m.x[p], m.time);
  });
  const OutflowMeasure out = MeasureOutflow(m.in_source, m.now_in_source, m.v);
  m.in_source.swap(m.now_in_source);
  report.left_source = out.left;
  report.v_out = out.mean_speed;
  report.counts = m.CountParticles(&m.in_source);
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

void Simulator::SetVelocityField(const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& field) {
  Impl& m = *impl_;
  const double h = 1e-3 * m.grid.dx;
  for (std::size_t p = 0; p < m.x.size(); ++p) {
    m.v[p] = field(m.x[p]);
    for (int d = 0; d < 3; ++d) {
      Eigen::Vector3d step = Eigen::Vector3d::Zero();
      step[d] = h;
      m.affine[p].col(d) = (field(m.x[p] + step) - field(m.x[p] - step)) / (2 * h);
    }
  }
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
  return impl_->CountParticles(nullptr);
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
