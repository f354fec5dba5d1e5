#pragma once
/// \file
/// The trust-region SQP of the paper's Algorithm 1 (after TrajOpt's sco: Schulman et al.,
/// "Motion planning with sequential convex optimization and convex collision checking",
/// IJRR 2014): a penalty loop around SQP iterations; each iteration linearizes the collisions
/// and stream constraints at Q, updates the liquid P from Q (line Inner), builds the local
/// quadratic model of the merit (cost + soft constraint penalty), damps it (H + k I), solves
/// the QP and accepts or rejects the step on the ratio of the actual to the predicted merit
/// decrease; k follows Nielsen's rule (H. B. Nielsen, "Damping parameter in Marquardt's
/// method", IMM-REP-1999-05). The penalty (eta for L1; mu and lambda for the augmented
/// Lagrangian, Nocedal & Wright §17.3-17.4) grows while a constraint stays violated.
/// Deviation from the paper, as PLANNER-STYLE.md advises: the ratio test and k's update run
/// after every QP, not once per outer iteration.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "pourplan/planner/evaluation.h"
#include "pourplan/planner/problem.h"
#include "pourplan/planner/qp_solver.h"

namespace pourplan::planner {

struct SqpOptions {
  int max_iterations = 100;            ///< QP solves in all (accepted or not)
  int max_penalty_updates = 5;         ///< times the penalty may grow
  double initial_damping = 1e-4;       ///< k_0 relative to the largest diagonal entry of H (Nielsen's tau)
  double max_damping = 1e8;            ///< relative; past it the step is given up (stalled)
  double function_tolerance = 1e-3;    ///< converged when a step lowers the merit by less than this share
  double step_tolerance = 1e-5;        ///< ... or the step is smaller than this [rad, inf-norm]
  double constraint_tolerance = 1e-3;  ///< largest violation accepted as feasible [m]
  double initial_penalty = 300.0;      ///< L1 eta [1/m]
  double initial_al_penalty = 3e4;     ///< augmented Lagrangian mu [1/m^2]
  double penalty_increase = 10.0;
  QpOptions qp;
  /// When set, every evaluation holds this rollout as the liquid state P (EvaluationRequest::
  /// rollout_override): the ICAPS'16 variant, P from a full simulation per outer iteration.
  const std::vector<model::RolloutStep>* fixed_rollout = nullptr;
  /// Throws InputError naming the field when out of range.
  void Validate() const;
};

enum class SqpStatus {
  kConverged,       ///< the merit stopped falling and every constraint holds within tolerance
  kIterationLimit,  ///< max_iterations QP solves
  kInfeasible,      ///< converged with a constraint still violated at the largest penalty
  kUserStop,        ///< the callback asked to stop (Ctrl-C)
  kFailed,          ///< the QP failed at the first iteration (nothing usable)
};
const char* ToString(SqpStatus status);

/// One QP solve.
struct SqpIteration {
  int iteration = 0;
  double merit = 0.0;       ///< at the current point after this iteration
  double cost = 0.0;        ///< smooth costs there
  double violation = 0.0;   ///< largest constraint violation there [m]
  double damping = 0.0;     ///< k used for this QP (absolute)
  double gain_ratio = 0.0;  ///< actual / predicted merit decrease
  double predicted_decrease = 0.0, actual_decrease = 0.0;
  double step_norm = 0.0;  ///< ||dx||_inf [rad]
  bool accepted = false;
  double penalty = 0.0;  ///< eta or mu
  int qp_iterations = 0;
  double qp_seconds = 0.0;
  int constraints = 0;  ///< linearized constraints in the QP
};

struct ViolatedConstraint {
  std::string what;
  ConstraintKind kind = ConstraintKind::kCollision;
  double violation = 0.0;  ///< [m]
};

struct SqpSummary {
  SqpStatus status = SqpStatus::kFailed;
  std::string message;  ///< why it stopped, with the numbers
  std::vector<SqpIteration> iterations;
  double initial_merit = 0.0, final_merit = 0.0;
  double final_violation = 0.0;
  std::vector<ViolatedConstraint> violated;  ///< at the end
  int penalty_updates = 0;
  int evaluations = 0;
  double evaluation_seconds = 0.0, qp_seconds = 0.0, total_seconds = 0.0;
  TimingBreakdown timing;  ///< inside the evaluations
  std::string BriefReport() const;
  std::string FullReport() const;
  /// A trajectory came out that keeps the limits (it may still violate a constraint).
  bool IsSolutionUsable() const { return status != SqpStatus::kFailed; }
};

/// Return false to stop (the summary then says kUserStop).
using IterationCallback = std::function<bool(const SqpIteration&)>;

/// Runs the SQP from `*x` (size problem.num_variables()), leaving the result there.
SqpSummary SolveSqp(const PlanProblem& problem, Eigen::VectorXd* x, const SqpOptions& options, QpSolver& qp,
                    const IterationCallback& callback = {});

}  // namespace pourplan::planner
