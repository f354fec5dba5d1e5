#include "pourplan/fluid/simulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pourplan/common/error.h"
#include "pourplan/common/math.h"
#include "pourplan/fluid/tilt_motion.h"
#include "pourplan/geometry/container_tables.h"

namespace pourplan::fluid {
namespace {

geometry::Container Cup() {
  return geometry::Container(geometry::ContainerSpec{"cup", {{0.04, 0.0}, {0.04, 0.12}}, 0.004, 0.005});
}

Eigen::AlignedBox3d BoxAround(double half, double lo, double hi) {
  return Eigen::AlignedBox3d(Eigen::Vector3d(-half, -half, lo), Eigen::Vector3d(half, half, hi));
}

class HydrostaticRestTest : public ::testing::TestWithParam<bool> {};

// With plain steps and with advection-reflection (which must not reflect the pressure that
// holds the liquid up against gravity).
TEST_P(HydrostaticRestTest, HydrostaticRestInAStaticCup) {
  auto cup =
      std::make_shared<ContainerSolid>("cup", Cup(), PoseTrajectory::Constant(Eigen::Isometry3d::Identity()));
  SimulatorOptions o;
  o.dx = 0.005;
  o.reflection = GetParam();
  Simulator sim(o, BoxAround(0.06, -0.02, 0.14), cup, nullptr, {});
  const double seeded = sim.FillSource(300e-6);
  EXPECT_NEAR(seeded / 300e-6, 1.0, 0.03);
  EXPECT_NEAR(sim.Count().total * sim.particle_volume(), seeded, 1e-12);
  const int total = sim.Count().total;
  StepReport r;
  while (sim.time() < 0.5) {
    r = sim.Step(1.0 / 60);
    ASSERT_TRUE(r.pressure_converged) << "t " << r.time;
  }
  EXPECT_EQ(r.counts.total, total);
  EXPECT_EQ(r.counts.in_source, total);
  EXPECT_EQ(r.counts.spilled, 0);
  EXPECT_EQ(r.counts.in_solid, 0);
  EXPECT_LT(sim.MeanSpeedRelativeTo(*cup), 0.005);
  // The surface stays flat: the highest particles lie within a cell of each other.
  double top_inner = -1, top_outer = -1;
  for (const auto& x : sim.positions()) {
    const double rho = std::hypot(x.x(), x.y());
    (rho < 0.015 ? top_inner : top_outer) = std::max(rho < 0.015 ? top_inner : top_outer, x.z());
  }
  EXPECT_NEAR(top_inner, top_outer, o.dx);
}
INSTANTIATE_TEST_SUITE_P(SimulatorTest, HydrostaticRestTest, ::testing::Values(false, true),
                         [](const auto& param_info) { return param_info.param ? "Reflected" : "Plain"; });

// A still cup with a 3 mm wall, thinner than a particle's ball at dx 5 mm (0.87 dx): with the
// liquid's distance kept to the particles' side of the wall (own_side_liquid, the default since
// session 31) nothing moves, and the layer by the wall keeps its particles. Without it the cells
// outside the wall within a ball's reach are liquid that nothing holds up: a film of about 2 %
// of the particles slides down the inside of the wall at up to 0.5 m/s, and the layer thins
// (measured: 0.380 m/s, 0.936 of the layer kept).
TEST(SimulatorTest, AStillCupStaysStillWhenTheLiquidKeepsToItsSideOfAThinWall) {
  const geometry::Container thin(
      geometry::ContainerSpec{"cylinder", {{0.04, 0.0}, {0.04, 0.12}}, 0.003, 0.004});
  auto cup =
      std::make_shared<ContainerSolid>("cup", thin, PoseTrajectory::Constant(Eigen::Isometry3d::Identity()));
  SimulatorOptions o;
  o.dx = 0.005;
  Simulator sim(o, BoxAround(0.06, -0.02, 0.15), cup, nullptr, {});
  sim.FillSource(0.95 * thin.bounding_volume());
  // Particles within 2 mm of the side wall, away from the floor and the surface.
  auto layer = [&] {
    int n = 0;
    for (const auto& x : sim.positions())
      if (std::hypot(x.x(), x.y()) > 0.038 && x.z() > 0.01 && x.z() < 0.1) ++n;
    return n;
  };
  const int start = layer();
  while (sim.time() < 0.5 - 1e-9) {
    const StepReport r = sim.Step(0.5 - sim.time());
    ASSERT_TRUE(r.pressure_converged) << "t " << r.time;
  }
  double fastest = 0.0;
  for (const auto& v : sim.velocities()) fastest = std::max(fastest, v.norm());
  const double wall_layer = static_cast<double>(layer()) / start;
  std::printf("after 0.5 s at rest: fastest particle %.3f m/s, the wall layer keeps %.3f of its particles\n",
              fastest, wall_layer);
  EXPECT_LT(fastest, 0.03);
  EXPECT_GT(wall_layer, 0.97);
  EXPECT_LT(wall_layer, 1.05);  // nor packed against it
}

// 300 ml turning as a rigid body at 10 rad/s about the axis of a static round cup, for 1 s:
// the share of its angular momentum about the axis kept. Every particle must stay in the cup
// and out of the wall.
double SpinKeptAfterOneSecond(const SimulatorOptions& options) {
  auto cup =
      std::make_shared<ContainerSolid>("cup", Cup(), PoseTrajectory::Constant(Eigen::Isometry3d::Identity()));
  Simulator sim(options, BoxAround(0.06, -0.02, 0.14), cup, nullptr, {});
  sim.FillSource(300e-6);
  const double omega = 10.0;
  sim.SetVelocityField(
      [&](const Eigen::Vector3d& x) { return Eigen::Vector3d(-omega * x.y(), omega * x.x(), 0); });
  auto spin = [&] {  // angular momentum about the axis per particle mass [m^2/s]
    double l = 0.0;
    for (std::size_t p = 0; p < sim.positions().size(); ++p)
      l +=
          sim.positions()[p].x() * sim.velocities()[p].y() - sim.positions()[p].y() * sim.velocities()[p].x();
    return l;
  };
  const double start = spin();
  const int total = sim.Count().total;
  StepReport r;
  while (sim.time() < 1.0) r = sim.Step(1.0 / 60);
  EXPECT_EQ(r.counts.in_source, total);
  EXPECT_EQ(r.counts.in_solid, 0);
  return spin() / start;
}

TEST(SimulatorTest, ApicKeepsTheSpinOfALiquidTurningInAStaticCup) {
  // 300 ml turning as a rigid body at 10 rad/s about the axis of a static round cup. With
  // free-slip walls nothing but the grid's picture of the round wall exerts a torque about
  // the axis, so the angular momentum should stay (a real cup's spin-down takes ~20 s). PIC
  // averages each particle's velocity into the grid and back every step and loses it; APIC
  // carries the velocity's gradient with each particle and keeps what FLIP keeps. All three
  // lose more than a real cup (APIC and FLIP about half in 1 s): mostly the splitting of a
  // step into advection and projection, omega^2 dt / 2 per second (measured 45 dt), the rest
  // the round wall on the grid (docs/fluid.md, a known gap). What is asserted is the
  // transfers' part: APIC keeps at least what FLIP keeps, and far more than PIC. (Since the
  // density correction reads cut cells against their open share, APIC keeps 0.561 and FLIP
  // 0.504, against 0.533 and 0.530 before: the correction's moves shift either by about
  // 0.03, and in opposite directions; without the correction 0.501 and 0.550.)
  auto spun = [](SimulatorOptions::Transfer transfer, double flip_ratio, bool reflection,
                 bool predictor = false) {
    SimulatorOptions o;
    o.dx = 0.005;
    o.transfer = transfer;
    o.flip_ratio = flip_ratio;
    o.reflection = reflection;
    o.pressure_predictor = predictor;
    return SpinKeptAfterOneSecond(o);
  };
  const double apic = spun(SimulatorOptions::Transfer::kApic, 0.0, false);
  const double pic = spun(SimulatorOptions::Transfer::kFlip, 0.0, false);
  const double flip = spun(SimulatorOptions::Transfer::kFlip, 0.95, false);
  // Advection-reflection takes the splitting's part away (measured 0.53 -> 0.69 with APIC).
  const double reflected = spun(SimulatorOptions::Transfer::kApic, 0.0, true);
  // So does the pressure predictor, for FLIP too (measured 0.53 -> 0.64; reflection leaves
  // FLIP's 0.53, its loss being the PIC share each step takes).
  const double predicted = spun(SimulatorOptions::Transfer::kFlip, 0.95, false, true);
  std::printf(
      "angular momentum kept after 1 s: APIC %.3f, PIC %.3f, FLIP 0.95 %.3f, APIC reflected %.3f, FLIP 0.95 "
      "with the pressure predictor %.3f\n",
      apic, pic, flip, reflected, predicted);
  EXPECT_GT(predicted, flip + 0.08);
  EXPECT_GT(apic, flip - 0.05);
  EXPECT_GT(apic, 3 * pic);
  EXPECT_GT(apic, 0.45);  // against the wall losses growing
  EXPECT_GT(reflected, apic + 0.1);
}

TEST(SimulatorTest, FlipDampsASpinPerSecondWhateverTheStep) {
  // The spin above with FLIP 0.95 at the default longest step (1/120 s) and at 1/240 s. The
  // PIC share is per unit of the blend (a cell's travel, at most 1/120 s; docs/fluid.md, the
  // step), so the shorter steps damp the spin no more per second: they keep as much or more
  // (measured 0.504 and 0.534). With the old blend, the share per step whatever its length,
  // the same doubled steps damp it twice as much per second (measured 0.490). The blends are
  // compared on the same steps: the step's length moves the spin by itself (the density
  // correction runs once a step).
  auto spun = [](double max_dt, bool per_step) {
    SimulatorOptions o;
    o.dx = 0.005;
    o.max_dt = max_dt;
    o.flip_blend_per_step = per_step;
    return SpinKeptAfterOneSecond(o);
  };
  const double coarse = spun(kDefaultMaxDt, false), fine = spun(kDefaultMaxDt / 2, false),
               fine_per_step = spun(kDefaultMaxDt / 2, true);
  std::printf(
      "FLIP 0.95 spin kept after 1 s: steps of 1/120 s %.3f, 1/240 s %.3f, 1/240 s with the blend per step "
      "%.3f\n",
      coarse, fine, fine_per_step);
  EXPECT_GT(fine, coarse - 0.01);
  EXPECT_LT(fine_per_step, fine - 0.03);
}

TEST(SimulatorTest, ApicEmptiesATiltedCupAtCoarseCellsWithoutBlowingUp) {
  // The built-in cylinder, 60 % full, tilted to 120 deg about its lip in 3 s and held 1 s,
  // with APIC at dx 6 and 7 mm. Its last few hundred particles, sliding out along the walls,
  // used to be flung out at 10-13 m/s near t = 3.1-3.9 s (the blow-up guard stopped the
  // run): an affine part kept through a wall's change of the velocity fed back through the
  // closed faces. The run ends, the cup empties and nothing moves faster than the fall.
  const geometry::Container c(geometry::ContainerSpec{"cylinder", {{0.04, 0.0}, {0.04, 0.12}}, 0.003, 0.004});
  for (const double dx : {0.006, 0.007}) {
    SimulatorOptions o;
    o.dx = dx;
    o.transfer = SimulatorOptions::Transfer::kApic;
    const TiltMotion motion = MakeTiltMotion(c, DegToRad(120.0), 3.0, TiltPivot::kLip, dx);
    Simulator sim(o, motion.domain, std::make_shared<ContainerSolid>("cup", c, motion.trajectory), nullptr,
                  {});
    sim.FillSource(0.6 * c.bounding_volume());
    const int total = sim.Count().total;
    StepReport r;
    double fastest = 0.0;
    while (sim.time() < 4.0 - 1e-9) {
      r = sim.Step(4.0 - sim.time());
      ASSERT_TRUE(r.failure.empty()) << "dx " << dx << ": " << r.failure;
      fastest = std::max(fastest, r.max_speed);
    }
    std::printf("dx %.3f: fastest particle %.2f m/s, %.2f %% left in the cup\n", dx, fastest,
                100.0 * r.counts.in_source / total);
    EXPECT_LT(fastest, 4.0);  // a fall through the domain gives about 2.5 m/s
    EXPECT_LT(r.counts.in_source, 0.02 * total);
    EXPECT_EQ(r.counts.in_solid, 0);
  }
}

TEST(SimulatorTest, RestInACupMovingAtConstantVelocity) {
  // The same cup carried sideways at 0.2 m/s: relative to the cup the liquid stays at rest.
  const Eigen::Vector3d velocity(0.2, 0.0, 0.0);
  std::vector<double> times;
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i <= 10; ++i) {
    times.push_back(0.1 * i);
    poses.push_back(Eigen::Isometry3d(Eigen::Translation3d(0.1 * i * velocity)));
  }
  auto cup = std::make_shared<ContainerSolid>("cup", Cup(), PoseTrajectory(times, poses));
  SimulatorOptions o;
  o.dx = 0.005;
  Simulator sim(o,
                Eigen::AlignedBox3d(Eigen::Vector3d(-0.06, -0.06, -0.02), Eigen::Vector3d(0.18, 0.06, 0.14)),
                cup, nullptr, {});
  sim.FillSource(250e-6);
  const int total = sim.Count().total;
  StepReport r;
  while (sim.time() < 0.5) r = sim.Step(1.0 / 60);
  EXPECT_EQ(r.counts.in_source, total);
  EXPECT_EQ(r.counts.in_solid, 0);
  EXPECT_LT(sim.MeanSpeedRelativeTo(*cup), 0.005);
}

// The cup tilted about `pivot` to `theta` in 1 s (smoothstep) and held, sampled every 10 ms
// until `until` (then it keeps the last pose), carried by shift + velocity t.
PoseTrajectory TiltAndHold(double theta, const Eigen::Vector3d& pivot, double until,
                           const Eigen::Vector3d& shift = Eigen::Vector3d::Zero(),
                           const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero()) {
  std::vector<double> times;
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i <= static_cast<int>(std::lround(100 * until)); ++i) {
    const double t = 0.01 * i, s = std::min(1.0, t);
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.translate(shift + velocity * t + pivot);
    p.rotate(Eigen::AngleAxisd(theta * s * s * (3 - 2 * s), Eigen::Vector3d::UnitY()));
    p.translate(-pivot);
    times.push_back(t);
    poses.push_back(p);
  }
  return PoseTrajectory(times, poses);
}

