#include "pourplan/scene/full_sim_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "pourplan/common/error.h"
#include "pourplan/planner/evaluation.h"
#include "pourplan/planner/sqp.h"

namespace pourplan::scene {
namespace {

// Linear interpolation of a series value at t (held outside its range).
template <typename Get>
double SeriesAt(const std::vector<ValidationSample>& s, double t, Get get) {
  if (s.empty()) return 0.0;
  if (t <= s.front().t) return get(s.front());
  if (t >= s.back().t) return get(s.back());
  const auto it =
      std::upper_bound(s.begin(), s.end(), t, [](double v, const ValidationSample& x) { return v < x.t; });
  const ValidationSample& b = *it;
  const ValidationSample& a = *(it - 1);
  const double f = (t - a.t) / std::max(b.t - a.t, 1e-12);
  return (1 - f) * get(a) + f * get(b);
}

}  // namespace

void FullSimPlanOptions::Validate() const {
  if (max_outer_iterations < 1 || max_outer_iterations > 50)
    throw InputError("full-simulator planner: max_outer_iterations: expected 1 .. 50, found " +
                     std::to_string(max_outer_iterations));
  if (!(quality_tolerance > 0 && quality_tolerance < 1))
    throw InputError("full-simulator planner: quality_tolerance: expected a share in (0, 1)");
  simulation.Validate();
}

LoadedPlan PlanOf(const planner::PlanProblem& problem, const Eigen::VectorXd& x) {
  LoadedPlan p;
  p.joint_names = problem.robot.DofNames();
  const auto q = planner::Waypoints(problem, x);
  for (std::size_t i = 0; i < q.size(); ++i) {
    p.times_s.push_back(static_cast<double>(i) * problem.dt());
    p.positions_rad.push_back(q[i]);
  }
  p.fill_m3 = problem.fill_m3;
  return p;
}

std::vector<model::RolloutStep> RolloutFromSimulation(const planner::PlanProblem& problem,
                                                      const Eigen::VectorXd& x,
                                                      const ValidationReport& report) {
  planner::EvaluationRequest quick;
  quick.gradients = false;
  quick.constraints = false;
  std::vector<model::RolloutStep> steps = planner::Evaluate(problem, x, quick).rollout;
  const double vol0 = std::min(problem.fill_m3, problem.tables.bounding_volume());
  const double dt = problem.dt();
  auto vol_at = [&](double t) {
    return vol0 * SeriesAt(report.series, t, [](const ValidationSample& s) { return s.simulated_in_source; });
  };
  for (std::size_t i = 0; i < steps.size(); ++i) {
    model::RolloutStep& s = steps[i];
    const double t1 = static_cast<double>(i) * dt, t0 = std::max(0.0, t1 - dt);
    s.vol_before = i == 0 ? vol0 : vol_at(t0);
    s.vol = i == 0 ? vol0 : vol_at(t1);
    s.poured = std::max(0.0, s.vol_before - s.vol);
    // The outflow speed measured over the step (the samples in it, by their own means).
    double sum = 0.0;
    int count = 0;
    for (const ValidationSample& v : report.series)
      if (v.t > t0 + 1e-9 && v.t <= t1 + 1e-9 && v.v_out > 0) {
        sum += v.v_out;
        ++count;
      }
    s.v_out = count > 0 ? sum / count : 0.0;
    const auto lookup = problem.tables.Lookup(s.theta_liquid, std::clamp(s.vol_before, 0.0, vol0));
    s.area = s.poured > 0 ? std::max(lookup.area_m2, s.area) : lookup.area_m2;
    s.exit = lookup.centroid_m;
    s.dh = lookup.dh_m;
    s.d_v_out_d_theta = 0.0;
    s.d_area_d_theta = 0.0;
    s.d_exit_d_theta.setZero();
    s.d_discharge_d_theta = 0.0;
  }
  return steps;
}

FullSimPlanResult PlanWithFullSimulator(const Scene& scene, const PlanSetup& setup,
                                        const FullSimPlanOptions& options,
                                        const ValidationProgress& progress) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  options.Validate();
  const planner::PlanProblem& problem = setup.problem;
  FullSimPlanResult r;
  const auto seed = planner::MakeSeed(problem, 0);
  if (!seed)
    throw InputError(scene.file.string() +
                     ": the full-simulator planner needs an IK seed, and none was found");
  r.seed = seed->name;
  r.x = seed->x;
  auto simulate = [&](const Eigen::VectorXd& x) {
    const auto t = Clock::now();
    ValidationReport rep = ValidatePlan(scene, PlanOf(problem, x), options.simulation, progress);
    r.simulation_seconds += std::chrono::duration<double>(Clock::now() - t).count();
    if (rep.stop == ValidationStop::kInterrupted) r.interrupted = true;
    if (rep.stop == ValidationStop::kFailed) {
      r.failure = rep.failure;
      r.interrupted = true;  // stops the outer loop
    }
    return rep;
  };
  ValidationReport current = simulate(r.x);
  r.quality_per_iteration.push_back(current.quality());
  // Every iterate is simulated in full, so the best one seen is known: it is the result (the
  // fixed-P inner loop can move the motion away from the simulated P it was given).
  Eigen::VectorXd best_x = r.x;
  ValidationReport best = current;
  planner::SqpOptions sqp = setup.planner.sqp;
  for (int outer = 1; outer <= options.max_outer_iterations && !r.interrupted; ++outer) {
    // The inner loop: the motion optimized with the simulated P held fixed.
    const std::vector<model::RolloutStep> fixed = RolloutFromSimulation(problem, r.x, current);
    sqp.fixed_rollout = &fixed;
    auto qp = planner::MakeDefaultQpSolver(sqp.qp);
    const planner::SqpSummary summary = planner::SolveSqp(problem, &r.x, sqp, *qp);
    r.sqp_iterations += static_cast<int>(summary.iterations.size());
    r.outer_iterations = outer;
    // The outer loop: P again from a full simulation of the new motion.
    const ValidationReport before = current;
    current = simulate(r.x);
    r.quality_per_iteration.push_back(current.quality());
    if (current.quality() > best.quality()) {
      best = current;
      best_x = r.x;
    }
    // Converged when P itself stopped changing (the volume in the cup along the motion, both
    // sampled on the same clock) and with it the quality.
    double change = 0.0;
    for (std::size_t k = 0; k < std::min(before.series.size(), current.series.size()); ++k)
      change = std::max(
          change, std::abs(before.series[k].simulated_in_source - current.series[k].simulated_in_source));
    if (std::abs(current.quality() - before.quality()) < options.quality_tolerance &&
        change < options.volume_tolerance) {
      r.converged = true;
      break;
    }
  }
  r.x = best_x;
  r.validation = best;
  r.planning_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return r;
}

}  // namespace pourplan::scene
