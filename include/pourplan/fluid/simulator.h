#pragma once
/// \file
/// The full liquid simulator: particles on a 3D MAC grid (FLIP/PIC, Zhu & Bridson 2005) with
/// variational solid boundaries (Batty, Bertails & Bridson 2007) for moving containers, a
/// ghost-fluid free surface, and a MIC(0)-preconditioned conjugate gradient pressure solve
/// over liquid cells only.
///
/// A step reads like the algorithm:
///   AdvectParticles   move particles through the grid velocity, swept against the solids in
///                     each solid's own frame so none tunnels through a thin wall;
///   UpdateSolids      solid distances at grid nodes and open-face fractions at t + dt;
///   TransferToGrid    particle velocities to the MAC faces (trilinear weights);
///   ApplyBodyForces   gravity;
///   ApplyViscosity    implicit viscous stress (the stress form, all components at once);
///   Project           make the velocity divergence-free against moving walls;
///   Extrapolate       carry velocities into air and solid faces (no normal flow into walls);
///   TransferToParticles  FLIP/PIC blend back to the particles.
///
/// References: Y. Zhu, R. Bridson, "Animating sand as a fluid", SIGGRAPH 2005;
/// C. Batty, F. Bertails, R. Bridson, "A fast variational framework for accurate solid-fluid
/// coupling", SIGGRAPH 2007; C. Batty, R. Bridson, "Accurate viscous free surfaces for
/// buckling, coiling, and rotating liquids", SCA 2008; R. Bridson, "Fluid Simulation for
/// Computer Graphics", 2nd ed.

#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pourplan/common/error.h"
#include "pourplan/fluid/solids.h"

