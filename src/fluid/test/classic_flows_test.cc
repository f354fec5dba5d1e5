// Classic flows with measured or analytic answers: a tank draining through a hole in its base
// (Torricelli), the collapse of a water column (Martin & Moyce 1952), and the volume the
// particles stand for over a pour.
//
// References: E. Torricelli, "De motu gravium", 1644; J. C. Martin, W. J. Moyce, "An
// experimental study of the collapse of liquid columns on a rigid horizontal plane", Phil.
// Trans. R. Soc. A 244 (1952) 312-324, Table 2 (n^2 = 2, a = 2.25 in).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pourplan/common/math.h"
#include "pourplan/fluid/simulator.h"
#include "pourplan/fluid/tilt_motion.h"

namespace pourplan::fluid {
namespace {

using Box = Eigen::AlignedBox3d;
using V3 = Eigen::Vector3d;

std::shared_ptr<const Solid> Wall(const std::string& name, const V3& lo, const V3& hi) {
  return std::make_shared<BoxSolid>(name, hi - lo, Eigen::Isometry3d(Eigen::Translation3d(0.5 * (lo + hi))));
}

TEST(ClassicFlowsTest, TorricelliTankDrainsAsTheSquareRootOfItsHead) {
  // An 8 x 8 cm tank, walls 1 cm, a 5 mm base with a 2 x 2 cm hole, 10 cm of water. The
  // outflow Q through a hole of area a under a head h is Cd a sqrt(2 g h), Cd ~ 0.6 for a
  // sharp-edged orifice (the jet contracts) and up to 1 for a short tube.
  const double dx = 0.005, half = 0.04, wall = 0.01, hole = 0.01, plate = 0.005, top = 0.14;
  std::vector<std::shared_ptr<const Solid>> solids = {
      Wall("-x", V3(-half - wall, -half - wall, -plate), V3(-half, half + wall, top)),
      Wall("+x", V3(half, -half - wall, -plate), V3(half + wall, half + wall, top)),
      Wall("-y", V3(-half, -half - wall, -plate), V3(half, -half, top)),
      Wall("+y", V3(-half, half, -plate), V3(half, half + wall, top)),
      // The base around the hole, as four plates.
      Wall("base-x", V3(-half, -half, -plate), V3(-hole, half, 0)),
      Wall("base+x", V3(hole, -half, -plate), V3(half, half, 0)),
      Wall("base-y", V3(-hole, -half, -plate), V3(hole, -hole, 0)),
      Wall("base+y", V3(-hole, hole, -plate), V3(hole, half, 0)),
  };
  SimulatorOptions o;
  o.dx = dx;
  Simulator sim(o, Box(V3(-0.05, -0.05, -0.025), V3(0.05, 0.05, 0.15)), nullptr, nullptr, solids);
  sim.FillBox(Box(V3(-half, -half, 0), V3(half, half, 0.10)));
  const int total = sim.Count().total;
  const double area = 4 * half * half, hole_area = 4 * hole * hole;
  auto head = [&] {
    int n = 0;
    for (const auto& x : sim.positions()) n += x.z() > 0.0 && x.z() < top ? 1 : 0;
    return n * sim.particle_volume() / area;
  };
  // Q over a window of the head, from the volume the tank lost in it.
  struct Window {
    double h_hi, h_lo, t_hi = -1, t_lo = -1;
  };
  Window windows[2] = {{0.085, 0.065}, {0.040, 0.025}};
  StepReport r;
  while (sim.time() < 2.0 && windows[1].t_lo < 0) {
    r = sim.Step(1.0 / 120);
    ASSERT_EQ(r.counts.in_solid, 0);
    const double h = head();
    for (Window& w : windows) {
      if (w.t_hi < 0 && h <= w.h_hi) w.t_hi = sim.time();
      if (w.t_lo < 0 && h <= w.h_lo) w.t_lo = sim.time();
    }
  }
  ASSERT_GT(windows[1].t_lo, 0) << "the tank did not drain to " << windows[1].h_lo << " m in 2 s";
  double cd[2];
  for (int i = 0; i < 2; ++i) {
    const Window& w = windows[i];
    const double q = (w.h_hi - w.h_lo) * area / (w.t_lo - w.t_hi);
    const double h = 0.5 * (w.h_hi + w.h_lo);
    cd[i] = q / (hole_area * std::sqrt(2 * kGravity * h));
    std::printf("head %.3f m: Q %.1f ml/s, Cd %.3f\n", h, 1e6 * q, cd[i]);
  }
  // The same discharge coefficient at both heads: Q follows sqrt(h).
  EXPECT_NEAR(cd[0] / cd[1], 1.0, 0.15);
  for (double c : cd) {
    EXPECT_GT(c, 0.55);
    EXPECT_LT(c, 1.0);
  }
  EXPECT_EQ(sim.Count().total, total);
}

TEST(ClassicFlowsTest, DamBreakSurgeFrontFollowsMartinAndMoyce) {
  // A column a wide and 2a high (n^2 = 2, a = 2.25 in) collapses along a dry floor; a slab a
  // few cells thick between free-slip walls makes the flow two-dimensional, as in the
  // experiment's channel. The surge front Z = z / a against T = t sqrt(2 g / a) (n t sqrt(g / a)
  // with n = sqrt 2) from Table 2 of Martin & Moyce (1952).
  const double a = 0.05715, dx = 0.0025, length = 5 * a, height = 2.4 * a, width = 4 * dx;
  std::vector<std::shared_ptr<const Solid>> solids = {
      Wall("floor", V3(-0.02, -0.02, -0.02), V3(length + 0.02, width + 0.02, 0)),
      Wall("back", V3(-0.02, -0.02, 0), V3(0, width + 0.02, height)),
      Wall("end", V3(length, -0.02, 0), V3(length + 0.02, width + 0.02, height)),
      Wall("-y", V3(0, -0.02, 0), V3(length, 0, height)),
      Wall("+y", V3(0, width, 0), V3(length, width + 0.02, height)),
  };
  SimulatorOptions o;
  o.dx = dx;
  Simulator sim(o, Box(V3(-2 * dx, -2 * dx, -2 * dx), V3(length + 2 * dx, width + 2 * dx, height)), nullptr,
                nullptr, solids);
  sim.FillBox(Box(V3(0, 0, 0), V3(a, width, 2 * a)));
  const double T_scale = std::sqrt(2 * kGravity / a);
  const double measured_T[] = {0.41, 0.84, 1.19, 1.43, 1.63, 1.83, 1.98, 2.20, 2.32, 2.51, 2.65, 2.83, 2.98};
  const double measured_Z[] = {1.11, 1.22, 1.44, 1.67, 1.89, 2.11, 2.33, 2.56, 2.78, 3.00, 3.22, 3.44, 3.67};
  // The front: the furthest bin (one cell along x, the lowest two cells high) holding an
  // eighth of a cell of liquid or more, so that a stray droplet ahead of it does not count.
  const int bins = static_cast<int>(std::ceil(length / dx));
  auto front = [&] {
    std::vector<int> count(static_cast<std::size_t>(bins), 0);
    for (const auto& x : sim.positions()) {
      const int b = static_cast<int>(std::floor(x.x() / dx));
      if (x.z() < 2 * dx && b >= 0 && b < bins) ++count[static_cast<std::size_t>(b)];
    }
    const int enough = std::max(1, o.particles_per_cell / 8 * static_cast<int>(std::lround(width / dx)) * 2);
    int b = bins;
    while (b > 0 && count[static_cast<std::size_t>(b - 1)] < enough) --b;
    return b * dx / a;
  };
  // The front every 0.02 in T from the release to the last measured time, stepping exactly
  // onto each record.
  const double record_dT = 0.02;
  std::vector<double> front_Z = {front()};
  while (static_cast<double>(front_Z.size()) * record_dT < measured_T[std::size(measured_T) - 1] + 1e-9) {
    const double t_next = static_cast<double>(front_Z.size()) * record_dT / T_scale;
    sim.Step(t_next - sim.time());
    if (sim.time() < t_next - 1e-9) continue;
    front_Z.push_back(front());
  }
  auto simulated_at = [&](double T) {  // linear between records; the column's edge before T = 0
    if (T <= 0) return front_Z.front();
    const double u = T / record_dT;
    const std::size_t i = std::min(static_cast<std::size_t>(u), front_Z.size() - 2);
    return front_Z[i] + (u - static_cast<double>(i)) * (front_Z[i + 1] - front_Z[i]);
  };
  // The largest deviation from the measured points with the measured clock started `shift`
  // (in T) before the simulated release.
  auto worst_with = [&](double shift) {
    double worst = 0.0;
    for (std::size_t k = 0; k < std::size(measured_T); ++k)
      worst = std::max(worst, std::abs(simulated_at(measured_T[k] - shift) - measured_Z[k]) / measured_Z[k]);
    return worst;
  };
  for (std::size_t k = 0; k < std::size(measured_T); ++k) {
    const double z = simulated_at(measured_T[k]);
    std::printf("T %.2f: Z %.2f, measured %.2f (%+.1f %%)\n", measured_T[k], z, measured_Z[k],
                100 * (z - measured_Z[k]) / measured_Z[k]);
  }
  const double worst = worst_with(0.0);
  // The experiment's column was freed by taking a restraint away, which takes time, so its
  // clock's zero is not the instant the liquid was free: the simulated front is behind at the
  // first point and ahead after it. The best single offset of the two clocks up to 0.3 in T
  // (16 ms here) aligns them; with it every point is asserted within the 10 %.
  double best_shift = 0.0, best = worst;
  for (double shift = 0.0; shift <= 0.3 + 1e-9; shift += 0.01) {
    if (worst_with(shift) < best) best = worst_with(shift), best_shift = shift;
  }
  const std::size_t i0 = 3, i1 = std::size(measured_T) - 1;
  const double speed =
      (simulated_at(measured_T[i1]) - simulated_at(measured_T[i0])) / (measured_T[i1] - measured_T[i0]);
  const double measured_speed = (measured_Z[i1] - measured_Z[i0]) / (measured_T[i1] - measured_T[i0]);
  std::printf(
      "largest deviation %.1f %% (%.1f %% with the clocks %.2f in T = %.1f ms apart), front speed dZ/dT %.3f "
      "(measured %.3f)\n",
      100 * worst, 100 * best, best_shift, 1e3 * best_shift / T_scale, speed, measured_speed);
  EXPECT_NEAR(speed / measured_speed, 1.0, 0.10);
  EXPECT_LT(worst, 0.20);
  EXPECT_LT(best, 0.10);
  EXPECT_EQ(sim.Count().in_solid, 0);
}

TEST(ClassicFlowsTest, VolumeDriftOverAFourSecondPourStaysUnderTwoPercent) {
  // A 60 % full cup tilted to 120 deg about its lip in 3 s and held 1 s. The particles' count
  // is exact; the room they take up is their volume over the interior density ratio. Without
  // the density correction (SimulatorOptions::density_correction = 0) the largest measurable
  // drift here is 14 %; with it, 0.5 %.
  const geometry::Container cup(geometry::ContainerSpec{"cup", {{0.04, 0.0}, {0.04, 0.12}}, 0.004, 0.005});
  SimulatorOptions o;
  o.dx = 0.005;
  const TiltMotion motion = MakeTiltMotion(cup, DegToRad(120.0), 3.0, TiltPivot::kLip, o.dx);
  auto source = std::make_shared<ContainerSolid>("source", cup, motion.trajectory);
  Simulator sim(o, motion.domain, source, nullptr, {});
  sim.FillSource(0.6 * cup.bounding_volume());
  const int total = sim.Count().total;
  double worst = 0.0, last_measured = 0.0;
  int measured = 0;
  while (sim.time() < 4.0 - 1e-9) {
    const StepReport r = sim.Step(4.0 - sim.time());
    ASSERT_EQ(r.counts.in_source + r.counts.in_target + r.counts.in_flight + r.counts.spilled, total);
    ASSERT_EQ(r.counts.in_solid, 0) << "t " << r.time;
    if (std::isnan(r.density_ratio)) continue;
    ++measured;
    last_measured = r.time;
    worst = std::max(worst, std::abs(1.0 / r.density_ratio - 1.0));
  }
  std::printf("largest volume drift %.2f %% over %d steps with a measurable interior, the last at %.2f s\n",
              100 * worst, measured, last_measured);
  // The whole pour until the cup is nearly empty, whatever the step's length: 185 steps to
  // 1.55 s at CFL 3 (0.41 %), 295 to 1.81 s at CFL 1 (0.51 %; session 31).
  EXPECT_GT(last_measured, 1.4);
  EXPECT_GT(measured, 100);
  EXPECT_LT(worst, 0.02);
}

}  // namespace
}  // namespace pourplan::fluid