// The default step (CFL 4 since session 32, 3 in session 31), the CFL-1 step, and the
// default CFL with advection-reflection or with the longest step halved (1/240 s). Measured
// (session 25, CFL 1 the default then): 363.8 (CFL 1), 372.0, 364.7 and 363.1 ml. Before the
// density correction read cut cells against their open share, the particles packed against
// the walls: the CFL-1 step kept 372.4 ml and the plain CFL 3 step 380.9, over the bound
// (docs/fluid.md). Since the liquid keeps to its side of the walls and faces open over a rim's
// edge (own_side_liquid, edge_faces; the default since session 31), measured (session 30):
// 363.4 (CFL 3), 367.6 (CFL 1), 366.7 and 368.3 ml; at CFL 4 (session 32) 368.1, 366.7, 367.7
// and 366.6 ml. At dx 5 mm this slow tilt's steps are mostly the longest one, 1/120 s, so
// CFL 3 and 4 differ little.
enum class CapacityStep { kDefault, kCfl1, kReflected, kCapped };
class CapacityTest : public ::testing::TestWithParam<CapacityStep> {};

TEST_P(CapacityTest, TiltedAndHeldTheCupKeepsTheTablesCapacity) {
  // Two modules, one answer: tilted slowly to 50 deg and held until nearly still, the
  // simulated cup keeps what the watershed tables say it holds at 50 deg, within a few
  // percent. The last of the excess runs off over the lip as a thin weir for seconds, so the
  // hold is 7 s: the cup then holds 363.8 ml against the tables' 363.6 ml (docs/fluid.md). It
  // never keeps less (the liquid does not drain below the lip).
  // The built-in cylinder: 4 cm radius, 12 cm high, 3 mm walls, a 4 mm base.
  const geometry::Container c(geometry::ContainerSpec{"cylinder", {{0.04, 0.0}, {0.04, 0.12}}, 0.003, 0.004});
  const double theta = DegToRad(50.0);
  auto cup = std::make_shared<ContainerSolid>("cup", c, TiltAndHold(theta, Eigen::Vector3d(0.0, 0.0, 0.06), 1.5));
  SimulatorOptions o;
  o.dx = 0.005;
  if (GetParam() == CapacityStep::kCfl1) o.cfl = 1.0;
  o.reflection = GetParam() == CapacityStep::kReflected;
  if (GetParam() == CapacityStep::kCapped) o.max_dt = kDefaultMaxDt / 2;
  // Poured liquid soon leaves this box and stops costing anything.
  Simulator sim(o,
                Eigen::AlignedBox3d(Eigen::Vector3d(-0.07, -0.06, -0.02), Eigen::Vector3d(0.11, 0.06, 0.15)),
                cup, nullptr, {});
  const double fill = 0.95 * c.bounding_volume();
  sim.FillSource(fill);
  StepReport r;
  while (sim.time() < 8.0) r = sim.Step(1.0 / 60);
  const double capacity = geometry::ContainerTables::Build(c).Capacity(theta);
  ASSERT_LT(capacity, fill);
  std::printf("held %.1f ml after 7 s, the tables say %.1f ml\n", r.volume_in_source * 1e6, capacity * 1e6);
  EXPECT_GT(r.volume_in_source, 0.99 * capacity) << "held " << r.volume_in_source * 1e6 << " ml";
  EXPECT_LT(r.volume_in_source, 1.04 * capacity)
      << "held " << r.volume_in_source * 1e6 << " ml, tables say " << capacity * 1e6 << " ml";
  EXPECT_EQ(r.counts.in_solid, 0);
}
INSTANTIATE_TEST_SUITE_P(SimulatorTest, CapacityTest,
                         ::testing::Values(CapacityStep::kDefault, CapacityStep::kCfl1,
                                           CapacityStep::kReflected, CapacityStep::kCapped),
                         [](const auto& param_info) {
                           switch (param_info.param) {
                             case CapacityStep::kCfl1: return "Cfl1";
                             case CapacityStep::kReflected: return "Reflected";
                             case CapacityStep::kCapped: return "Capped";
                             default: return "Default";
                           }
                         });

