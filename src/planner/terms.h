#pragma once
// The planner's terms, private to the module: each adds its value, gradient and
// Gauss-Newton Hessian (or its linearized constraints) to an evaluation. docs/planner.md
// gives each formula and its derivation.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "pourplan/planner/evaluation.h"

namespace pourplan::planner {

/// Sums costs, gradients and Hessian blocks over the unknowns x = [q_1; ..; q_{N-1}]
/// (waypoint 0 is fixed and dropped).
class CostAccumulator {
 public:
  CostAccumulator(const PlanProblem& problem, bool gradients);
  bool gradients() const { return gradients_; }
  /// Adds g to the gradient of waypoint i's block (nothing for i = 0).
  void AddGradient(int waypoint, const Eigen::VectorXd& g);
  /// Adds the block H to the Hessian at (waypoint a, waypoint b) (and nothing for 0).
  void AddHessian(int a, int b, const Eigen::MatrixXd& H);
  /// Adds diag(d) at (waypoint a, waypoint b).
  void AddHessianDiagonal(int a, int b, const Eigen::VectorXd& d);
  Eigen::SparseMatrix<double> Hessian() const;

  CostValues costs;
  Eigen::VectorXd gradient;

 private:
  int dofs_ = 0, n_ = 0;
  bool gradients_ = true;
  std::vector<Eigen::Triplet<double>> triplets_;
};

/// The stream of a step (paper Eq. CurveC, the Appendix).
StreamPrediction PredictStream(const PlanProblem& problem, const model::RolloutStep& step,
                               const robot::ContainerTilt& tilt, const Eigen::Matrix3Xd& cup_jacobian,
                               bool gradients);

void AddSmoothness(const PlanProblem& problem, const Evaluation& ev, CostAccumulator* acc);
void AddStreamObjective(const PlanProblem& problem, const Evaluation& ev, CostAccumulator* acc);
void AddGoal(const PlanProblem& problem, const Evaluation& ev, CostAccumulator* acc);
void AddAmount(const PlanProblem& problem, Evaluation& ev, const std::vector<double>& theta,
               CostAccumulator* acc);
void AddStop(const PlanProblem& problem, Evaluation& ev, CostAccumulator* acc);

/// The tilt below which `vol` [m^3] stays in the cup (capacity(theta) >= vol), [rad].
double HoldingTilt(const geometry::ContainerTables& tables, double vol);

void AddCollisionConstraints(const PlanProblem& problem, Evaluation& ev,
                             const std::vector<robot::KinematicsData>& kin, const EvaluationRequest& request,
                             std::vector<LinearConstraint>* out);
void AddStreamConstraints(const PlanProblem& problem, const Evaluation& ev,
                          std::vector<LinearConstraint>* out);

}  // namespace pourplan::planner
