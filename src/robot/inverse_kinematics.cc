#include "pourplan/robot/inverse_kinematics.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "pourplan/common/error.h"

namespace pourplan::robot {

void IkOptions::Validate() const {
  if (max_iterations < 1)
    throw InputError("ik options: max_iterations: expected >= 1, found " + std::to_string(max_iterations));
  if (restarts < 0)
    throw InputError("ik options: restarts: expected >= 0, found " + std::to_string(restarts));
  if (!(position_tolerance > 0) || !(orientation_tolerance > 0))
    throw InputError("ik options: tolerances: expected > 0");
  if (!(damping > 0)) throw InputError("ik options: damping: expected > 0");
  if (!(max_step > 0)) throw InputError("ik options: max_step: expected > 0");
}

const char* ToString(IkStatus status) {
  return status == IkStatus::kConverged ? "converged" : "not_converged";
}

std::string IkSummary::BriefReport() const {
  std::ostringstream ss;
  ss << "ik " << ToString(status) << ": position error " << position_error << " m, orientation error "
     << orientation_error << " rad, " << iterations << " iterations over " << starts << " starts";
  return ss.str();
}

IkSummary SolveIk(const RobotModel& model, int link, const Eigen::Isometry3d& target,
                  const Eigen::VectorXd& seed_q, const IkOptions& options,
                  const Eigen::Isometry3d& base_pose) {
  options.Validate();
  model.CheckConfiguration(seed_q, "ik seed", 1e-6);
  const int n = model.num_dofs();
  const Eigen::VectorXd lo = model.LowerLimits(), hi = model.UpperLimits();
  std::mt19937 rng(options.seed);
  KinematicsData data;
  IkSummary best;
  best.q = seed_q;
  best.position_error = best.orientation_error = std::numeric_limits<double>::infinity();
  auto errors = [&](const Eigen::Isometry3d& pose, Eigen::Matrix<double, 6, 1>* e) {
    e->head<3>() = target.translation() - pose.translation();
    const Eigen::AngleAxisd aa(target.linear() * pose.linear().transpose());
    e->tail<3>() = aa.angle() * aa.axis();
  };
  for (int start = 0; start <= options.restarts; ++start) {
    Eigen::VectorXd q = seed_q;
    if (start > 0) {
      for (int i = 0; i < n; ++i) {
        const double a = std::isfinite(lo[i]) ? lo[i] : -3.14159, b = std::isfinite(hi[i]) ? hi[i] : 3.14159;
        q[i] = std::uniform_real_distribution<double>(a, b)(rng);
      }
    }
    ++best.starts;
    for (int it = 0; it < options.max_iterations; ++it) {
      ForwardKinematics(model, q, data, base_pose);
      Eigen::Matrix<double, 6, 1> e;
      errors(data.link_poses[link], &e);
      const double ep = e.head<3>().norm(), eo = e.tail<3>().norm();
      const bool done =
          ep < options.position_tolerance && (options.position_only || eo < options.orientation_tolerance);
      const double score = ep + (options.position_only ? 0.0 : 0.1 * eo);
      const double best_score =
          best.position_error + (options.position_only ? 0.0 : 0.1 * best.orientation_error);
      if (score < best_score) {
        best.q = q;
        best.position_error = ep;
        best.orientation_error = eo;
      }
      ++best.iterations;
      if (done) {
        best.status = IkStatus::kConverged;
        return best;
      }
      const int rows = options.position_only ? 3 : 6;
      Eigen::MatrixXd jac(rows, n);
      jac.topRows<3>() = PointJacobian(model, data, link, data.link_poses[link].translation());
      if (!options.position_only) jac.bottomRows<3>() = AngularJacobian(model, data, link);
      const Eigen::VectorXd err = e.head(rows);
      const Eigen::MatrixXd jjt =
          jac * jac.transpose() + options.damping * options.damping * Eigen::MatrixXd::Identity(rows, rows);
      Eigen::VectorXd dq = jac.transpose() * jjt.ldlt().solve(err);
      const double step = dq.cwiseAbs().maxCoeff();
      if (step > options.max_step) dq *= options.max_step / step;
      q = (q + dq).cwiseMax(lo).cwiseMin(hi);
    }
  }
  return best;
}

}  // namespace pourplan::robot