// What the weir over a lip pours must not depend on where the grid cuts the cup, nor on
// the cup being carried at a steady speed (Galilean invariance): separating walls
// (SimulatorOptions::separating_walls, not the default). The cylinder, half full, tilted to
// 66 deg about its lip in 1 s and held 2 s, at dx 6 mm: where the walls held the liquid by
// suction, sub-cell shifts of the cup left 196.8-211.8 ml in it and carried at 0.1 m/s
// downwards 225.9 ml against 199.5 ml at rest; with separating walls 197.8-202.9 ml and
// 210.4 ml; since the density correction reads cut cells against their open share (session
// 25), 194.1-199.5 ml and 206.8 ml; since the liquid keeps to its side of the walls and faces
// open over the rim's edge (session 31), 206.7-212.0 ml and 217.6 ml (docs/fluid.md, Known gaps).
double HeldAfterAWeir(const Eigen::Vector3d& shift, const Eigen::Vector3d& velocity) {
  const geometry::Container c(geometry::ContainerSpec{"cylinder", {{0.04, 0.0}, {0.04, 0.12}}, 0.003, 0.004});
  const double hold = 2.0;
  auto cup = std::make_shared<ContainerSolid>(
      "cup", c, TiltAndHold(DegToRad(66.0), Eigen::Vector3d(0.04, 0.0, 0.12), 1.5 + hold, shift, velocity));
  SimulatorOptions o;
  o.dx = 0.006;
  o.separating_walls = true;
  Eigen::AlignedBox3d box(Eigen::Vector3d(-0.2, -0.07, -0.08), Eigen::Vector3d(0.2, 0.07, 0.2));
  box.extend(box.min() + velocity * (1 + hold));
  box.extend(box.max() + velocity * (1 + hold));
  Simulator sim(o, box, cup, nullptr, {});
  sim.FillSource(0.5 * c.bounding_volume());
  StepReport r;
  while (sim.time() < 1.0 + hold) r = sim.Step(1.0 / 60);
  EXPECT_EQ(r.counts.in_solid, 0);
  return r.volume_in_source;
}

