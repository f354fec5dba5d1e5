#pragma once
// Ipopt (coinor-libipopt-dev) as the outside reference for the planner: a QP backend for the
// tests (the same random QPs the interior-point and ADMM backends solve) and the whole
// planning problem as one NLP for the benchmark (exact first derivatives as the SQP sees
// them, a limited-memory quasi-Newton Hessian). Its own library target, linked by tests and
// bench only: the planner does not depend on Ipopt.

#include <Eigen/Core>
#include <memory>
#include <string>

#include "pourplan/planner/problem.h"
#include "pourplan/planner/qp_solver.h"

namespace pourplan::planner {

/// Ipopt on min 1/2 x^T P x + q^T x, l <= A x <= u (exact Hessian P).
std::unique_ptr<QpSolver> MakeIpoptQpSolver(double tolerance = 1e-9);

struct IpoptPlanSummary {
  std::string status;  ///< Ipopt's return status
  int iterations = 0;
  double seconds = 0.0;
  double cost = 0.0;       ///< the smooth costs at the end
  double violation = 0.0;  ///< largest constraint violation at the end [m]
  int constraints = 0;     ///< rows of the NLP
};

/// The planning problem from `*x` as one NLP: joint limits as bounds, velocity rows, one row
/// per (state, body, obstacle) pair, min(d, margin + check distance) >= margin, one landing
/// row per waypoint (the flow-scaled rule of the SQP; zero while a step does not pour). The
/// stream arc's clearance is left out. `*x` holds the result.
IpoptPlanSummary SolveWithIpopt(const PlanProblem& problem, Eigen::VectorXd* x, int max_iterations = 500,
                                double tolerance = 1e-4);

}  // namespace pourplan::planner
