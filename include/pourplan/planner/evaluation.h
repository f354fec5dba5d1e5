#pragma once
/// \file
/// One evaluation of a trajectory (the mutable half of the Model / Data split): forward
/// kinematics at every waypoint, the liquid rolled out by the reduced model, every pouring
/// step's predicted stream, the costs with their gradients and Gauss-Newton Hessians, and the
/// linearized constraints (collisions at waypoints and sub-steps, stream clearance, landing
/// inside the target's rim). Formulas in docs/planner.md.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>
#include <vector>

#include "pourplan/model/reduced_model.h"
#include "pourplan/planner/problem.h"
#include "pourplan/robot/kinematics.h"

namespace pourplan::planner {

/// The waypoints q_0 .. q_{N-1} from the unknowns x = [q_1; ..; q_{N-1}].
std::vector<Eigen::VectorXd> Waypoints(const PlanProblem& problem, const Eigen::VectorXd& x);
/// The unknowns from waypoints q_1 .. q_{N-1} (q_0 is dropped).
Eigen::VectorXd Unknowns(const std::vector<Eigen::VectorXd>& waypoints);

/// A step's predicted stream (paper Eq. CurveC and the Appendix): it leaves at E with
/// velocity V and falls to the target opening's height at time t.
struct StreamPrediction {
  bool pouring = false;  ///< this step pours more than options.pouring_share of the fill
  Eigen::Vector3d exit = Eigen::Vector3d::Zero();  ///< E, world [m]
  /// D: the lip's lowest point on its outer edge, world [m], where a slow stream drips from.
  Eigen::Vector3d drip = Eigen::Vector3d::Zero();
  /// Below 90 deg: where the film running back down the cup's outside lands at the opening's
  /// height (options.film_speed_m_s), world [m].
  bool film = false;
  Eigen::Vector3d film_landing = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< V, world [m/s]
  double time = 0.0;     ///< t: the later root at the opening's height (or the apex) [s]
  bool reaches = false;  ///< the arc reaches the opening's height (else t is the apex)
  Eigen::Vector3d landing = Eigen::Vector3d::Zero();  ///< C(t) [m]
  Eigen::Vector3d miss = Eigen::Vector3d::Zero();     ///< C(t) - O_T [m]
  bool inside = false;                                ///< lands within the opening's radius
  double weight = 0.0;  ///< A_i or the step's poured volume (options.stream_weighting)
  /// Partials with respect to this waypoint's q (P fixed): 3 x num_dofs each.
  Eigen::Matrix3Xd d_exit, d_drip, d_film, d_velocity, d_miss;
  Eigen::RowVectorXd d_time, d_weight;
};

enum class ConstraintKind { kCollision, kStreamClearance, kLanding };
const char* ToString(ConstraintKind kind);

/// A constraint c(x) >= 0 linearized at the evaluation point: c + grad^T (x' - x).
struct LinearConstraint {
  ConstraintKind kind = ConstraintKind::kCollision;
  double value = 0.0;  ///< c [m]
  /// Waypoints (1 .. N-1) the constraint depends on and the gradient blocks (num_dofs each).
  int waypoint_a = -1, waypoint_b = -1;
  Eigen::VectorXd grad_a, grad_b;
  /// Identifies the constraint across iterations (augmented Lagrangian multipliers):
  /// state, sub-step, body and obstacle.
  long long key = 0;
  std::string what;  ///< "panda_link5 / block at waypoint 40" (for reports)
};

struct CostValues {
  double smoothness = 0.0, stream = 0.0, goal = 0.0, amount = 0.0, stop = 0.0;
  double Total() const { return smoothness + stream + goal + amount + stop; }
};

/// Where an evaluation's time went [s].
struct TimingBreakdown {
  double kinematics = 0.0, rollout = 0.0, costs = 0.0, collision = 0.0, stream = 0.0;
  double Total() const { return kinematics + rollout + costs + collision + stream; }
  void Add(const TimingBreakdown& o) {
    kinematics += o.kinematics;
    rollout += o.rollout;
    costs += o.costs;
    collision += o.collision;
    stream += o.stream;
  }
};

struct Evaluation {
  std::vector<Eigen::VectorXd> q;          ///< N waypoints
  std::vector<robot::ContainerTilt> tilt;  ///< per waypoint (the cup's pose, theta, phi)
  /// Per rollout step: N (step i ends at waypoint i), then hold_steps() with the cup held at
  /// the last waypoint's pose (PlanProblem::WaypointOf maps a step to its waypoint).
  std::vector<model::RolloutStep> rollout;
  std::vector<Eigen::Vector2d> pivot;         ///< the point each step turns about, container frame
  std::vector<StreamPrediction> streams;      ///< per rollout step
  std::vector<LinearConstraint> constraints;  ///< all with c < margin band (see options)
  CostValues costs;
  double poured_m3 = 0.0;               ///< vol0 - the volume left after the hold
  double poured_after_motion_m3 = 0.0;  ///< of it, poured while the cup is held after the motion
  double into_target_m3 = 0.0;          ///< poured by steps whose stream lands inside the opening
  double theta_stop = 0.0;              ///< kAmount: the tilt the cup must end below [rad]
  /// kAmount with gradients: d poured / d q_i [m^3/rad] per waypoint that moves it.
  std::vector<std::pair<int, Eigen::VectorXd>> d_poured_d_q;
  double min_clearance_m = 0.0;  ///< smallest signed distance over waypoints and sub-steps (cutoff-limited)
  double max_velocity_ratio = 0.0;  ///< largest |dq| / (v_max dt)
  double max_joint_excess = 0.0;    ///< largest excursion beyond a joint limit [rad]
  /// With gradients: the smooth costs' gradient and Gauss-Newton Hessian over x.
  Eigen::VectorXd gradient;
  Eigen::SparseMatrix<double> hessian;
  TimingBreakdown timing;
};

struct EvaluationRequest {
  bool gradients = true;  ///< gradient, Hessian and constraint gradients
  bool constraints = true;
  /// States checked between two waypoints (-1: the problem's collision_substeps).
  int collision_substeps = -1;
  /// Pairs up to this far are reported in min_clearance_m [m] (0: margin + check distance).
  double clearance_cutoff_m = 0.0;
  /// Holds each step's turning pivot (one per waypoint) instead of computing it from the
  /// motion: the gradients treat the pivot as part of the fixed liquid state P.
  const std::vector<Eigen::Vector2d>* pivot_override = nullptr;
  /// Holds the liquid's whole rollout (N + hold_steps() steps) instead of the reduced model's:
  /// the liquid state P given from outside, as the ICAPS'16 planner takes it from a full
  /// simulation. Streams, costs and constraints use it; nothing in it depends on x (its
  /// partials are taken as zero).
  const std::vector<model::RolloutStep>* rollout_override = nullptr;
};

/// Evaluates the trajectory x (size problem.num_variables()).
Evaluation Evaluate(const PlanProblem& problem, const Eigen::VectorXd& x,
                    const EvaluationRequest& request = {});

/// The smooth costs only, from a rollout (for finite-difference tests of the gradients).
CostValues SmoothCosts(const PlanProblem& problem, const Eigen::VectorXd& x);

}  // namespace pourplan::planner