TEST(SimulatorTest, AWeirPoursTheSameWhereverTheGridCutsTheCupAndWhileTheCupIsCarried) {
  const double fill = 0.5 * kPi * 0.04 * 0.04 * 0.12;
  const double rest = HeldAfterAWeir(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  double lo = rest, hi = rest;
  for (double dz : {0.0015, 0.0045}) {
    const double held = HeldAfterAWeir(Eigen::Vector3d(0, 0, dz), Eigen::Vector3d::Zero());
    lo = std::min(lo, held);
    hi = std::max(hi, held);
  }
  const double carried = HeldAfterAWeir(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -0.1));
  std::printf("held at rest %.1f ml (shifted by 1.5 and 4.5 mm: %.1f-%.1f ml), carried down at 0.1 m/s %.1f ml\n",
              rest * 1e6, lo * 1e6, hi * 1e6, carried * 1e6);
  EXPECT_LT(hi - lo, 0.02 * fill) << "the grid's cut decides " << (hi - lo) * 1e6 << " ml";
  EXPECT_LT(std::abs(carried - rest), 0.04 * fill) << "carried " << carried * 1e6 << " ml, at rest " << rest * 1e6;
}

// With separating walls, a fast tilt about the centre runs through: the cylinder, 46 % full,
// to 103 deg in 1.9 s about its centre at dx 5 mm (pour 111 of its identification). Before
// the particles of released cells took the grid's velocity, a film falling beside the wall
// was driven to 15 g by FLIP's increment there and the run blew up at 2.33 s (docs/fluid.md,
// step 6).
TEST(SimulatorTest, AFastTiltAboutTheCentreRunsThroughWithSeparatingWalls) {
  const geometry::Container c(geometry::ContainerSpec{"cylinder", {{0.04, 0.0}, {0.04, 0.12}}, 0.003, 0.004});
  const double peak = 1.7918, seconds = 1.9105;
  const TiltMotion motion = MakeTiltMotion(c, peak, seconds, TiltPivot::kCenter, 0.005, 0.03);
  SimulatorOptions o;
  o.dx = 0.005;
  o.viscosity = 0.001;
  o.separating_walls = true;
  Simulator sim(o, motion.domain, std::make_shared<ContainerSolid>("cup", c, motion.trajectory), nullptr, {});
  const double seeded = sim.FillSource(0.4565 * c.bounding_volume());
  StepReport r;
  int separated = 0;
  while (sim.time() < seconds + 0.75 && r.failure.empty()) {
    r = sim.Step(1.0 / 60);
    separated += r.separated_cells;
  }
  EXPECT_EQ(r.failure, "");
  EXPECT_GT(separated, 0);  // the walls did let liquid go
  EXPECT_LT(r.max_speed, 3.0);
  EXPECT_LT(r.volume_in_source, 0.05 * seeded);  // tipped past 90 deg, the cup has emptied
  EXPECT_EQ(r.counts.in_solid, 0);
}

