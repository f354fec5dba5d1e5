// The planner's cost terms and constraints (docs/planner.md gives every formula).

#include "terms.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "pourplan/common/error.h"
#include "pourplan/common/math.h"

namespace pourplan::planner {

CostAccumulator::CostAccumulator(const PlanProblem& problem, bool gradients)
    : dofs_(problem.num_dofs()), n_(problem.num_variables()), gradients_(gradients) {
  if (gradients_) gradient = Eigen::VectorXd::Zero(n_);
}

void CostAccumulator::AddGradient(int waypoint, const Eigen::VectorXd& g) {
  if (waypoint <= 0) return;
  gradient.segment((waypoint - 1) * dofs_, dofs_) += g;
}

void CostAccumulator::AddHessian(int a, int b, const Eigen::MatrixXd& H) {
  if (a <= 0 || b <= 0) return;
  for (int r = 0; r < dofs_; ++r)
    for (int c = 0; c < dofs_; ++c)
      if (H(r, c) != 0.0) triplets_.emplace_back((a - 1) * dofs_ + r, (b - 1) * dofs_ + c, H(r, c));
}

void CostAccumulator::AddHessianDiagonal(int a, int b, const Eigen::VectorXd& d) {
  if (a <= 0 || b <= 0) return;
  for (int r = 0; r < dofs_; ++r)
    if (d[r] != 0.0) triplets_.emplace_back((a - 1) * dofs_ + r, (b - 1) * dofs_ + r, d[r]);
}

Eigen::SparseMatrix<double> CostAccumulator::Hessian() const {
  Eigen::SparseMatrix<double> H(n_, n_);
  H.setFromTriplets(triplets_.begin(), triplets_.end());
  return H;
}

// ---------------------------------------------------------------------------------------
// C_reg = w_reg / 2 sum_{i=0}^{N-1} sum_j w_j (q_{i-1} - 2 q_i + q_{i+1})_j^2, with the ghost
// waypoints q_{-1} = q_0 and q_N = q_{N-1}: the arm starts and ends at rest.
void AddSmoothness(const PlanProblem& problem, const Evaluation& ev, CostAccumulator* acc) {
  const int n = problem.num_waypoints(), dofs = problem.num_dofs();
  const PlanOptions& o = problem.options;
  Eigen::VectorXd w = Eigen::VectorXd::Ones(dofs);
  if (!o.joint_weights.empty()) w = Eigen::Map<const Eigen::VectorXd>(o.joint_weights.data(), dofs);
  w *= o.smoothness_weight;
  for (int i = 0; i < n; ++i) {
    // The stencil: (waypoint, coefficient) pairs.
    std::vector<std::pair<int, double>> s;
    if (i == 0) {
      s = {{0, -1.0}, {1, 1.0}};
    } else if (i == n - 1) {
      s = {{n - 2, 1.0}, {n - 1, -1.0}};
    } else {
      s = {{i - 1, 1.0}, {i, -2.0}, {i + 1, 1.0}};
    }
    Eigen::VectorXd r = Eigen::VectorXd::Zero(dofs);
    for (const auto& [k, c] : s) r += c * ev.q[static_cast<std::size_t>(k)];
    acc->costs.smoothness += 0.5 * r.dot(w.cwiseProduct(r));
    if (!acc->gradients()) continue;
    for (const auto& [k, c] : s) {
      acc->AddGradient(k, c * w.cwiseProduct(r));
      for (const auto& [l, d] : s) acc->AddHessianDiagonal(k, l, (c * d) * w);
    }
  }
}

// ---------------------------------------------------------------------------------------
// The stream (Appendix): E = p_S + Rz(phi) e, V = v Rz(phi) (sin th', 0, cos th'),
// th' = max(theta, pi/2); it reaches the opening's height z_T at the later root of
// E_z + V_z t - g t^2 / 2 = z_T.
StreamPrediction PredictStream(const PlanProblem& problem, const model::RolloutStep& step,
                               const robot::ContainerTilt& tilt, const Eigen::Matrix3Xd& cup_jacobian,
                               bool gradients) {
  const int dofs = problem.num_dofs();
  const PlanOptions& o = problem.options;
  StreamPrediction s;
  s.pouring = step.poured > o.pouring_share * problem.fill_m3;
  const double phi = tilt.phi, cp = std::cos(phi), sp = std::sin(phi);
  const double theta = tilt.theta;
  const bool over = theta > kPi / 2;
  const double tc = over ? theta : kPi / 2;
  const Eigen::Vector3d dir(std::sin(tc) * cp, std::sin(tc) * sp, std::cos(tc));
  const Eigen::Vector3d d_dir_d_theta =
      over ? Eigen::Vector3d(std::cos(tc) * cp, std::cos(tc) * sp, -std::sin(tc)) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d d_dir_d_phi(-std::sin(tc) * sp, std::sin(tc) * cp, 0.0);
  const double ex = step.exit.x(), ez = step.exit.y();
  const Eigen::Vector3d p = tilt.pose.translation();
  s.exit = p + Eigen::Vector3d(ex * cp, ex * sp, ez);
  // The lip's lowest point, outer edge, in the tilt plane: H a + R_o (cos th, -sin th) with the
  // axis a = (sin th, cos th).
  const double lip_h = problem.tables.height();
  const double lip_r = problem.source_lip_outer_radius;
  const double ct = std::cos(theta), st = std::sin(theta);
  const double dx_ = lip_h * st + lip_r * ct, dz_ = lip_h * ct - lip_r * st;
  s.drip = p + Eigen::Vector3d(dx_ * cp, dx_ * sp, dz_);
  // The film's horizontal speed: the along-wall pull g cos th has the horizontal part
  // g cos th sin th, so u = u_max sin 2 th, the largest at 45 deg and 0 at 90 deg (no jump
  // where the rule starts to hold).
  s.film = o.film_speed_m_s > 0 && theta < kPi / 2;
  const double film_u = s.film ? o.film_speed_m_s * std::sin(2 * theta) : 0.0;
  const double d_film_u = s.film ? 2 * o.film_speed_m_s * std::cos(2 * theta) : 0.0;
  const double film_h = s.drip.z() - problem.target_opening.z();
  const double t_film = film_h > 0 ? std::sqrt(2 * film_h / kGravity) : 0.0;
  s.film_landing = s.drip - film_u * t_film * Eigen::Vector3d(cp, sp, 0.0);
  const double v = step.v_out;
  s.velocity = v * dir;
  const double z_t = problem.target_opening.z(), g = kGravity;
  const double h = s.exit.z() - z_t, vz = s.velocity.z();
  const double disc = vz * vz + 2 * g * h;
  double S = 0.0;
  s.reaches = disc > 0 && vz + std::sqrt(disc) > 0;
  if (s.reaches) {
    S = std::sqrt(disc);
    s.time = (vz + S) / g;
  } else {
    s.time = std::max(vz, 0.0) / g;
  }
  const double t = s.time;
  s.landing = s.exit + s.velocity * t - Eigen::Vector3d(0, 0, 0.5 * g * t * t);
  s.miss = s.landing - problem.target_opening;
  if (s.reaches) s.miss.z() = 0.0;
  s.inside = s.reaches && s.miss.head<2>().norm() < problem.target_radius;
  const bool by_volume = o.stream_weighting == StreamWeight::kVolume;
  s.weight = by_volume ? step.poured : step.area;
  if (!gradients) return s;

  const Eigen::RowVectorXd dth = tilt.d_theta_d_q.transpose(), dph = tilt.d_phi_d_q.transpose();
  const Eigen::Vector3d de_dth(step.d_exit_d_theta.x() * cp, step.d_exit_d_theta.x() * sp,
                               step.d_exit_d_theta.y());
  s.d_exit = cup_jacobian + Eigen::Vector3d(-ex * sp, ex * cp, 0.0) * dph + de_dth * dth;
  const double ddx = lip_h * ct - lip_r * st, ddz = -lip_h * st - lip_r * ct;
  s.d_drip = cup_jacobian + Eigen::Vector3d(-dx_ * sp, dx_ * cp, 0.0) * dph +
             Eigen::Vector3d(ddx * cp, ddx * sp, ddz) * dth;
  // d t_fall = dD_z / (g t_fall).
  s.d_film = s.d_drip - film_u * t_film * Eigen::Vector3d(-sp, cp, 0.0) * dph -
             d_film_u * t_film * Eigen::Vector3d(cp, sp, 0.0) * dth;
  if (t_film > 0) s.d_film -= (film_u / (kGravity * t_film)) * Eigen::Vector3d(cp, sp, 0.0) * s.d_drip.row(2);
  s.d_velocity = (dir * step.d_v_out_d_theta + v * d_dir_d_theta) * dth + (v * d_dir_d_phi) * dph;
  if (s.reaches) {
    s.d_time = s.d_velocity.row(2) * ((1 + vz / S) / g) + s.d_exit.row(2) / S;
  } else {
    s.d_time = vz > 0 ? Eigen::RowVectorXd(s.d_velocity.row(2) / g) : Eigen::RowVectorXd::Zero(dofs);
  }
  const Eigen::Vector3d landing_velocity = s.velocity - Eigen::Vector3d(0, 0, g * t);
  s.d_miss = s.d_exit + t * s.d_velocity + landing_velocity * s.d_time;
  if (s.reaches) s.d_miss.row(2).setZero();
  // The weight's partial: A's, or the poured volume's kappa A v dt (0 where the cup empties).
  if (by_volume) {
    const bool clamped = step.poured >= step.vol_before - 1e-18;
    const double d = clamped ? 0.0
                             : step.dt * (step.d_discharge_d_theta * step.area * v +
                                          step.discharge * step.d_area_d_theta * v +
                                          step.discharge * step.area * step.d_v_out_d_theta);
    s.d_weight = d * dth;
  } else {
    s.d_weight = step.d_area_d_theta * dth;
  }
  return s;
}

// C_obj = w_obj sum_i (weight_i / ref) ||C_i(t_i) - O_T||^2 / R_T^2. Gradient exact (with P
// fixed); Hessian 2 w_obj (weight_i / ref) J^T J / R_T^2 (Gauss-Newton on the miss).
void AddStreamObjective(const PlanProblem& problem, const Evaluation& ev, CostAccumulator* acc) {
  const PlanOptions& o = problem.options;
  const double area_ref = kPi * problem.tables.lip_radius() * problem.tables.lip_radius();
  const double ref = o.stream_weighting == StreamWeight::kVolume ? area_ref * 1.0 * problem.dt() : area_ref;
  const double scale = o.stream_weight / (ref * problem.target_radius * problem.target_radius);
  for (std::size_t i = 1; i < ev.streams.size(); ++i) {
    const StreamPrediction& s = ev.streams[i];
    if (s.weight <= 0 && (!acc->gradients() || s.d_weight.size() == 0 || s.d_weight.isZero())) continue;
    const double m2 = s.miss.squaredNorm();
    acc->costs.stream += scale * s.weight * m2;
    if (!acc->gradients()) continue;
    const Eigen::VectorXd g =
        scale * (s.d_weight.transpose() * m2 + 2 * s.weight * s.d_miss.transpose() * s.miss);
    const int w = problem.WaypointOf(i);
    acc->AddGradient(w, g);
    if (s.weight > 0) acc->AddHessian(w, w, 2 * scale * s.weight * s.d_miss.transpose() * s.d_miss);
  }
}

// C_goal = w (theta_{N-1} - theta_final)^2 (the paper's guiding term).
void AddGoal(const PlanProblem& problem, const Evaluation& ev, CostAccumulator* acc) {
  const PlanOptions& o = problem.options;
  const auto& t = ev.tilt.back();
  const double r = t.theta - o.theta_final_rad;
  acc->costs.goal += o.goal_weight * r * r;
  if (!acc->gradients()) return;
  const int last = problem.num_waypoints() - 1;
  acc->AddGradient(last, 2 * o.goal_weight * r * t.d_theta_d_q);
  acc->AddHessian(last, last, 2 * o.goal_weight * t.d_theta_d_q * t.d_theta_d_q.transpose());
}

// C_amount = w_a ((poured - requested) / fill)^2. The poured volume's derivative with respect
// to each waypoint's tilt is taken whole, through the liquid's state (forward differences of
// the rollout): with P held fixed it would miss that a pour earlier leaves less to pour later.
void AddAmount(const PlanProblem& problem, Evaluation& ev, const std::vector<double>& theta,
               CostAccumulator* acc) {
  const PlanOptions& o = problem.options;
  const double fill = problem.fill_m3;
  const double r = (ev.poured_m3 - o.pour_volume_m3) / fill;
  acc->costs.amount += o.amount_weight * r * r;
  // The guide (kept in costs.goal): the cup's largest tilt reaches at least 5 deg short of
  // the tilt at which the cup holds fill - requested, where a long enough hold pours just
  // the request. Without it a plan that pours nothing has no gradient towards pouring.
  const double guide = HoldingTilt(problem.tables, problem.fill_m3 - o.pour_volume_m3) - DegToRad(5);
  std::size_t top = 1;
  for (std::size_t i = 1; i < ev.tilt.size(); ++i)
    if (ev.tilt[i].theta > ev.tilt[top].theta) top = i;
  const double short_by = std::max(0.0, guide - ev.tilt[top].theta);
  acc->costs.goal += o.amount_weight * short_by * short_by;
  if (acc->gradients() && short_by > 0) {
    const auto& g = ev.tilt[top].d_theta_d_q;
    acc->AddGradient(static_cast<int>(top), -2 * o.amount_weight * short_by * g);
    acc->AddHessian(static_cast<int>(top), static_cast<int>(top), 2 * o.amount_weight * g * g.transpose());
  }
  if (!acc->gradients()) return;
  const int n = problem.num_waypoints();
  const double vol0 = std::min(problem.fill_m3, problem.tables.bounding_volume());
  constexpr double kStep = 1e-5;
  std::vector<double> shifted = theta;
  // Rows of J = d r / d q_i, only where the pour responds to that waypoint's tilt.
  std::vector<std::pair<int, Eigen::VectorXd>> rows;
  for (int i = 1; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    // The last waypoint's tilt is also the tilt of every step of the hold after the motion.
    const std::size_t until = i == n - 1 ? theta.size() : ui + 1;
    for (std::size_t k = ui; k < until; ++k) shifted[k] = theta[k] + kStep;
    const auto steps = model::Rollout(problem.tables, problem.model, shifted, problem.dt(), vol0, ev.pivot);
    for (std::size_t k = ui; k < until; ++k) shifted[k] = theta[k];
    const double d_poured = ((vol0 - steps.back().vol) - ev.poured_m3) / kStep;
    if (d_poured == 0.0) continue;
    rows.emplace_back(i, (d_poured / fill) * ev.tilt[ui].d_theta_d_q);
    ev.d_poured_d_q.emplace_back(i, d_poured * ev.tilt[ui].d_theta_d_q);
  }
  // The Gauss-Newton Hessian 2 w J^T J is dense over the pour; it is replaced by its
  // block diagonal times the number of blocks m, which bounds it from above ((sum a_i)^2 <=
  // m sum a_i^2) and keeps the QP banded: the steps are conservative, never overlong.
  const double m = static_cast<double>(rows.size());
  for (const auto& [i, Ji] : rows) {
    acc->AddGradient(i, 2 * o.amount_weight * r * Ji);
    acc->AddHessian(i, i, 2 * o.amount_weight * m * Ji * Ji.transpose());
  }
}

double HoldingTilt(const geometry::ContainerTables& tables, double vol) {
  // capacity(theta) falls from |B| at theta = 0; the first sample below vol brackets the tilt.
  const int n = tables.theta_samples();
  for (int i = 1; i < n; ++i) {
    const double c0 = tables.CapacityAt(i - 1), c1 = tables.CapacityAt(i);
    if (c1 < vol) {
      const double f = c0 > c1 ? std::clamp((c0 - vol) / (c0 - c1), 0.0, 1.0) : 0.0;
      return (i - 1 + f) * tables.theta_step();
    }
  }
  return kPi;
}

// C_stop = w_s (theta_{N-1} - theta_stop)_+^2, theta_stop = the tilt at which what is left
// stays in the cup, less a margin. theta_stop moves with the volume left, vol_N = vol_0 -
// poured: its partial d theta_stop / d vol (from the capacity table) times the poured
// volume's whole derivative (AddAmount's) enters the Jacobian, whose Gauss-Newton Hessian is
// bounded by its block diagonal as in AddAmount. Run after AddAmount.
void AddStop(const PlanProblem& problem, Evaluation& ev, CostAccumulator* acc) {
  const PlanOptions& o = problem.options;
  const double left = ev.rollout.back().vol;
  ev.theta_stop = HoldingTilt(problem.tables, left) - o.stop_margin_rad;
  const auto& t = ev.tilt.back();
  const double r = std::max(0.0, t.theta - ev.theta_stop);
  acc->costs.stop += o.stop_weight * r * r;
  if (!acc->gradients() || r <= 0) return;
  const int last = problem.num_waypoints() - 1;
  const double h = 1e-3 * problem.tables.bounding_volume();
  const double slope =
      (HoldingTilt(problem.tables, left + h) - HoldingTilt(problem.tables, std::max(0.0, left - h))) /
      (left + h - std::max(0.0, left - h));
  // r = theta_N - theta_stop(vol_0 - poured): dr/dq = dtheta_N/dq + slope d poured/dq.
  std::vector<std::pair<int, Eigen::VectorXd>> rows;
  rows.emplace_back(last, t.d_theta_d_q);
  for (const auto& [i, d] : ev.d_poured_d_q) {
    if (i == last) {
      rows.front().second += slope * d;
    } else {
      rows.emplace_back(i, slope * d);
    }
  }
  const double m = static_cast<double>(rows.size());
  for (const auto& [i, Ji] : rows) {
    acc->AddGradient(i, 2 * o.stop_weight * r * Ji);
    acc->AddHessian(i, i, 2 * o.stop_weight * m * Ji * Ji.transpose());
  }
}

// ---------------------------------------------------------------------------------------
namespace {

long long Key(ConstraintKind kind, int waypoint, int sub, int body, int obstacle) {
  return (static_cast<long long>(kind) << 58) | (static_cast<long long>(waypoint) << 38) |
         (static_cast<long long>(sub) << 30) | (static_cast<long long>(body + 1) << 18) |
         static_cast<long long>(obstacle + 1);
}

}  // namespace

// Signed distance >= margin for every body against every obstacle at the waypoints 1..N-1
// and `collision_substeps` states between each two (q = (1 - s) q_{i-1} + s q_i).
void AddCollisionConstraints(const PlanProblem& problem, Evaluation& ev,
                             const std::vector<robot::KinematicsData>& kin, const EvaluationRequest& request,
                             std::vector<LinearConstraint>* out) {
  const PlanOptions& o = problem.options;
  const int n = problem.num_waypoints();
  const int subs = request.collision_substeps >= 0 ? request.collision_substeps : o.collision_substeps;
  robot::DistanceOptions dist;
  const double band = o.collision_margin_m + o.collision_check_distance_m;
  dist.cutoff = std::max(band, request.clearance_cutoff_m);
  // The waypoints are independent: queried in parallel, each into its own list, and joined in
  // waypoint order, so that the constraints and their order do not depend on the threads.
  std::vector<std::vector<LinearConstraint>> per(static_cast<std::size_t>(std::max(n, 1)));
  std::vector<double> clearance(per.size(), std::numeric_limits<double>::infinity());
  tbb::parallel_for(tbb::blocked_range<int>(1, std::max(n, 1), 4), [&](const tbb::blocked_range<int>& range) {
    robot::KinematicsData sub_kin;
    for (int i = range.begin(); i < range.end(); ++i) {
      auto& list = per[static_cast<std::size_t>(i)];
      double& min_clearance = clearance[static_cast<std::size_t>(i)];
      for (int k = 1; k <= subs + 1; ++k) {
        const double s = static_cast<double>(k) / (subs + 1);
        const robot::KinematicsData* data = &kin[static_cast<std::size_t>(i)];
        if (k <= subs) {
          const Eigen::VectorXd q =
              (1 - s) * ev.q[static_cast<std::size_t>(i - 1)] + s * ev.q[static_cast<std::size_t>(i)];
          robot::ForwardKinematics(problem.robot, q, sub_kin, problem.base_pose);
          data = &sub_kin;
        }
        for (const auto& d : robot::ComputeDistances(problem.bodies, *data, problem.world, dist)) {
          if (problem.constant_pair[static_cast<std::size_t>(d.robot_body)]
                                   [static_cast<std::size_t>(d.obstacle)])
            continue;
          min_clearance = std::min(min_clearance, d.distance);
          const double c = d.distance - o.collision_margin_m;
          if (c >= o.collision_check_distance_m) continue;
          LinearConstraint lc;
          lc.kind = ConstraintKind::kCollision;
          lc.value = c;
          lc.key = Key(lc.kind, i, k, d.robot_body, d.obstacle);
          lc.what = problem.bodies.name(d.robot_body) + " / " + problem.world.name(d.obstacle) +
                    (k <= subs ? " between waypoints " + std::to_string(i - 1) + " and " + std::to_string(i)
                               : " at waypoint " + std::to_string(i));
          if (request.gradients) {
            const Eigen::VectorXd grad = robot::DistanceGradient(problem.robot, problem.bodies, *data, d);
            lc.waypoint_b = i;
            lc.grad_b = s * grad;
            if (k <= subs && i - 1 >= 1) {
              lc.waypoint_a = i - 1;
              lc.grad_a = (1 - s) * grad;
            }
          }
          list.push_back(std::move(lc));
        }
      }
    }
  });
  for (std::size_t i = 1; i < per.size(); ++i) {
    ev.min_clearance_m = std::min(ev.min_clearance_m, clearance[i]);
    for (auto& lc : per[i]) out->push_back(std::move(lc));
  }
}

// Every pouring step: its stream lands inside the target's opening, the margin from the rim,
// and the arc keeps the margin from every obstacle but the target. Each is scaled by the
// step's flow f = min(1, poured / (flow_share fill)), so that a stream that is only starting
// weighs little and the merit stays continuous as steps begin to pour (f is held fixed in
// the linearization).
void AddStreamConstraints(const PlanProblem& problem, const Evaluation& ev,
                          std::vector<LinearConstraint>* out) {
  const PlanOptions& o = problem.options;
  const double band = o.collision_margin_m + o.collision_check_distance_m;
  for (std::size_t i = 1; i < ev.streams.size(); ++i) {
    const StreamPrediction& s = ev.streams[i];
    if (!s.pouring) continue;
    const int wp = problem.WaypointOf(i);
    const int step = static_cast<int>(i);
    char when[64];
    std::snprintf(when, sizeof when, "the hold %.2f s after the motion", (step - wp) * problem.dt());
    const std::string where =
        step < problem.num_waypoints() ? "waypoint " + std::to_string(wp) : std::string(when);
    const double f = std::min(1.0, ev.rollout[i].poured / (o.flow_share * problem.fill_m3));
    // The stream is a jet of the flooded opening's cross-section, not a line: all of it lands
    // inside.
    const double radius = std::max(1e-3, std::sqrt(std::max(ev.rollout[i].area, 0.0) / kPi));
    {
      LinearConstraint lc;
      lc.kind = ConstraintKind::kLanding;
      const double m = s.miss.norm();
      lc.value = f * (problem.target_radius - o.collision_margin_m - radius - m);
      lc.key = Key(lc.kind, step, 0, -1, -1);
      lc.what = "stream of " + where + " lands inside the target's rim";
      if (s.d_miss.cols() > 0) {
        lc.waypoint_b = wp;
        lc.grad_b = m > 1e-12 ? Eigen::VectorXd(-f * (s.miss / m).transpose() * s.d_miss)
                              : Eigen::VectorXd::Zero(problem.num_dofs());
        // The jet's radius through this step's tilt: dr/dA = 1 / (2 pi r).
        if (radius > 1e-3)
          lc.grad_b -= f * ev.rollout[i].d_area_d_theta / (2 * kPi * radius) *
                       ev.tilt[static_cast<std::size_t>(wp)].d_theta_d_q;
      }
      out->push_back(std::move(lc));
    }
    // A point the slow liquid drops from (or lands at), weighted by the flow like the stream:
    // it keeps the margin inside the rim.
    const auto point_inside = [&](const Eigen::Vector3d& point, const Eigen::Matrix3Xd& d_point, int sub,
                                  const std::string& what) {
      LinearConstraint lc;
      lc.kind = ConstraintKind::kLanding;
      const Eigen::Vector2d miss = (point - problem.target_opening).head<2>();
      const double m = miss.norm();
      lc.value = f * (problem.target_radius - o.collision_margin_m - m);
      lc.key = Key(lc.kind, step, sub, -1, -1);
      lc.what = what;
      if (d_point.cols() > 0) {
        lc.waypoint_b = wp;
        lc.grad_b = m > 1e-12 ? Eigen::VectorXd(-f * (miss / m).transpose() * d_point.topRows<2>())
                              : Eigen::VectorXd::Zero(problem.num_dofs());
      }
      out->push_back(std::move(lc));
    };
    if (o.drip_landing) {
      point_inside(s.drip, s.d_drip, 1,
                   "slow edge of the stream of " + where +
                       " (dripping from the lip's edge) lands inside the target's rim");
      if (s.film) {
        point_inside(
            s.film_landing, s.d_film, 2,
            "film of " + where + " (running back down the cup's outside) lands inside the target's rim");
      }
    }
    const int samples = o.stream_samples;
    for (int j = 1; j < samples; ++j) {
      const double tau = static_cast<double>(j) / samples, t = tau * s.time;
      const Eigen::Vector3d point = s.exit + s.velocity * t - Eigen::Vector3d(0, 0, 0.5 * kGravity * t * t);
      for (const auto& d : robot::BallDistances(problem.world, point, radius, band)) {
        if (d.obstacle == problem.target_obstacle) continue;
        const double c = d.distance - o.collision_margin_m;
        if (c >= o.collision_check_distance_m) continue;
        LinearConstraint lc;
        lc.kind = ConstraintKind::kStreamClearance;
        lc.value = f * c;
        lc.key = Key(lc.kind, step, j, -1, d.obstacle);
        lc.what = "stream of " + where + " / " + problem.world.name(d.obstacle);
        if (s.d_miss.cols() > 0) {
          const Eigen::Vector3d vel = s.velocity - Eigen::Vector3d(0, 0, kGravity * t);
          const Eigen::Matrix3Xd dp = s.d_exit + t * s.d_velocity + (vel * tau) * s.d_time;
          lc.waypoint_b = wp;
          lc.grad_b = f * (dp.transpose() * d.normal);
        }
        out->push_back(std::move(lc));
      }
    }
  }
}

}  // namespace pourplan::planner