namespace pourplan::fluid {

/// The longest step by default [s], and the FLIP blend's unit of time where nothing moves a
/// cell faster (SimulatorOptions::flip_ratio).
inline constexpr double kDefaultMaxDt = 1.0 / 120.0;
/// The default SimulatorOptions::cfl: four cells a step (since session 32; 3 in session 31, 1
/// before).
inline constexpr double kDefaultCfl = 4.0;
/// The largest SimulatorOptions::cfl_outliers.
inline constexpr double kMaxCflOutliers = 0.01;

struct SimulatorOptions {
  double dx = 0.005;            ///< cell size [m], > 0
  double cfl = kDefaultCfl;     ///< the most cells a particle or wall moves in a step, (0, 5]
  double max_dt = kDefaultMaxDt;  ///< longest step [s]
  /// The share of the live particles, the fastest, that the step's CFL number does not
  /// follow, [0, kMaxCflOutliers]: the step is set by the fastest of the rest (a few drops
  /// flung from a lip or a splash no longer shorten every step of the whole liquid), and
  /// those few move in sub-steps of at most `cfl` cells through the step's velocity field,
  /// each sub-step's path tested against the solids, and in a straight line where they leave
  /// the field's extrapolated band. None moves more than twice `cfl` cells in a step. 0: the
  /// fastest particle sets the step.
  double cfl_outliers = 0.0;
  /// Advection-reflection (Zehnder, Narain & Thomaszewski 2018): each step is two half
  /// steps; the first advects and projects, and the particles take the reflected velocity
  /// 2 u - u~ (u~ the transferred field, u its projection) into the second, which adds the
  /// body forces and viscosity for the whole step and projects again. Splitting a step into
  /// advection and projection then no longer costs a turning flow omega^2 dt^2 / 2 of its
  /// speed per step. About 1.8 times a plain step's cost. Measured (docs/fluid.md): APIC's
  /// spin kept after 1 s 53 -> 69 %, FLIP's unchanged (its loss is the PIC share of each
  /// step); at CFL 3 the held cup keeps what the default step keeps (the plain step's weir
  /// drains too slowly there); an impacting stream splashes more (a pour into a bowl at
  /// 2.5 mm lands 98.2 % against 99.2 %). Off by default.
  bool reflection = false;
  /// Pressure predictor: the projection gives a particle the pressure's acceleration where it
  /// ends the step; the advection adds the difference to that acceleration at the middle of
  /// the step and of the particle's path, both extrapolated from the last two projections'
  /// fields (and cut to a quarter of the acceleration: an impact is not a turn). A turning
  /// flow's velocity then turns along the path (second order), and a field carried with the
  /// liquid gives nothing (Galilean). Measured (docs/fluid.md): FLIP's spin kept after 1 s
  /// 53 -> 64 %; at CFL 3 the held cup keeps 375 ml (the plain step 378.5, over the test's
  /// bound); but at CFL 1 the pour into a bowl splashes more (5 mm: 95 % landed, seed mean,
  /// against 98 %). 21-27 % more per step. Off by default; not with reflection.
  bool pressure_predictor = false;
  /// Particle-grid transfers: FLIP blended with PIC by flip_ratio (the paper's solver), or
  /// APIC (Jiang et al. 2015): each particle carries its velocity's gradient as well, so
  /// rotation and shear survive the round trip through the grid without FLIP's noise.
  enum class Transfer { kFlip, kApic };
  Transfer transfer = Transfer::kFlip;
  /// kFlip: 0 = PIC, 1 = pure FLIP. The share for a step of the blend's unit, the time in
  /// which the fastest particle (or wall) crosses one cell but at most kDefaultMaxDt: a step
  /// of another length dt (as the cfl and max_dt make it, before a caller's shorter
  /// max_dt cuts it) takes flip_ratio^(dt / unit), so the PIC part damps the liquid per cell
  /// it travels (or per 1/120 s where it moves slower), not per step, and neither the cfl
  /// nor max_dt changes how much a sheet or a slosh is damped. With the defaults every step
  /// is one unit and takes flip_ratio.
  double flip_ratio = 0.95;
  /// The legacy blend: flip_ratio for every step whatever its length (a step at CFL 3 then
  /// damps a third as much per cell travelled as a CFL-1 step, one of 1/240 s twice as much
  /// per second as one of 1/120 s). For measurement only.
  bool flip_blend_per_step = false;
  int particles_per_cell = 8;  ///< seeding density, jittered
  double density = 1000.0;     ///< [kg/m^3]
  /// Dynamic viscosity [Pa s], >= 0 (0: inviscid). Applied implicitly (backward Euler) in the
  /// stress form div(mu (grad u + grad u^T)), as a variational problem coupling the three
  /// components (Batty & Bridson 2008): no slip at walls, traction-free at the free surface.
  /// Stable for any viscosity and step (tested from water to 1000 Pa s).
  double viscosity = 0.0;
  /// Share of the particles' crowding undone per step [0, 1] (0: off). FLIP particles drift
  /// together where the interpolated velocity is not exactly divergence-free, and the liquid
  /// they stand for shrinks; each step moves them apart (positions only) by a displacement
  /// with divergence density_correction (rho - 1) per cell, solved with the pressure's system.
  double density_correction = 0.3;
  /// The density correction's reference in a cell that a wall cuts: the seeded count times the
  /// share of the cell outside the solids (from the node distances), so that liquid at its
  /// seeded density reads 1 there as in the interior. false: the whole cell's seeded count
  /// (the behaviour before session 25), where a cut cell at the seeded density reads below 1
  /// and the correction pulls particles into it: they packed against the walls, and a cup
  /// tilted to 50 deg and held kept 372 ml where its tables say 364 (docs/fluid.md, the
  /// density correction). For measurement only.
  bool cut_cell_density = true;
  /// The liquid kept to its particles' side of the walls, in two places:
  /// - its distance: a cell with no particle of its own, within reach of a particle's ball
  ///   (0.87 dx) only through a solid, takes the distance to the nearest particle on its own
  ///   side, or is air. A ball reaches through a wall thinner than itself (the cups' 3 mm
  ///   walls at dx 5 mm): such cells outside a cup were liquid that nothing held up. They fell,
  ///   and the particles by the wall inside took part of their velocity from them, so a still
  ///   cup's wall film slid down at up to 0.5 m/s;
  /// - the density correction's reference in a cell a wall cuts: the share of the cell its
  ///   liquid can fill (4 x 4 x 4 sub-cells outside every solid by the exact distance, joined
  ///   to a particle's sub-cell), not the node distances' estimate, which misses a wall that
  ///   slips between the nodes and counts the far side of a thin wall; and a cell beside air
  ///   only across a closed face is not at a free surface.
  /// With it a still cup stays still and uniform to its walls, and the cup tilted to 50 deg
  /// and held keeps its wall layer. The default since session 31, with edge_faces (alone it
  /// stalls the weir over the first face a rim's edge closes); false: the liquid's distance
  /// and the cut cells' reference as before, for measurement only (docs/fluid.md).
  bool own_side_liquid = true;
  /// Faces by a rim's edge: a face whose cell-centre segment passes through a solid is closed
  /// (a wall thinner than a cell must not leak), but where the wall ends within the face (a
  /// cup's lip) liquid passes over its edge. With this such a face, both of whose centres lie
  /// outside the solids (its own centre may lie in the wall), is open by the share of 4 x 4
  /// parallel segments through the face that miss the solids and whose ends both centres
  /// reach freely (at most its open area). Without it a layer up to about a third of a cell
  /// deep over a lip cannot flow off (the held cup's weir stalls 1.7 mm over the lip at
  /// dx 5 mm). The default since session 31, like own_side_liquid; false for measurement only.
  bool edge_faces = true;
  bool viscosity_implicit =
      true;  ///< false: one explicit step (only for tests; unstable when dt nu / dx^2 > 1/6)
  double pcg_tolerance = 1e-6;  ///< pressure solve: residual relative to the right-hand side (max norm)
  int pcg_max_iterations = 2000;
  unsigned seed = 1;  ///< particle jitter
  /// Walls: true = free slip (no flow into a wall, liquid slides along it); false = no slip
  /// (closed faces take the wall's velocity in full).
  bool free_slip = true;
  /// Walls push but do not pull: the pressure in a liquid cell that touches a wall may not be
  /// negative (a linear complementarity problem, solved nearly by Chandrasekaran's method:
  /// a cell found below zero is held at zero and the system solved again, at most
  /// max_separation_passes solves; docs/fluid.md step 6). Released cells are air for the
  /// rest of the step and their particles take the grid's velocity (PIC). Without it a film
  /// over a lip or under a wall is held to the wall by suction, and how much depends on
  /// where the wall cuts the grid: a cup held at 66 deg kept 196.8-211.8 ml over sub-cell
  /// shifts of the cup and 205-226 ml carried at 0.1 m/s; with it 197.8-202.9 and 210 ml.
  /// false (the default): walls hold the liquid both ways (the equality of the variational
  /// method, Batty, Bertails & Bridson 2007). Not the default: with it a gush into a bowl
  /// splashes out over its near rim, more as the cells shrink (the benchmark pour lands
  /// 84 % at dx 5 mm and 70 % at 2.5 mm, against 97 % and 99 %; docs/fluid.md, Known gaps).
  bool separating_walls = false;
  int max_separation_passes = 8;
  /// Wall friction: the skin-friction coefficient c_f of a quadratic wall stress
  /// tau = rho c_f |u_t| u_t / 2 on the liquid sliding along a wall (u_t its velocity along the
  /// wall, relative to it), in [0, 1]; 0 (the default): frictionless walls. The stress is a
  /// force per wall area spread over wall_friction_band, so what a flow loses to it does not
  /// depend on dx (a sliding layer keeps 0.667 / 0.664 of its momentum at 5 / 2.5 mm). Smooth
  /// walls under water sheets at Reynolds numbers 1e4-1e6 give c_f about 0.002 (laminar) to
  /// 0.006 (turbulent). Not the default: the shipped models were identified without it, and
  /// it does not cure the separating walls' splash (docs/fluid.md, step 7c and Known gaps).
  double wall_friction = 0.0;
  /// How far from a wall [m] the friction's stress is spread (at least a cell): the liquid
  /// within it shares what the wall takes, so the loss does not depend on dx below it.
  double wall_friction_band = 0.005;
  /// Throws InputError naming the field when an option is out of range.
  void Validate() const;
};

/// Where the particles are; every particle is in exactly one of in_source, in_target,
/// spilled and in_flight (in_solid counts those of any class found inside a solid).
struct ParticleCounts {
  int total = 0;
  int in_source = 0;  ///< inside the source container's bounding volume B
  int in_target = 0;  ///< inside the target container's B
  int spilled = 0;    ///< left the domain
  int in_flight = 0;  ///< the rest: between containers
  int in_solid = 0;   ///< found inside a solid after a step (should stay 0)
};

struct StepReport {
  double time = 0.0;              ///< [s] at the end of the step
  double dt = 0.0;                ///< [s]
  double volume_in_source = 0.0;  ///< [m^3], particles in B times the particle volume
  double v_out = 0.0;             ///< mean speed [m/s] of particles in B last step and out of it now
  int left_source = 0;            ///< how many did that
  ParticleCounts counts;
  double max_speed = 0.0;  ///< [m/s]
  int pressure_iterations = 0;  ///< CG iterations of every pressure solve of the step
  int pressure_solves = 0;      ///< solves (more than one when cells were released from walls)
  int separated_cells = 0;      ///< liquid cells by a wall held at zero pressure (separating)
  double pressure_residual = 0.0;  ///< relative, max norm
  bool pressure_converged = true;
  int liquid_cells = 0;
  /// Mean particles per interior liquid cell over the number seeded per cell (1 at the start).
  /// The particles' volume is fixed; the room they take up is their volume / density_ratio,
  /// so volume drift = 1 / density_ratio - 1 (negative when they crowd together). NaN when
  /// the mean is not known to 0.4 % (its standard error from the spread of the counts), as
  /// when few cells are interior.
  double density_ratio = 1.0;
  int density_iterations = 0;    ///< CG iterations of the density correction
  int viscosity_iterations = 0;  ///< CG iterations of the viscous solve
  /// Empty unless the run has failed: then one line saying when and why (a particle faster
  /// than the domain's fall and the fastest wall can make it, or a non-finite velocity), the
  /// step was not taken and no later step will be.
  std::string failure;
  /// Wall time of the stages [s]: advection, solids, both transfers, pressure (the liquid
  /// distance, viscosity, build + solve), correction (the density correction, extrapolation
  /// and the closed faces after the solve).
  double seconds_advect = 0.0, seconds_solids = 0.0, seconds_transfer = 0.0, seconds_pressure = 0.0,
         seconds_correct = 0.0;
};

/// The most cells a simulation may have.
inline constexpr double kMaxCells = 6e7;
/// The fastest a wall (the source, the target) may move [m/s]; a motion beyond it is refused.
inline constexpr double kMaxWallSpeed = 20.0;
/// The liquids the simulator takes: density in (0, kMaxLiquidDensity] kg/m^3 (mercury is
/// 13 534), dynamic viscosity in [0, kMaxLiquidViscosity] Pa s (honey 2-10, pitch beyond).
inline constexpr double kMaxLiquidDensity = 1e5;
inline constexpr double kMaxLiquidViscosity = 1e4;

/// The simulator's own errors about dx name its field ("simulator options: dx: ...", and
/// "simulator: dx: ..." when the domain holds too many cells); a caller knows where dx came
/// from. Rethrows `e` with that prefix replaced by `origin` ("--dx", "scene.yaml:
/// validation.dx_m"; the cell-count message gets the value too), or as it is.
[[noreturn]] void RethrowNamingDx(const InputError& e, const std::string& origin, double dx);

class Simulator {
 public:
  /// The domain box (world frame) is padded to whole cells. `source` and `target` may be null
  /// (a tank of fixed solids: then nothing is "in the source" and the clock starts at 0;
  /// otherwise it starts at the source motion's first time). Throws InputError for invalid
  /// options, an empty or non-finite domain, more than kMaxCells cells, or a wall faster than
  /// kMaxWallSpeed.
  Simulator(const SimulatorOptions& options, const Eigen::AlignedBox3d& domain,
            std::shared_ptr<const ContainerSolid> source, std::shared_ptr<const ContainerSolid> target,
            std::vector<std::shared_ptr<const Solid>> obstacles);
  ~Simulator();