TEST(SimulatorTest, ABlowUpStopsTheRunWithALineAndAWallTooFastIsRefused) {
  const geometry::Container c(geometry::ContainerSpec{"cylinder", {{0.04, 0.0}, {0.04, 0.12}}, 0.003, 0.004});
  SimulatorOptions o;
  o.dx = 0.01;
  const Eigen::AlignedBox3d box(Eigen::Vector3d(-0.07, -0.07, -0.02), Eigen::Vector3d(0.07, 0.07, 0.15));
  {
    auto cup =
        std::make_shared<ContainerSolid>("cup", c, PoseTrajectory::Constant(Eigen::Isometry3d::Identity()));
    Simulator sim(o, box, cup, nullptr, {});
    sim.FillSource(0.5 * c.bounding_volume());
    // Velocities no wall or fall in a 17 cm box can give: the first step refuses to move them.
    sim.SetVelocityField([](const Eigen::Vector3d&) { return Eigen::Vector3d(1e6, 0, 0); });
    const StepReport r = sim.Step(0.01);
    EXPECT_NE(r.failure.find("blew up at t = 0 s"), std::string::npos) << r.failure;
    EXPECT_EQ(sim.time(), 0.0);
    EXPECT_EQ(r.counts.total, sim.Count().total);
    // And it stays stopped.
    EXPECT_EQ(sim.Step(0.01).failure, r.failure);
    // A non-finite velocity is a blow-up too.
    Simulator nan_sim(o, box, cup, nullptr, {});
    nan_sim.FillSource(0.5 * c.bounding_volume());
    nan_sim.SetVelocityField([](const Eigen::Vector3d&) { return Eigen::Vector3d(0, std::nan(""), 0); });
    EXPECT_FALSE(nan_sim.Step(0.01).failure.empty());
  }
  // A quarter turn in a nanosecond, in a sampled motion: refused when the simulator is made.
  std::vector<double> times = {0.0, 1.0, 1.0 + 1e-9, 2.0};
  Eigen::Isometry3d turned = Eigen::Isometry3d::Identity();
  turned.rotate(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()));
  std::vector<Eigen::Isometry3d> poses = {Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(),
                                          turned, turned};
  auto fast = std::make_shared<ContainerSolid>("cup", c, PoseTrajectory(times, poses));
  try {
    Simulator sim(o, box, fast, nullptr, {});
    ADD_FAILURE() << "a wall at 1e8 m/s was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a wall moves at"), std::string::npos) << e.what();
  }
  // A domain of 1e300 m or a dx of 1e-300 m does not overflow the cell count.
  EXPECT_THROW(Simulator(o, Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(1e300)),
                         nullptr, nullptr, {}),
               InputError);
  SimulatorOptions tiny = o;
  tiny.dx = 1e-300;
  EXPECT_THROW(Simulator(tiny, box, nullptr, nullptr, {}), InputError);
}

// Wall friction (SimulatorOptions::wall_friction): a layer 1 cm deep sliding at 1 m/s along
// a floor, in a slab between frictionless side walls, loses momentum as the quadratic wall
// stress says, tau = rho c_f U^2 / 2 over its depth: U / U0 = 1 / (1 + c_f U0 t / (2 h))
// while the layer stays level, alike at 5 and 2.5 mm (the stress is spread over the band,
// 5 mm, not over the first cell, which alone would make a finer grid lose less: 0.67, 0.73,
// 0.79 at 5, 2.5, 1.25 mm). Without friction the layer keeps its momentum; with the option
// out of range the simulator refuses it, naming the field.
TEST(SimulatorTest, WallFrictionSlowsASlidingLayerAlikeAtEveryCellSize) {
  auto slide = [](double dx, double cf, bool predictor = false) {
    const double length = 0.6, width = 4 * dx, height = 0.04, depth = 0.01, seconds = 0.2;
    auto wall = [](const std::string& name, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                   bool frictionless) {
      auto w =
          std::make_shared<BoxSolid>(name, hi - lo, Eigen::Isometry3d(Eigen::Translation3d(0.5 * (lo + hi))));
      w->set_frictionless(frictionless);
      return std::shared_ptr<const Solid>(w);
    };
    using V = Eigen::Vector3d;
    const std::vector<std::shared_ptr<const Solid>> solids = {
        wall("floor", V(-0.02, -0.02, -0.02), V(length + 0.02, width + 0.02, 0), false),
        wall("back", V(-0.02, -0.02, 0), V(0, width + 0.02, height), false),
        wall("end", V(length, -0.02, 0), V(length + 0.02, width + 0.02, height), false),
        wall("-y", V(0, -0.02, 0), V(length, 0, height), true),
        wall("+y", V(0, width, 0), V(length, width + 0.02, height), true)};
    SimulatorOptions o;
    o.dx = dx;
    o.wall_friction = cf;
    o.pressure_predictor = predictor;
    // The predictor (an option, not the default) at the step it was measured at: at CFL 3 it
    // takes 0.44 % of the frictionless layer's momentum (0.9956, session 31).
    if (predictor) o.cfl = 1.0;
    Simulator sim(
        o, Eigen::AlignedBox3d(V(-2 * dx, -2 * dx, -2 * dx), V(length + 2 * dx, width + 2 * dx, height)),
        nullptr, nullptr, solids);
    sim.FillBox(Eigen::AlignedBox3d(V(0.05, 0, 0), V(0.25, width, depth)));
    sim.SetVelocityField([](const V&) { return V(1.0, 0, 0); });
    auto momentum = [&] {
      double sum = 0.0;
      for (const V& v : sim.velocities()) sum += v.x();
      return sum;
    };
    const double start = momentum();
    while (sim.time() < seconds - 1e-9) EXPECT_TRUE(sim.Step(seconds - sim.time()).failure.empty());
    EXPECT_EQ(sim.Count().in_solid, 0);
    EXPECT_EQ(sim.Count().spilled, 0);
    return momentum() / start;
  };
  const double level = 1 / (1 + 0.05 * 1.0 * 0.2 / (2 * 0.01));  // 2/3
  const double coarse = slide(0.005, 0.05), fine = slide(0.0025, 0.05), free = slide(0.005, 0.0);
  // The pressure predictor is Galilean at CFL 1: the layer's pressure moves with it, which
  // gives no correction (its first version, last step's field at the path's middle against its
  // end, took 0.5 % of the momentum here).
  const double predicted = slide(0.005, 0.0, true);
  std::printf(
      "momentum kept after 0.2 s: c_f 0.05 %.4f (5 mm), %.4f (2.5 mm), level layer %.4f; frictionless %.4f, "
      "with the pressure predictor %.4f\n",
      coarse, fine, level, free, predicted);
  EXPECT_NEAR(predicted, 1.0, 0.002);
  EXPECT_NEAR(coarse, level, 0.03);
  EXPECT_NEAR(fine, level, 0.03);
  EXPECT_NEAR(coarse, fine, 0.02);
  EXPECT_NEAR(free, 1.0, 0.002);

  SimulatorOptions bad;
  bad.wall_friction = -0.1;
  try {
    bad.Validate();
    ADD_FAILURE() << "a negative wall friction was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wall_friction"), std::string::npos) << e.what();
  }
  bad.wall_friction = 0.005;
  bad.wall_friction_band = std::nan("");
  EXPECT_THROW(bad.Validate(), InputError);
  // The pressure predictor and reflection are two cures for one loss: refused together.
  SimulatorOptions both;
  both.pressure_predictor = true;
  both.reflection = true;
  try {
    both.Validate();
    ADD_FAILURE() << "the pressure predictor with reflection was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pressure_predictor"), std::string::npos) << e.what();
  }
}

