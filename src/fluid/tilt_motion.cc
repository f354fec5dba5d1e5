#include "pourplan/fluid/tilt_motion.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace pourplan::fluid {

double TiltAngleAt(double t, double final_theta, double seconds) {
  const double s = std::clamp(t / seconds, 0.0, 1.0);
  return final_theta * s * s * (3 - 2 * s);
}

const char* ToString(TiltPivot pivot) {
  return pivot == TiltPivot::kLip ? "lip" : "center";
}

bool ParseTiltPivot(std::string_view text, TiltPivot* pivot) {
  for (TiltPivot p : {TiltPivot::kLip, TiltPivot::kCenter}) {
    if (text == ToString(p)) {
      *pivot = p;
      return true;
    }
  }
  return false;
}

Eigen::Vector3d TiltPivotPoint(const geometry::Container& container, TiltPivot pivot) {
  return pivot == TiltPivot::kLip ? Eigen::Vector3d(container.lip_radius(), 0, container.height())
                                  : Eigen::Vector3d(0, 0, 0.5 * container.height());
}

TiltMotion MakeTiltMotion(const geometry::Container& container, double final_theta, double seconds,
                          TiltPivot pivot, double dx, double stream_room) {
  return MakeTiltMotion(
      container, [&](double t) { return TiltAngleAt(t, final_theta, seconds); }, seconds, pivot, dx,
      stream_room);
}

TiltMotion MakeTiltMotion(const geometry::Container& container,
                          const std::function<double(double)>& theta_of_t, double seconds, TiltPivot pivot,
                          double dx, double stream_room) {
  const Eigen::Vector3d p = TiltPivotPoint(container, pivot);
  std::vector<double> times;
  std::vector<Eigen::Isometry3d> poses;
  Eigen::AlignedBox3d domain;
  const double r = container.max_outer_radius(), lo = -container.spec().base_thickness,
               hi = container.height();
  const int samples = std::max(2, static_cast<int>(std::ceil(seconds * 200)));
  for (int i = 0; i <= samples; ++i) {
    const double t = seconds * i / samples;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translate(p);
    pose.rotate(Eigen::AngleAxisd(theta_of_t(t), Eigen::Vector3d::UnitY()));
    pose.translate(-p);
    times.push_back(t);
    poses.push_back(pose);
    for (int c = 0; c < 8; ++c)
      domain.extend(pose * Eigen::Vector3d(c & 1 ? r : -r, c & 2 ? r : -r, c & 4 ? hi : lo));
  }
  const double margin = 3 * dx;
  domain.min() -= Eigen::Vector3d(margin, margin, margin + stream_room);
  domain.max() += Eigen::Vector3d::Constant(margin);
  if (pivot == TiltPivot::kLip) domain.max().x() += stream_room;
  return {PoseTrajectory(times, poses), domain};
}

}  // namespace pourplan::fluid
