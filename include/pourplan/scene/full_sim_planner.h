#pragma once
/// \file
/// The predecessor's planner (Pan, Manocha, ICAPS 2016), kept to measure the paper's headline
/// claim: the same trust-region SQP, but the liquid state P comes from the full simulator.
/// Each outer iteration simulates the current trajectory in full, holds that P (the volume in
/// the cup, the outflow speed, the flooded opening, step by step) fixed while the SQP
/// optimizes the motion ("streamlines fixed inside the inner loop"), and simulates again,
/// until P and the simulated quality stop changing. The reduced planner replaces every one of those
/// simulations with the reduced model's rollout.

#include <functional>
#include <string>
#include <vector>

#include "pourplan/planner/planner.h"
#include "pourplan/scene/plan_setup.h"
#include "pourplan/scene/validation.h"

namespace pourplan::scene {

struct FullSimPlanOptions {
  int max_outer_iterations = 4;  ///< simulations that update P, >= 1
  /// Converged when the simulated quality changes by less than this between outer iterations.
  double quality_tolerance = 0.01;
  /// ... and the simulated share of the fill in the cup changes by less than this at every
  /// time along the motion (P converged).
  double volume_tolerance = 0.02;
  ValidationOptions simulation;  ///< each outer iteration's full simulation (dx, settling)
  void Validate() const;
};

struct FullSimPlanResult {
  Eigen::VectorXd x;  ///< the best simulated iterate (planner::Waypoints layout)
  std::string seed;
  int outer_iterations = 0;
  int sqp_iterations = 0;
  double planning_seconds = 0.0;              ///< all of it: simulations and SQP
  double simulation_seconds = 0.0;            ///< of which the full simulations
  std::vector<double> quality_per_iteration;  ///< the simulated quality of each iterate
  bool converged = false;
  bool interrupted = false;
  std::string failure;          ///< a simulation blew up (its line); the run stopped there
  ValidationReport validation;  ///< the full simulation of x
};

/// The liquid state P along `x` as the simulation in `report` measured it: the model's
/// rollout steps with vol and poured from the simulated volume in the cup, v_out from the
/// simulated outflow speed, the flooded area and its centroid from the tables at the
/// simulated volume; no partials (P is held fixed).
std::vector<model::RolloutStep> RolloutFromSimulation(const planner::PlanProblem& problem,
                                                      const Eigen::VectorXd& x,
                                                      const ValidationReport& report);

/// A plan file's contents for trajectory x of `problem` (for ValidatePlan).
LoadedPlan PlanOf(const planner::PlanProblem& problem, const Eigen::VectorXd& x);

/// Plans `scene` the ICAPS'16 way from the reduced planner's first seed. `progress` (may be
/// empty) gets each simulation's steps; returning false stops (the result says interrupted).
FullSimPlanResult PlanWithFullSimulator(const Scene& scene, const PlanSetup& setup,
                                        const FullSimPlanOptions& options,
                                        const ValidationProgress& progress = {});

}  // namespace pourplan::scene