// Counts, step by step, the particles that leave the cup's interior B, and those of them that
// leave it more than two cells below its opening: through a wall.
class CupExits {
 public:
  CupExits(const Simulator& sim, const ContainerSolid& cup, double dx) : cup_(cup), dx_(dx) {
    inside_.resize(sim.positions().size());
    for (std::size_t p = 0; p < inside_.size(); ++p)
      inside_[p] = cup_.InsideBoundingVolume(sim.positions()[p], sim.time());
  }
  void Update(const Simulator& sim) {
    const Eigen::Isometry3d to_local = cup_.motion().Pose(sim.time()).inverse();
    for (std::size_t p = 0; p < inside_.size(); ++p) {
      const bool now = cup_.InsideBoundingVolume(sim.positions()[p], sim.time());
      if (inside_[p] && !now) {
        ++left_;
        if ((to_local * sim.positions()[p]).z() < cup_.container().height() - 2 * dx_) ++through_wall_;
      }
      inside_[p] = now;
    }
  }
  int left() const { return left_; }
  int through_wall() const { return through_wall_; }

 private:
  const ContainerSolid& cup_;
  double dx_;
  std::vector<char> inside_;
  int left_ = 0, through_wall_ = 0;
};

TEST(SimulatorTest, ParticlesAreConservedAndLeaveAFastSpinningCupOnlyThroughItsOpening) {
  // A 90 % full cup turned upside down in half a second about its centre, for walls from
  // 0.8 to 3 cells thick: every particle is accounted for at every step, none is
  // ever inside a wall, and every particle that leaves the cup's interior B does so at the
  // opening (its position in the cup's frame is then at the opening's height or beyond).
  for (double wall : {0.004, 0.015}) {
    std::vector<double> times;
    std::vector<Eigen::Isometry3d> poses;
    for (int i = 0; i <= 50; ++i) {
      const double t = i * 0.01;
      const double angle = kPi * std::min(1.0, t / 0.5);
      Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
      p.translation() = Eigen::Vector3d(0, 0, 0.06);
      p.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
      p = p * Eigen::Translation3d(0, 0, -0.06);
      times.push_back(t);
      poses.push_back(p);
    }
    auto cup = std::make_shared<ContainerSolid>(
        "cup", geometry::Container(geometry::ContainerSpec{"cup", {{0.04, 0.0}, {0.04, 0.12}}, wall, wall}),
        PoseTrajectory(times, poses));
    SimulatorOptions o;
    o.dx = 0.005;
    Simulator sim(o, BoxAround(0.09, -0.05, 0.18), cup, nullptr, {});
    sim.FillSource(0.9 * cup->container().bounding_volume());
    const int total = sim.Count().total;
    CupExits exits(sim, *cup, o.dx);
    int worst_in_solid = 0;
    while (sim.time() < 0.5) {
      const StepReport r = sim.Step(1.0 / 60);
      const auto& c = r.counts;
      ASSERT_EQ(c.in_source + c.in_target + c.spilled + c.in_flight, total);
      worst_in_solid = std::max(worst_in_solid, c.in_solid);
      exits.Update(sim);
    }
    EXPECT_EQ(worst_in_solid, 0) << "wall " << wall;
    EXPECT_EQ(exits.through_wall(), 0) << "wall " << wall << ", of " << exits.left() << " that left";
    EXPECT_GT(exits.left(), total / 4) << "wall " << wall;
  }
}

