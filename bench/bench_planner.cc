// The planner on the demo scene (around the block) and on the same scene without the block:
// planning time (median of 5), SQP iterations, time per QP, where an evaluation's time goes,
// at N = 50, 100, 200, 400 waypoints; one core (seeds run one after another).
// Beside it, the same problem given whole to Ipopt from the same seeds (BM_SeedIpopt vs BM_SeedSqp).
// Target (issue: The planner): <= 0.5 s median at N = 100, 7 DOF, one core; time about linear in N.
// Run: make bench  (writes bench/results/planner.json)

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>

#include "ipopt_solvers.h"
#include "pourplan/planner/evaluation.h"
#include "pourplan/planner/planner.h"
#include "pourplan/scene/container_file.h"
#include "pourplan/scene/plan_setup.h"
#include "pourplan/scene/scene.h"

namespace {
using namespace pourplan;

// One setup per (scene, N): the tables are built once, outside the timing.
scene::PlanSetup& Setup(bool block, int waypoints) {
  static std::map<std::pair<bool, int>, std::unique_ptr<scene::PlanSetup>> cache;
  auto& slot = cache[{block, waypoints}];
  if (!slot) {
    scene::Scene s = scene::LoadSceneFile(scene::DataDir() / "scenes" / "demo.yaml");
    if (!block) s.obstacles.clear();
    s.planner.waypoints = waypoints;
    slot = std::make_unique<scene::PlanSetup>(scene::BuildPlanSetup(s));
  }
  return *slot;
}

void Plan(benchmark::State& state, bool block) {
  const int n = static_cast<int>(state.range(0));
  scene::PlanSetup& setup = Setup(block, n);
  planner::PlanResult last;
  for (auto _ : state) {
    last = planner::Plan(setup.problem, setup.planner);
    benchmark::DoNotOptimize(last.x.data());
  }
  // Over every seed's SQP run.
  double qp = 0.0, eval = 0.0, total = 0.0;
  int iterations = 0, qps = 0;
  planner::TimingBreakdown t;
  for (const auto& s : last.seeds) {
    qp += s.summary.qp_seconds;
    eval += s.summary.evaluation_seconds;
    total += s.summary.total_seconds;
    iterations += static_cast<int>(s.summary.iterations.size());
    qps += static_cast<int>(s.summary.iterations.size());
    t.Add(s.summary.timing);
  }
  state.counters["planning_s"] = last.planning_seconds;
  state.counters["sqp_iterations"] = iterations;
  state.counters["seeds"] = static_cast<double>(last.seeds.size());
  state.counters["ms_per_qp"] = qps > 0 ? 1e3 * qp / qps : 0.0;
  state.counters["share_qp"] = total > 0 ? qp / total : 0.0;
  state.counters["share_kinematics"] = total > 0 ? t.kinematics / total : 0.0;
  state.counters["share_collision"] = total > 0 ? (t.collision + t.stream) / total : 0.0;
  state.counters["share_rollout"] = total > 0 ? t.rollout / total : 0.0;
  state.counters["share_costs"] = total > 0 ? t.costs / total : 0.0;
  state.counters["converged"] = last.summary.status == planner::SqpStatus::kConverged ? 1.0 : 0.0;
  state.counters["violation_mm"] = last.summary.final_violation * 1e3;
  state.counters["predicted_in_target"] = last.evaluation.into_target_m3 / setup.problem.fill_m3;
  state.counters["min_clearance_mm"] = last.evaluation.min_clearance_m * 1e3;
}

// The same problem given whole to Ipopt (limited-memory quasi-Newton, our exact first
// derivatives, every (state, body, obstacle) pair a row), from the same seed as the SQP's
// run beside it: seeds 0 and 1, the first two IK seeds (planner::MakeSeed).
void Ipopt(benchmark::State& state, bool sqp) {
  const int seed = static_cast<int>(state.range(0));
  scene::PlanSetup& setup = Setup(true, 100);
  const Eigen::VectorXd x0 = planner::MakeSeed(setup.problem, seed)->x;
  double cost = 0.0, violation = 0.0, poured = 0.0, into = 0.0;
  int iterations = 0;
  for (auto _ : state) {
    Eigen::VectorXd x = x0;
    if (sqp) {
      auto qp = planner::MakeDefaultQpSolver();
      const auto s = planner::SolveSqp(setup.problem, &x, setup.planner.sqp, *qp);
      iterations = static_cast<int>(s.iterations.size());
      violation = s.final_violation;
    } else {
      const auto s = planner::SolveWithIpopt(setup.problem, &x);
      iterations = s.iterations;
      violation = s.violation;
    }
    planner::EvaluationRequest r;
    r.gradients = false;
    r.constraints = false;
    const auto ev = planner::Evaluate(setup.problem, x, r);
    cost = ev.costs.Total();
    poured = ev.poured_m3;
    into = ev.into_target_m3;
  }
  state.counters["cost"] = cost;
  state.counters["violation_mm"] = violation * 1e3;
  state.counters["iterations"] = iterations;
  state.counters["predicted_in_target"] = into / setup.problem.fill_m3;
  state.counters["poured_share"] = poured / setup.problem.fill_m3;
}

void BM_PlanDemoBlock(benchmark::State& state) {
  Plan(state, true);
}
void BM_SeedSqp(benchmark::State& state) {
  Ipopt(state, true);
}
void BM_SeedIpopt(benchmark::State& state) {
  Ipopt(state, false);
}
void BM_PlanFree(benchmark::State& state) {
  Plan(state, false);
}

}  // namespace

BENCHMARK(BM_PlanDemoBlock)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Arg(400)
    ->Iterations(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_PlanFree)
    ->Arg(100)
    ->Iterations(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK(BM_SeedSqp)
    ->Arg(0)
    ->Arg(1)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_SeedIpopt)
    ->Arg(0)
    ->Arg(1)
    ->Iterations(1)
    ->Repetitions(1)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
