// One evaluation of a trajectory: kinematics, the liquid's rollout, the streams, the costs
// with gradients and Gauss-Newton Hessians, and the linearized constraints (docs/planner.md).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "pourplan/common/error.h"
#include "pourplan/common/math.h"
#include "pourplan/planner/evaluation.h"
#include "terms.h"

namespace pourplan::planner {

const char* ToString(ConstraintKind kind) {
  switch (kind) {
    case ConstraintKind::kCollision: return "collision";
    case ConstraintKind::kStreamClearance: return "stream_clearance";
    case ConstraintKind::kLanding: return "landing";
  }
  return "unknown";
}

std::vector<Eigen::VectorXd> Waypoints(const PlanProblem& problem, const Eigen::VectorXd& x) {
  const int n = problem.num_waypoints(), dofs = problem.num_dofs();
  POURPLAN_DEMAND(x.size() == problem.num_variables());
  std::vector<Eigen::VectorXd> q(static_cast<std::size_t>(n));
  q[0] = problem.q_start;
  for (int i = 1; i < n; ++i) q[static_cast<std::size_t>(i)] = x.segment((i - 1) * dofs, dofs);
  return q;
}

Eigen::VectorXd Unknowns(const std::vector<Eigen::VectorXd>& waypoints) {
  POURPLAN_DEMAND(waypoints.size() >= 2);
  const auto dofs = waypoints[0].size();
  Eigen::VectorXd x(static_cast<Eigen::Index>(waypoints.size() - 1) * dofs);
  for (std::size_t i = 1; i < waypoints.size(); ++i)
    x.segment(static_cast<Eigen::Index>(i - 1) * dofs, dofs) = waypoints[i];
  return x;
}

namespace {

// The point the container turns about over the step from pose a to pose b, in the
// container's [x, z] (x towards the lowest lip point at b's tilt, z along its axis): the
// point of the instantaneous screw axis nearest the container origin.
Eigen::Vector2d TurnPivot(const robot::ContainerTilt& a, const robot::ContainerTilt& b, double dt) {
  const Eigen::AngleAxisd turn(b.pose.linear() * a.pose.linear().transpose());
  const Eigen::Vector3d omega = turn.axis() * turn.angle() / dt;
  const Eigen::Vector3d v = (b.pose.translation() - a.pose.translation()) / dt;
  const double w2 = omega.squaredNorm();
  if (w2 < 1e-10) return Eigen::Vector2d::Zero();
  Eigen::Vector3d r = omega.cross(v) / w2;
  const double reach = 1.0;  // a pivot farther than 1 m is a translation, not a turn
  if (r.norm() > reach) r *= reach / r.norm();
  const double c = std::cos(b.theta), s = std::sin(b.theta);
  const Eigen::Vector3d lip_dir(c * std::cos(b.phi), c * std::sin(b.phi), -s);
  return {r.dot(lip_dir), r.dot(b.axis)};
}

}  // namespace

Evaluation Evaluate(const PlanProblem& problem, const Eigen::VectorXd& x, const EvaluationRequest& request) {
  const PlanOptions& o = problem.options;
  const int n = problem.num_waypoints();
  const double dt = problem.dt();
  Evaluation ev;
  ev.q = Waypoints(problem, x);
  const auto N = static_cast<std::size_t>(n);
  using Clock = std::chrono::steady_clock;
  auto since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  auto t0 = Clock::now();

  // Kinematics at every waypoint: the cup's pose, tilt and the Jacobian of its origin.
  std::vector<robot::KinematicsData> kin(N);
  std::vector<Eigen::Matrix3Xd> cup_jacobian(N);
  ev.tilt.resize(N);
  for (std::size_t i = 0; i < N; ++i) {
    robot::ForwardKinematics(problem.robot, ev.q[i], kin[i], problem.base_pose);
    ev.tilt[i] = robot::ComputeContainerTilt(problem.robot, kin[i], problem.ee_link, problem.grasp);
    if (request.gradients)
      cup_jacobian[i] =
          robot::PointJacobian(problem.robot, kin[i], problem.ee_link, ev.tilt[i].pose.translation());
  }

  ev.timing.kinematics = since(t0);
  t0 = Clock::now();
  // The liquid (the paper's line Inner): Eq. Pred along theta_0 .. theta_{N-1}, each step
  // turning about the point the cup really turns about.
  // Then the hold after the motion: the cup at rest at its last pose.
  const std::size_t steps = N + static_cast<std::size_t>(problem.hold_steps());
  std::vector<double> theta(steps);
  ev.pivot.assign(steps, Eigen::Vector2d::Zero());
  for (std::size_t i = 0; i < steps; ++i)
    theta[i] = ev.tilt[static_cast<std::size_t>(problem.WaypointOf(i))].theta;
  if (request.pivot_override != nullptr) {
    POURPLAN_DEMAND(request.pivot_override->size() == steps);
    ev.pivot = *request.pivot_override;
  } else {
    for (std::size_t i = 1; i < N; ++i) ev.pivot[i] = TurnPivot(ev.tilt[i - 1], ev.tilt[i], dt);
  }
  const double vol0 = std::min(problem.fill_m3, problem.tables.bounding_volume());
  if (request.rollout_override != nullptr) {
    POURPLAN_DEMAND(request.rollout_override->size() == steps);
    ev.rollout = *request.rollout_override;
  } else {
    ev.rollout = model::Rollout(problem.tables, problem.model, theta, dt, vol0, ev.pivot);
  }
  ev.poured_m3 = vol0 - ev.rollout.back().vol;
  ev.poured_after_motion_m3 = ev.rollout[N - 1].vol - ev.rollout.back().vol;

  ev.timing.rollout = since(t0);
  t0 = Clock::now();
  // Streams.
  ev.streams.resize(steps);
  for (std::size_t i = 1; i < steps; ++i) {
    const auto w = static_cast<std::size_t>(problem.WaypointOf(i));
    ev.streams[i] = PredictStream(problem, ev.rollout[i], ev.tilt[w], cup_jacobian[w], request.gradients);
    if (ev.streams[i].inside) ev.into_target_m3 += ev.rollout[i].poured;
  }

  // Limits as measured (the QP keeps them; reported in the plan).
  const Eigen::VectorXd lo = problem.robot.LowerLimits(), hi = problem.robot.UpperLimits();
  const Eigen::VectorXd vmax = problem.robot.VelocityLimits();
  for (std::size_t i = 0; i < N; ++i) {
    ev.max_joint_excess =
        std::max({ev.max_joint_excess, (lo - ev.q[i]).maxCoeff(), (ev.q[i] - hi).maxCoeff()});
    if (i > 0) {
      const Eigen::VectorXd ratio = (ev.q[i] - ev.q[i - 1]).cwiseAbs().cwiseQuotient(vmax * dt);
      ev.max_velocity_ratio = std::max(ev.max_velocity_ratio, ratio.maxCoeff());
    }
  }

  // Costs, their gradients and Gauss-Newton Hessians.
  CostAccumulator acc(problem, request.gradients);
  AddSmoothness(problem, ev, &acc);
  AddStreamObjective(problem, ev, &acc);
  if (o.goal == GoalMode::kPaper) {
    AddGoal(problem, ev, &acc);
  } else {
    AddAmount(problem, ev, theta, &acc);
    AddStop(problem, ev, &acc);
  }
  ev.costs = acc.costs;
  if (request.gradients) {
    ev.gradient = acc.gradient;
    ev.hessian = acc.Hessian();
  }
  ev.timing.costs = since(t0);

  // Constraints: collisions at waypoints and sub-steps, the streams' clearance and landing.
  ev.min_clearance_m = std::numeric_limits<double>::infinity();
  if (request.constraints) {
    t0 = Clock::now();
    AddCollisionConstraints(problem, ev, kin, request, &ev.constraints);
    ev.timing.collision = since(t0);
    t0 = Clock::now();
    if (o.stream_clearance) AddStreamConstraints(problem, ev, &ev.constraints);
    ev.timing.stream = since(t0);
  }
  return ev;
}

CostValues SmoothCosts(const PlanProblem& problem, const Eigen::VectorXd& x) {
  EvaluationRequest r;
  r.gradients = false;
  r.constraints = false;
  return Evaluate(problem, x, r).costs;
}

}  // namespace pourplan::planner
