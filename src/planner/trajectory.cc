#include "pourplan/planner/trajectory.h"

#include <algorithm>
#include <cmath>

#include "pourplan/common/error.h"

namespace pourplan::planner {

JointTrajectory::JointTrajectory(std::vector<Eigen::VectorXd> waypoints, double dt, Eigen::VectorXd lower,
                                 Eigen::VectorXd upper)
    : q_(std::move(waypoints)), dt_(dt), lower_(std::move(lower)), upper_(std::move(upper)) {
  if (q_.size() < 2) throw InputError("joint trajectory: expected at least 2 waypoints");
  if (!(dt_ > 0) || !std::isfinite(dt_)) throw InputError("joint trajectory: expected a time step > 0 s");
  const auto n = q_.size();
  m_.assign(n, Eigen::VectorXd::Zero(q_[0].size()));
  for (std::size_t i = 1; i + 1 < n; ++i) m_[i] = (q_[i + 1] - q_[i - 1]) / (2 * dt_);
}

namespace {
// Hermite basis on s in [0, 1].
void Basis(double s, double* h00, double* h10, double* h01, double* h11) {
  const double s2 = s * s, s3 = s2 * s;
  *h00 = 2 * s3 - 3 * s2 + 1;
  *h10 = s3 - 2 * s2 + s;
  *h01 = -2 * s3 + 3 * s2;
  *h11 = s3 - s2;
}
}  // namespace

Eigen::VectorXd JointTrajectory::At(double t) const {
  t = std::clamp(t, 0.0, duration());
  const auto n = q_.size();
  std::size_t i = std::min(static_cast<std::size_t>(t / dt_), n - 2);
  const double s = std::clamp((t - static_cast<double>(i) * dt_) / dt_, 0.0, 1.0);
  double h00, h10, h01, h11;
  Basis(s, &h00, &h10, &h01, &h11);
  Eigen::VectorXd q = h00 * q_[i] + h10 * dt_ * m_[i] + h01 * q_[i + 1] + h11 * dt_ * m_[i + 1];
  if (lower_.size() == q.size()) q = q.cwiseMax(lower_);
  if (upper_.size() == q.size()) q = q.cwiseMin(upper_);
  return q;
}

Eigen::VectorXd JointTrajectory::VelocityAt(double t) const {
  t = std::clamp(t, 0.0, duration());
  const auto n = q_.size();
  std::size_t i = std::min(static_cast<std::size_t>(t / dt_), n - 2);
  const double s = std::clamp((t - static_cast<double>(i) * dt_) / dt_, 0.0, 1.0);
  const double s2 = s * s;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
  return (d00 * q_[i] + d01 * q_[i + 1]) / dt_ + d10 * m_[i] + d11 * m_[i + 1];
}

}  // namespace pourplan::planner