// A particle that hits a cup's floor slides along it; a wall thinner than what is left of its
// path must stop the slide, not let it out on the far side, and a path longer than two cells
// must be tested against the wall whatever its end. The benchmark's tilt (0 -> 120 deg about
// the lip in 3 s, 300 ml) of a cylinder with walls 0.3 cells thick, its first 2 s at dx 5 mm:
// before, 3 particles left through the wall at CFL 1 and 20 at CFL 5 (and at dx 2.5 mm, CFL 3,
// 19 through the bench cup's 3 mm wall: docs/fluid.md, step 1).
// Also with the fastest 1 % of the particles sub-stepped (SimulatorOptions::cfl_outliers):
// each sub-step's path is tested against the wall.
TEST(SimulatorTest, ParticlesSlidingAlongTheFloorOfATiltedCupStayInsideItsThinWall) {
  const geometry::Container c(geometry::ContainerSpec{"thin", {{0.04, 0.0}, {0.04, 0.12}}, 0.0015, 0.004});
  for (const auto& [cfl, outliers] :
       {std::pair{1.0, 0.0}, {5.0, 0.0}, {1.0, kMaxCflOutliers}, {5.0, kMaxCflOutliers}}) {
    const double dx = 0.005;
    const TiltMotion motion = MakeTiltMotion(c, DegToRad(120.0), 3.0, TiltPivot::kLip, dx);
    auto cup = std::make_shared<ContainerSolid>("cup", c, motion.trajectory);
    SimulatorOptions o;
    o.dx = dx;
    o.cfl = cfl;
    o.cfl_outliers = outliers;
    Simulator sim(o, motion.domain, cup, nullptr, {});
    sim.FillSource(300e-6);
    CupExits exits(sim, *cup, dx);
    while (sim.time() < 2.0 - 1e-9) {
      const StepReport r = sim.Step(2.0 - sim.time());
      ASSERT_TRUE(r.failure.empty()) << r.failure;
      EXPECT_EQ(r.counts.in_solid, 0) << "CFL " << cfl << " at " << sim.time() << " s";
      exits.Update(sim);
    }
    std::printf("CFL %.0f, outliers %g: %d particles left the cup, %d of them through its wall\n", cfl,
                outliers, exits.left(), exits.through_wall());
    EXPECT_EQ(exits.through_wall(), 0) << "CFL " << cfl << ", of " << exits.left() << " that left";
    EXPECT_GT(exits.left(), 100) << "CFL " << cfl << ": the tilt should have started the pour";
  }
}

// A drop flung far faster than the rest of the liquid: with the step set by the liquid at rest
// (SimulatorOptions::cfl_outliers), the drop moves twice the CFL number's cells a step in
// sub-steps and still flies as a thrown body does, as it does when it sets the step itself;
// at CFL 3 its sub-steps reach past the velocity field's extrapolated band around it.
TEST(SimulatorTest, ADropFasterThanTheStepFollowsIsThrownAsABody) {
  auto dish = std::make_shared<ContainerSolid>(
      "dish", geometry::Container(geometry::ContainerSpec{"dish", {{0.08, 0.0}, {0.08, 0.04}}, 0.005, 0.005}),
      PoseTrajectory::Constant(Eigen::Isometry3d::Identity()));
  const Eigen::Vector3d launch(3.0, 0.0, 0.0);
  const double t1 = 0.02, t2 = 0.08;
  int steps[3] = {0, 0, 0};
  for (int run = 0; run < 3; ++run) {
    SimulatorOptions o;
    o.dx = 0.005;
    o.cfl = run == 2 ? 3.0 : 1.0;
    o.cfl_outliers = run == 0 ? 0.0 : kMaxCflOutliers;
    Simulator sim(o, Eigen::AlignedBox3d(Eigen::Vector3d(-0.2, -0.1, -0.01), Eigen::Vector3d(0.2, 0.1, 0.2)),
                  dish, nullptr, {});
    sim.FillBox(
        Eigen::AlignedBox3d(Eigen::Vector3d(-0.075, -0.075, 0.0), Eigen::Vector3d(0.075, 0.075, 0.02)));
    const std::size_t pool = sim.positions().size();
    sim.FillBox(
        Eigen::AlignedBox3d(Eigen::Vector3d(-0.18, -0.005, 0.145), Eigen::Vector3d(-0.17, 0.005, 0.155)));
    const std::size_t all = sim.positions().size();
    ASSERT_GT(all, pool);
    ASSERT_LT(static_cast<double>(all - pool), 0.5 * kMaxCflOutliers * static_cast<double>(all));
    sim.SetVelocityField(
        [&](const Eigen::Vector3d& q) { return q.z() > 0.1 ? launch : Eigen::Vector3d::Zero(); });
    // The drop's mean position and velocity.
    auto drop = [&] {
      double sum[6] = {0, 0, 0, 0, 0, 0};
      for (std::size_t p = pool; p < all; ++p)
        for (int d = 0; d < 3; ++d) {
          sum[d] += sim.positions()[p][d];
          sum[3 + d] += sim.velocities()[p][d];
        }
      const double n = static_cast<double>(all - pool);
      const Eigen::Vector3d position = Eigen::Vector3d(sum[0], sum[1], sum[2]) / n,
                            velocity = Eigen::Vector3d(sum[3], sum[4], sum[5]) / n;
      return std::pair{position, velocity};
    };
    Eigen::Vector3d at_t1 = Eigen::Vector3d::Zero();
    for (double until : {t1, t2}) {
      while (sim.time() < until - 1e-9) {
        const StepReport r = sim.Step(until - sim.time());
        ASSERT_TRUE(r.failure.empty()) << r.failure;
        ++steps[run];
      }
      if (until == t1) at_t1 = drop().first;
    }
    const auto [at_t2, speed] = drop();
    // Thrown: no force but gravity, which has acted since the first step.
    const Eigen::Vector3d moved = at_t2 - at_t1;
    const Eigen::Vector3d expected(launch.x() * (t2 - t1), 0.0, -0.5 * kGravity * (t2 * t2 - t1 * t1));
    std::printf(
        "CFL %.0f, outliers %g: %d steps; the drop moved (%.4f, %.4f, %.4f) m, thrown (%.4f, %.4f, %.4f) m\n",
        o.cfl, o.cfl_outliers, steps[run], moved.x(), moved.y(), moved.z(), expected.x(), expected.y(),
        expected.z());
    // Along x exactly; along z within the lag of a first-order step, where a particle moves
    // at the velocity gravity gave it a step before: g dt / 2 times the time flown.
    const double dt = t2 / steps[run];
    EXPECT_NEAR(moved.x(), expected.x(), 0.1 * o.dx) << "CFL " << o.cfl << ", outliers " << o.cfl_outliers;
    EXPECT_NEAR(moved.y(), 0.0, 0.1 * o.dx) << "CFL " << o.cfl << ", outliers " << o.cfl_outliers;
    EXPECT_NEAR(moved.z(), expected.z(), 0.6 * kGravity * dt * (t2 - t1) + 0.1 * o.dx)
        << "CFL " << o.cfl << ", outliers " << o.cfl_outliers;
    EXPECT_NEAR(speed.x(), launch.x(), 0.03 * launch.x())
        << "CFL " << o.cfl << ", outliers " << o.cfl_outliers;
    EXPECT_NEAR(speed.z(), -kGravity * t2, 0.03 * kGravity * t2)
        << "CFL " << o.cfl << ", outliers " << o.cfl_outliers;
    EXPECT_EQ(sim.Count().in_solid, 0);
  }
  // The pool at rest sets the step, not the drop: the drop moves twice the CFL number's cells.
  EXPECT_LT(steps[1], 0.7 * steps[0]);
  EXPECT_LT(steps[2], 0.7 * steps[1]);  // the longest step, 1/120 s: five cells a step
}

