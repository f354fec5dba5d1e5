#include "pourplan/scene/view_data.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "pourplan/common/error.h"
#include "pourplan/common/format.h"
#include "pourplan/common/math.h"
#include "pourplan/planner/trajectory.h"
#include "pourplan/robot/kinematics.h"
#include "pourplan/scene/scene_world.h"
#include "pourplan/scene/validation.h"

namespace pourplan::scene {
namespace {

using Json = nlohmann::ordered_json;

// Positions to 0.01 mm and unit quaternions to 1e-5: small files, no visible difference.
double Round(double x) {
  return std::round(x * 1e5) / 1e5;
}

Json Vec(const Eigen::Vector3d& v) {
  return Json::array({Round(v.x()), Round(v.y()), Round(v.z())});
}

// [x, y, z, qw, qx, qy, qz], as the plan file's container_poses
Json Pose7(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  const Eigen::Vector3d& t = pose.translation();
  return Json::array(
      {Round(t.x()), Round(t.y()), Round(t.z()), Round(q.w()), Round(q.x()), Round(q.y()), Round(q.z())});
}

Json LatheShape(const geometry::Container& c) {
  Json section = Json::array();
  for (const Eigen::Vector2d& p : c.solid_section()) section.push_back({Round(p.x()), Round(p.y())});
  return {{"type", "lathe"}, {"section", section}, {"origin", Pose7(Eigen::Isometry3d::Identity())}};
}

Json RobotShape(const robot::CollisionShape& s) {
  Json j;
  switch (s.type) {
    case robot::CollisionShape::Type::kBox: j = {{"type", "box"}, {"size", Vec(s.size)}}; break;
    case robot::CollisionShape::Type::kSphere: j = {{"type", "sphere"}, {"radius", Round(s.radius)}}; break;
    case robot::CollisionShape::Type::kCylinder:
      j = {{"type", "cylinder"}, {"radius", Round(s.radius)}, {"length", Round(s.length)}};
      break;
    case robot::CollisionShape::Type::kCapsule:
      j = {{"type", "capsule"}, {"radius", Round(s.radius)}, {"length", Round(s.length)}};
      break;
  }
  j["origin"] = Pose7(s.origin);
  return j;
}

Json ObstacleShape(const Obstacle& o) {
  Json j;
  switch (o.type) {
    case ObstacleType::kBox: j = {{"type", "box"}, {"size", Vec(o.size)}}; break;
    case ObstacleType::kSphere: j = {{"type", "sphere"}, {"radius", Round(o.radius)}}; break;
    case ObstacleType::kCylinder:
      j = {{"type", "cylinder"}, {"radius", Round(o.radius)}, {"length", Round(o.length)}};
      break;
    case ObstacleType::kCapsule:
      j = {{"type", "capsule"}, {"radius", Round(o.radius)}, {"length", Round(o.length)}};
      break;
    case ObstacleType::kConvex: {
      Json v = Json::array();
      for (const Eigen::Vector3d& p : o.vertices) v.push_back(Vec(p));
      j = {{"type", "convex"}, {"vertices", v}};
      break;
    }
  }
  j["origin"] = Pose7(Eigen::Isometry3d::Identity());
  return j;
}

// Reading the plan's and the report's optional keys: a key that is there must have the
// documented shape.
struct Reader {
  const std::string& where;
  [[noreturn]] void Fail(const std::string& key, const std::string& expected) const {
    throw InputError(where + ": " + key + ": expected " + expected);
  }
  double Number(const Json& j, const std::string& key) const {
    if (!j.is_number() || !std::isfinite(j.get<double>())) Fail(key, "a finite number");
    return j.get<double>();
  }
  // An array of `size` numbers (size < 0: any), nulls allowed where `nulls`.
  Json Numbers(const Json& j, const std::string& key, long size, bool nulls = false) const {
    if (!j.is_array() || (size >= 0 && static_cast<long>(j.size()) != size))
      Fail(key, size >= 0 ? "an array of " + std::to_string(size) + " numbers" : "an array of numbers");
    Json out = Json::array();
    for (const Json& x : j) {
      if (nulls && x.is_null()) {
        out.push_back(nullptr);
        continue;
      }
      out.push_back(Number(x, key));
    }
    return out;
  }
  // An array of `size` entries, each [x, y, z] or null.
  std::vector<std::optional<Eigen::Vector3d>> Points(const Json& j, const std::string& key, long size) const {
    if (!j.is_array() || static_cast<long>(j.size()) != size)
      Fail(key, "an array of " + std::to_string(size) + " points ([x, y, z] or null)");
    std::vector<std::optional<Eigen::Vector3d>> out;
    for (const Json& p : j) {
      if (p.is_null()) {
        out.emplace_back();
        continue;
      }
      if (!p.is_array() || p.size() != 3) Fail(key, "points as [x, y, z] or null");
      out.emplace_back(Eigen::Vector3d(Number(p[0], key), Number(p[1], key), Number(p[2], key)));
    }
    return out;
  }
};

Json PlanSection(const Json& pj, const LoadedPlan& plan, const std::string& where) {
  const Reader rd{where};
  const long n = static_cast<long>(plan.times_s.size());
  Json p;
  p["status"] = plan.status;
  if (pj.contains("planning_seconds"))
    p["planning_seconds"] = rd.Number(pj["planning_seconds"], "planning_seconds");
  p["duration_s"] = plan.times_s.back();
  p["fill_m3"] = plan.fill_m3;
  p["predicted_share_in_target"] = plan.predicted_share_in_target;
  p["waypoint_times_s"] = plan.times_s;
  p["theta_rad"] = plan.predicted_theta_rad;
  p["volume_times_s"] = plan.predicted_times_s;
  p["volume_m3"] = plan.predicted_volume_m3;
  Json streams = Json::array();
  if (pj.contains("predicted") && pj["predicted"].is_object()) {
    const Json& pr = pj["predicted"];
    if (pr.contains("v_out_m_s")) p["v_out_m_s"] = rd.Numbers(pr["v_out_m_s"], "predicted.v_out_m_s", n);
    if (pr.contains("stream_exit_m") && pr.contains("stream_velocity_m_s") && pr.contains("stream_time_s")) {
      const auto exits = rd.Points(pr["stream_exit_m"], "predicted.stream_exit_m", n);
      const auto vels = rd.Points(pr["stream_velocity_m_s"], "predicted.stream_velocity_m_s", n);
      const Json times = rd.Numbers(pr["stream_time_s"], "predicted.stream_time_s", n, true);
      const auto landings = plan.predicted_landing_m;
      for (long i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        if (!exits[k] || !vels[k] || times[k].is_null()) continue;
        const double flight = times[k].get<double>();
        if (!(flight >= 0 && flight <= 10)) rd.Fail("predicted.stream_time_s", "times in [0, 10] s");
        // The ballistic arc C(s) = E + V s + g s^2 / 2 at 16 points.
        Json points = Json::array();
        constexpr int kPoints = 16;
        for (int s = 0; s < kPoints; ++s) {
          const double tau = flight * s / (kPoints - 1);
          points.push_back(
              Vec(*exits[k] + *vels[k] * tau - Eigen::Vector3d(0, 0, 0.5 * kGravity * tau * tau)));
        }
        streams.push_back({{"waypoint", i}, {"t", plan.times_s[k]}, {"points", points}});
      }
    }
  }
  p["streams"] = streams;
  Json landing = Json::array();
  for (std::size_t i = 0; i < plan.predicted_landing_m.size(); ++i) {
    const Eigen::Vector3d& l = plan.predicted_landing_m[i];
    landing.push_back(l.allFinite() ? Vec(l) : Json(nullptr));
  }
  p["landing_m"] = landing;
  Json merit = Json::array(), cost = Json::array();
  if (pj.contains("iterations")) {
    if (!pj["iterations"].is_array()) rd.Fail("iterations", "an array of iterations");
    for (const Json& it : pj["iterations"]) {
      if (!it.is_object() || !it.contains("merit") || !it.contains("cost"))
        rd.Fail("iterations", "objects with merit and cost");
      merit.push_back(rd.Number(it["merit"], "iterations.merit"));
      cost.push_back(rd.Number(it["cost"], "iterations.cost"));
    }
  }
  p["iterations"] = {{"merit", merit}, {"cost", cost}};
  return p;
}

Json ValidationSection(const Json& r, const std::string& where) {
  const Reader rd{where};
  if (!r.is_object() || !r.contains("format") || r["format"] != kValidationFormat)
    rd.Fail("format", std::string("\"") + kValidationFormat + "\" (a report from pourplan validate)");
  Json v;
  for (const char* key :
       {"quality", "fraction_in_target", "fraction_spilled", "fraction_in_source", "fraction_in_flight",
        "dx_m", "validation_seconds", "simulated_seconds", "fill_m3"}) {
    if (!r.contains(key)) rd.Fail(key, "a number (the key is missing)");
    v[key] = rd.Number(r[key], key);
  }
  if (!r.contains("series") || !r["series"].is_object()) rd.Fail("series", "the report's time series");
  const Json& s = r["series"];
  if (!s.contains("times_s")) rd.Fail("series.times_s", "an array of times");
  const Json times = rd.Numbers(s["times_s"], "series.times_s", -1);
  if (times.empty()) rd.Fail("series.times_s", "at least one time");
  const long n = static_cast<long>(times.size());
  Json series;
  series["times_s"] = times;
  for (const char* key :
       {"simulated_in_source", "predicted_in_source", "in_target", "airborne", "theta_rad", "v_out_m_s"}) {
    if (!s.contains(key)) rd.Fail(std::string("series.") + key, "an array (the key is missing)");
    series[key] =
        rd.Numbers(s[key], std::string("series.") + key, n, std::string(key) == "predicted_in_source");
  }
  v["series"] = series;
  return v;
}

}  // namespace

void ViewOptions::Validate() const {
  if (!(sample_hz >= 1 && sample_hz <= 240))
    throw InputError("view: sample_hz: expected a rate in [1, 240] per second, found " +
                     FormatNumber(sample_hz));
}

Json BuildViewData(const Scene& scene, const Json& plan_json, const LoadedPlan& plan,
                   const std::string& plan_where, const Json& report, const std::string& report_where,
                   const ViewOptions& options) {
  options.Validate();
  POURPLAN_DEMAND(plan.times_s.size() >= 2 && scene.robot.model.has_value());
  Json j;
  j["format"] = kViewFormat;
  j["scene"] = {{"name", scene.name}, {"file", scene.file.string()}};
  j["up"] = {0, 0, 1};

  // The motion as validation replays it: the C1 joint spline, held after its end.
  const robot::RobotModel& arm = *scene.robot.model;
  const double dt = plan.times_s[1] - plan.times_s[0];
  const planner::JointTrajectory traj(plan.positions_rad, dt, arm.LowerLimits(), arm.UpperLimits());
  double end = traj.duration();
  if (!plan.predicted_times_s.empty()) end = std::max(end, plan.predicted_times_s.back());
  if (report.is_object() && report.contains("simulated_seconds") && report["simulated_seconds"].is_number())
    end = std::max(end, std::min(report["simulated_seconds"].get<double>(), traj.duration() + 60.0));
  const int samples = 1 + static_cast<int>(std::ceil(end * options.sample_hz - 1e-9));
  Json times = Json::array();
  std::vector<robot::KinematicsData> kin(static_cast<std::size_t>(samples));
  const Eigen::Isometry3d base = RobotBasePose(scene);
  for (int k = 0; k < samples; ++k) {
    const double t = std::min(end, k / options.sample_hz);
    times.push_back(Round(t));
    robot::ForwardKinematics(arm, traj.At(t), kin[static_cast<std::size_t>(k)], base);
  }
  j["times_s"] = times;

  Json bodies = Json::array();
  if (scene.table) {
    const TableSpec& t = *scene.table;
    constexpr double kThickness = 0.03;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(t.center.x(), t.center.y(), t.height - kThickness / 2);
    bodies.push_back(
        {{"name", "table"},
         {"kind", "table"},
         {"shapes", Json::array({{{"type", "box"},
                                  {"size", Vec(Eigen::Vector3d(t.size.x(), t.size.y(), kThickness))},
                                  {"origin", Pose7(Eigen::Isometry3d::Identity())}}})},
         {"pose", Pose7(pose)}});
  }
  for (const Obstacle& o : scene.obstacles)
    bodies.push_back({{"name", o.name},
                      {"kind", "obstacle"},
                      {"shapes", Json::array({ObstacleShape(o)})},
                      {"pose", Pose7(o.pose.ToIsometry())}});
  bodies.push_back({{"name", "target"},
                    {"kind", "target"},
                    {"container", scene.target.container->name()},
                    {"shapes", Json::array({LatheShape(*scene.target.container)})},
                    {"pose", Pose7(scene.target.pose.ToIsometry())}});
  for (std::size_t l = 0; l < arm.links().size(); ++l) {
    const robot::Link& link = arm.links()[l];
    if (link.shapes.empty()) continue;
    Json shapes = Json::array(), poses = Json::array();
    for (const auto& s : link.shapes) shapes.push_back(RobotShape(s));
    for (const auto& k : kin) poses.push_back(Pose7(k.link_poses[l]));
    bodies.push_back({{"name", link.name}, {"kind", "link"}, {"shapes", shapes}, {"poses", poses}});
  }
  {
    const int ee = arm.LinkIndex(scene.robot.end_effector_link);
    const Eigen::Isometry3d grasp = scene.source.grasp.ToIsometry();
    Json poses = Json::array();
    for (const auto& k : kin) poses.push_back(Pose7(k.link_poses[static_cast<std::size_t>(ee)] * grasp));
    bodies.push_back({{"name", "source"},
                      {"kind", "source"},
                      {"container", scene.source.container->name()},
                      {"shapes", Json::array({LatheShape(*scene.source.container)})},
                      {"poses", poses}});
  }
  j["bodies"] = bodies;
  j["plan"] = PlanSection(plan_json, plan, plan_where);
  if (plan.predicted_theta_rad.size() != plan.times_s.size()) {
    // A plan file without its predicted series: the cup's tilt at each waypoint by forward
    // kinematics (the angle between its axis and the world's z).
    const int ee = arm.LinkIndex(scene.robot.end_effector_link);
    const Eigen::Isometry3d grasp = scene.source.grasp.ToIsometry();
    Json theta = Json::array();
    for (const Eigen::VectorXd& q : plan.positions_rad) {
      robot::KinematicsData k;
      robot::ForwardKinematics(arm, q, k, base);
      const double cz = (k.link_poses[static_cast<std::size_t>(ee)] * grasp).linear()(2, 2);
      theta.push_back(std::acos(std::clamp(cz, -1.0, 1.0)));
    }
    j["plan"]["theta_rad"] = theta;
  }
  j["validation"] = report.is_null() ? Json(nullptr) : ValidationSection(report, report_where);
  return j;
}

}  // namespace pourplan::scene
