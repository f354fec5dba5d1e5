// The simulator's convergence benchmark (issue: full simulator): a 300 ml cylinder pour,
// tilted 0 -> 120 deg about the lip over 3 s and held 1 s, into the built-in bowl below the
// lip, at several cell sizes (and, as measured levers, a larger CFL number with plain,
// reflected, predicted or legacy-blend steps). Reports steps, ms per step, each stage's share of the
// step's wall time, the mean pressure iterations, wall time, and the final fractions (left
// in the cup, in the bowl, elsewhere). Run: make bench-sim (writes
// bench/results/simulator.json). Slow: about 40 minutes.

#include <benchmark/benchmark.h>

#include <chrono>

#include "pourplan/common/math.h"
#include "pourplan/fluid/simulator.h"
#include "pourplan/fluid/tilt_motion.h"
#include "pourplan/scene/container_file.h"

namespace {
using namespace pourplan;

void BM_CylinderPour(benchmark::State& state) {
  const double dx = static_cast<double>(state.range(0)) * 1e-4;
  const double cfl = static_cast<double>(state.range(1)) * 0.1;
  const bool reflection = state.range(2) == 1, predictor = state.range(2) == 2,
             legacy_blend = state.range(2) == 3, own_side = state.range(2) != 4;
  const unsigned seed = static_cast<unsigned>(state.range(3));
  const double outliers = static_cast<double>(state.range(4)) * 1e-4;
  const geometry::Container c = scene::LoadContainerArgument("cylinder");
  const geometry::Container bowl = scene::LoadContainerArgument("bowl");
  for (auto _ : state) {
    const fluid::TiltMotion motion = fluid::MakeTiltMotion(c, DegToRad(120), 3.0, fluid::TiltPivot::kLip, dx);
    // The bowl's rim 2 cm below the cup's base, its axis 2 cm beyond the lip (x = 0.04 m).
    const Eigen::Isometry3d bowl_pose(Eigen::Translation3d(0.06, 0.0, -0.02 - bowl.height()));
    auto target =
        std::make_shared<fluid::ContainerSolid>("bowl", bowl, fluid::PoseTrajectory::Constant(bowl_pose));
    Eigen::AlignedBox3d domain = motion.domain;
    const double rb = bowl.max_outer_radius() + 3 * dx;
    domain.extend(bowl_pose * Eigen::Vector3d(-rb, -rb, -bowl.spec().base_thickness - 3 * dx));
    domain.extend(bowl_pose * Eigen::Vector3d(rb, rb, bowl.height()));
    fluid::SimulatorOptions o;
    o.dx = dx;
    o.cfl = cfl;
    o.reflection = reflection;
    o.pressure_predictor = predictor;
    o.flip_blend_per_step = legacy_blend;
    o.own_side_liquid = o.edge_faces = own_side;
    o.seed = seed;
    o.cfl_outliers = outliers;
    fluid::Simulator sim(o, domain, std::make_shared<fluid::ContainerSolid>("cup", c, motion.trajectory),
                         target, {});
    const double seeded = sim.FillSource(300e-6);
    int steps = 0;
    long long pcg = 0;
    double advect = 0, solids = 0, transfer = 0, pressure = 0, correct = 0, wall = 0;
    fluid::StepReport r;
    while (sim.time() < 4.0 - 1e-9) {
      const auto t0 = std::chrono::steady_clock::now();
      r = sim.Step(4.0 - sim.time());
      wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ++steps;
      pcg += r.pressure_iterations;
      advect += r.seconds_advect;
      solids += r.seconds_solids;
      transfer += r.seconds_transfer;
      pressure += r.seconds_pressure;
      correct += r.seconds_correct;
    }
    state.counters["cfl"] = cfl;
    state.counters["reflection"] = reflection;
    state.counters["pressure_predictor"] = predictor;
    state.counters["legacy_blend"] = legacy_blend;
    state.counters["own_side_liquid"] = own_side;
    state.counters["seed"] = seed;
    state.counters["cfl_outliers"] = outliers;
    state.counters["steps"] = steps;
    state.counters["particles"] = r.counts.total;
    state.counters["seeded_ml"] = seeded * 1e6;
    state.counters["ms_per_step"] = 1e3 * wall / steps;
    state.counters["pcg_iterations_per_step"] = static_cast<double>(pcg) / steps;
    state.counters["advect_share"] = advect / wall;
    state.counters["solids_share"] = solids / wall;
    state.counters["transfer_share"] = transfer / wall;
    state.counters["pressure_share"] = pressure / wall;
    state.counters["correct_share"] = correct / wall;
    state.counters["other_share"] = (wall - advect - solids - transfer - pressure - correct) / wall;
    state.counters["left_in_source"] = static_cast<double>(r.counts.in_source) / r.counts.total;
    state.counters["in_target"] = static_cast<double>(r.counts.in_target) / r.counts.total;
    state.counters["spilled_or_in_flight"] =
        static_cast<double>(r.counts.spilled + r.counts.in_flight) / r.counts.total;
    state.counters["in_solid"] = r.counts.in_solid;
  }
}
// dx in units of 0.1 mm (5, 4 and 2.5 mm; the last takes minutes), the CFL number in
// tenths, the step (0 plain, 1 advection-reflection, 2 the pressure predictor, 3 plain with
// the legacy FLIP blend, the same share per step whatever its length, 4 plain with the walls
// as before session 31: SimulatorOptions::own_side_liquid and edge_faces off; every other
// row has them, the default since session 31), the particles'
// jitter seed and the share of the fastest particles the step does not follow in units of
// 1e-4 (SimulatorOptions::cfl_outliers): CFL 1 with plain steps (the default until
// session 31), the plain steps with the fastest 0.1 % set aside at CFL 1 and 3, then CFL 3
// with plain, reflected, predicted and legacy-blend steps at 5 and 2.5 mm (levers measured,
// not the default: docs/fluid.md), the plain CFL 3 row at 2.5 mm with two more seeds (one
// seed moves a 2.5 mm run by about a point), the walls as before session 31 at CFL 1 and 3,
// and the default since session 32, CFL 4, at 5 and 2.5 mm (three seeds), and CFL 5 at
// 2.5 mm.
BENCHMARK(BM_CylinderPour)
    ->Args({50, 10, 0, 1, 0})
    ->Args({40, 10, 0, 1, 0})
    ->Args({25, 10, 0, 1, 0})
    ->Args({50, 10, 0, 1, 10})
    ->Args({50, 30, 0, 1, 10})
    ->Args({25, 10, 0, 1, 10})
    ->Args({25, 30, 0, 1, 10})
    ->Args({50, 30, 0, 1, 0})
    ->Args({25, 30, 0, 1, 0})
    ->Args({25, 30, 0, 2, 0})
    ->Args({25, 30, 0, 3, 0})
    ->Args({50, 30, 3, 1, 0})
    ->Args({25, 30, 3, 1, 0})
    ->Args({50, 30, 1, 1, 0})
    ->Args({25, 30, 1, 1, 0})
    ->Args({50, 30, 2, 1, 0})
    ->Args({25, 30, 2, 1, 0})
    ->Args({50, 10, 4, 1, 0})
    ->Args({50, 30, 4, 1, 0})
    ->Args({25, 10, 4, 1, 0})
    ->Args({25, 30, 4, 1, 0})
    ->Args({50, 40, 0, 1, 0})
    ->Args({25, 40, 0, 1, 0})
    ->Args({25, 40, 0, 2, 0})
    ->Args({25, 40, 0, 3, 0})
    ->Args({25, 50, 0, 1, 0})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