  /// Seeds liquid in the source container (at its pose at the current time) up to the level,
  /// along its axis, that holds `volume` [m^3], particles_per_cell jittered per cell (each
  /// dx^3 / particles_per_cell of liquid); returns the seeded volume, which samples the
  /// asked-for volume to within a few percent.
  double FillSource(double volume);
  /// Seeds liquid in a world box (cells whose centre is in the box and outside all solids).
  double FillBox(const Eigen::AlignedBox3d& box);

  /// Gives every particle the velocity of `field` at its position (and, with APIC, the
  /// field's gradient there, by central differences): an initial flow for tests and studies.
  void SetVelocityField(const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& field);

  /// Advances by one step of at most `max_dt` [s] (and the CFL limit).
  StepReport Step(double max_dt);

  double time() const;
  /// The simulated box, padded to whole cells [m].
  const Eigen::AlignedBox3d& domain() const;
  double particle_volume() const;
  ParticleCounts Count() const;
  /// Particle positions and velocities (world), spilled ones included.
  const std::vector<Eigen::Vector3d>& positions() const;
  const std::vector<Eigen::Vector3d>& velocities() const;
  /// Mean particle speed relative to `solid` [m/s] (for rest tests).
  double MeanSpeedRelativeTo(const Solid& solid) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace pourplan::fluid