// A column of liquid standing in the middle of a wide dish, released at t = 0.
struct Slump {
  double spread = 0.0;             // farthest particle from the axis after `seconds`
  double top = 0.0;                // the highest particle after `seconds`
  std::vector<Eigen::Vector3d> x;  // final positions
};
Slump RunSlump(double viscosity, bool implicit, double seconds) {
  auto dish = std::make_shared<ContainerSolid>(
      "dish", geometry::Container(geometry::ContainerSpec{"dish", {{0.08, 0.0}, {0.08, 0.04}}, 0.005, 0.005}),
      PoseTrajectory::Constant(Eigen::Isometry3d::Identity()));
  SimulatorOptions o;
  o.dx = 0.005;
  o.viscosity = viscosity;
  o.viscosity_implicit = implicit;
  o.max_dt = 1.0 / 240;
  Simulator sim(o, BoxAround(0.09, -0.01, 0.08), dish, nullptr, {});
  sim.FillBox(Eigen::AlignedBox3d(Eigen::Vector3d(-0.02, -0.02, 0.0), Eigen::Vector3d(0.02, 0.02, 0.06)));
  while (sim.time() < seconds - 1e-9) sim.Step(seconds - sim.time());
  Slump r;
  r.x = sim.positions();
  for (const auto& p : r.x) {
    r.spread = std::max(r.spread, std::hypot(p.x(), p.y()));
    r.top = std::max(r.top, p.z());
  }
  EXPECT_EQ(sim.Count().in_solid, 0);
  return r;
}

double MeanDistance(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]).norm();
  return sum / static_cast<double>(a.size());
}

TEST(SimulatorTest, AViscousColumnSlumpsSlowerThanWater) {
  // A 4 cm wide, 6 cm tall column released in a dish: after 0.1 s water has spread furthest,
  // a thick liquid (0.2 Pa s) less, syrup (1 Pa s) least.
  const double water = RunSlump(0.001, true, 0.1).spread;
  const double thick = RunSlump(0.2, true, 0.1).spread;
  const double syrup = RunSlump(1.0, true, 0.1).spread;
  EXPECT_GT(water, thick + 0.005) << "water " << water << ", 0.2 Pa s " << thick;
  EXPECT_GT(thick, syrup + 0.002) << "0.2 Pa s " << thick << ", 1 Pa s " << syrup;
}

TEST(SimulatorTest, AViscousColumnResistsItsOwnSqueeze) {
  // The stress form's test: the column's top comes down because the liquid below it is
  // squeezed (shortened vertically, stretched sideways), a strain the Laplacian form of the
  // viscous term leaves unresisted (a linear velocity field has no Laplacian). Its rate is
  // about rho g H / (3 mu) (Trouton's extensional viscosity 3 mu): 0.2 /s for a 6 cm column of
  // 1000 Pa s paste, so its top sinks about 2 mm in 0.15 s, while water's falls centimetres.
  // (1 Pa s is not enough to tell: rho g H / 3 mu = 200 /s, faster than the column can fall.)
  const Slump water = RunSlump(0.001, true, 0.15);
  const Slump paste = RunSlump(1000.0, true, 0.15);
  EXPECT_LT(water.top, 0.045) << "water's top " << water.top << " m";
  EXPECT_GT(paste.top, 0.0565) << "paste's top " << paste.top << " m";
  EXPECT_LT(paste.top, 0.0595) << "paste's top " << paste.top << " m: it should still creep";
}

TEST(SimulatorTest, ImplicitViscosityMatchesAnExplicitStepWhereBothAreStable) {
  // nu dt / dx^2 = 5e-5 * (1/240) / 2.5e-5 = 0.008: the explicit step is stable, and the two
  // integrators differ by far less than either differs from no viscosity at all.
  const Slump implicit = RunSlump(0.05, true, 0.1);
  const Slump explicit_ = RunSlump(0.05, false, 0.1);
  const Slump inviscid = RunSlump(0.0, true, 0.1);
  const double between = MeanDistance(implicit.x, explicit_.x);
  const double effect = MeanDistance(implicit.x, inviscid.x);
  EXPECT_GT(effect, 1e-4);
  EXPECT_LT(between, 0.25 * effect) << "implicit vs explicit " << between << " m, viscosity's effect "
                                    << effect << " m";
}

}  // namespace
}  // namespace pourplan::fluid
