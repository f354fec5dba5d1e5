#include "pourplan/scene/plan_file.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/hash.h"
#include "pourplan/planner/trajectory.h"
#include "pourplan/robot/kinematics.h"

namespace pourplan::scene {
namespace {

using Json = nlohmann::ordered_json;

Json Vec(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

Json PoseJson(const Eigen::Isometry3d& p) {
  const Eigen::Quaterniond q(p.linear());
  const Eigen::Vector3d t = p.translation();
  return Json::array({t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()});
}

Json CostsJson(const planner::CostValues& c) {
  return {{"smoothness", c.smoothness}, {"stream", c.stream}, {"goal", c.goal},
          {"amount", c.amount},         {"stop", c.stop},     {"total", c.Total()}};
}

void AppendPose(std::string& out, const Pose& p) {
  for (int k = 0; k < 3; ++k) AppendCanonical(out, p.xyz[k]);
  for (int k = 0; k < 3; ++k) AppendCanonical(out, p.rpy[k]);
}

}  // namespace

Json SceneCheckJson(const Scene& scene) {
  std::string robot, source, target, obstacles, liquid;
  std::string urdf_bytes;
  try {
    urdf_bytes = ReadFile(scene.robot.urdf);
  } catch (const std::exception&) {
    urdf_bytes = scene.robot.urdf.string();
  }
  robot =
      ToHex(Fnv1a64(urdf_bytes)) + "|" + scene.robot.base_link + "|" + scene.robot.end_effector_link + "|";
  AppendPose(robot, scene.robot.base_pose);
  for (double q : scene.robot.start_joints) AppendCanonical(robot, q);
  source = scene.source.container->content_hash() + "|";
  AppendPose(source, scene.source.grasp);
  AppendCanonical(source, scene.source.fill_volume_m3);
  target = scene.target.container->content_hash() + "|";
  AppendPose(target, scene.target.pose);
  if (scene.table) {
    obstacles += "table|";
    AppendCanonical(obstacles, scene.table->height);
    for (int k = 0; k < 2; ++k) AppendCanonical(obstacles, scene.table->center[k]);
    for (int k = 0; k < 2; ++k) AppendCanonical(obstacles, scene.table->size[k]);
  }
  for (const Obstacle& o : scene.obstacles) {
    obstacles += std::string("|") + ToString(o.type) + "|";
    for (int k = 0; k < 3; ++k) AppendCanonical(obstacles, o.size[k]);
    AppendCanonical(obstacles, o.radius);
    AppendCanonical(obstacles, o.length);
    for (const auto& v : o.vertices)
      for (int k = 0; k < 3; ++k) AppendCanonical(obstacles, v[k]);
    AppendPose(obstacles, o.pose);
  }
  AppendCanonical(liquid, scene.liquid.density);
  AppendCanonical(liquid, scene.liquid.viscosity);
  return {{"robot", ToHex(Fnv1a64(robot))},
          {"source", ToHex(Fnv1a64(source))},
          {"target", ToHex(Fnv1a64(target))},
          {"obstacles", ToHex(Fnv1a64(obstacles))},
          {"liquid", ToHex(Fnv1a64(liquid))}};
}

Json PlanToJson(const planner::PlanProblem& problem, const planner::PlanResult& result,
                const PlanFileInfo& info) {
  const planner::Evaluation& ev = result.evaluation;
  const planner::SqpSummary& s = result.summary;
  std::string status = "converged";
  if (s.final_violation > 1e-3 || s.status == planner::SqpStatus::kInfeasible) {
    status = "infeasible";
  } else if (s.status == planner::SqpStatus::kIterationLimit) {
    status = "iteration_limit";
  } else if (s.status == planner::SqpStatus::kUserStop) {
    status = "interrupted";
  } else if (s.status == planner::SqpStatus::kFailed) {
    status = "failed";
  }
  Json j;
  j["format"] = kPlanFormat;
  j["status"] = status;
  j["message"] = s.message;
  j["planning_seconds"] = result.planning_seconds;
  j["setup_seconds"] = info.setup_seconds;
  j["scene"] = info.scene_file;
  if (info.scene) j["scene_check"] = SceneCheckJson(*info.scene);
  j["model_file"] = info.model_file;
  j["model_form"] = model::ToString(problem.model.form);
  j["goal"] = planner::ToString(problem.options.goal);
  j["collision_penalty"] = planner::ToString(problem.options.penalty);
  j["seed"] = result.seed;
  j["seed_policy"] = info.seed_policy;
  j["waypoints"] = problem.num_waypoints();
  j["duration_s"] = problem.options.duration_s;
  j["fill_m3"] = problem.fill_m3;
  if (problem.options.goal == planner::GoalMode::kAmount) j["requested_m3"] = problem.options.pour_volume_m3;
  j["poured_m3"] = ev.poured_m3;
  j["into_target_m3"] = ev.into_target_m3;
  j["poured_after_motion_m3"] = ev.poured_after_motion_m3;
  j["hold_after_s"] = problem.options.hold_after_s;
  j["predicted_share_in_target"] = problem.fill_m3 > 0 ? ev.into_target_m3 / problem.fill_m3 : 0.0;
  j["min_clearance_m"] = std::isfinite(ev.min_clearance_m) ? ev.min_clearance_m : 1.0;
  j["max_velocity_ratio"] = ev.max_velocity_ratio;
  j["max_joint_limit_excess_rad"] = std::max(0.0, ev.max_joint_excess);
  j["costs"] = CostsJson(ev.costs);
  Json violated = Json::array();
  for (const auto& v : s.violated)
    violated.push_back({{"what", v.what}, {"kind", planner::ToString(v.kind)}, {"violation_m", v.violation}});
  j["violated"] = violated;

  Json names = Json::array();
  for (const auto& n : problem.robot.DofNames()) names.push_back(n);
  j["joint_names"] = names;
  Json times = Json::array(), positions = Json::array(), poses = Json::array();
  for (std::size_t i = 0; i < ev.q.size(); ++i) {
    times.push_back(static_cast<double>(i) * problem.dt());
    positions.push_back(Vec(ev.q[i]));
    poses.push_back(PoseJson(ev.tilt[i].pose));
  }
  j["times_s"] = times;
  j["positions_rad"] = positions;
  j["container_poses"] = poses;
  Json pred;
  Json theta = Json::array(), vol = Json::array(), v_out = Json::array(), area = Json::array(),
       landing = Json::array();
  Json poured = Json::array();
  // Each pouring step's stream: it leaves at exit with velocity and falls for time (the arc
  // C(s) = exit + velocity s + g s^2 / 2, s in [0, time]); null where the step pours nothing.
  Json exits = Json::array(), velocities = Json::array(), flight = Json::array();
  for (std::size_t i = 0; i < ev.q.size(); ++i) {
    const auto& r = ev.rollout[i];
    theta.push_back(ev.tilt[i].theta);
    vol.push_back(r.vol);
    v_out.push_back(r.v_out);
    area.push_back(r.area);
    poured.push_back(r.poured);
    const auto& st = ev.streams[i];
    if (i > 0 && r.poured > 0) {
      landing.push_back(Json::array({st.landing.x(), st.landing.y(), st.landing.z()}));
      exits.push_back(Json::array({st.exit.x(), st.exit.y(), st.exit.z()}));
      velocities.push_back(Json::array({st.velocity.x(), st.velocity.y(), st.velocity.z()}));
      flight.push_back(st.time);
    } else {
      landing.push_back(nullptr);
      exits.push_back(nullptr);
      velocities.push_back(nullptr);
      flight.push_back(nullptr);
    }
  }
  pred["theta_rad"] = theta;
  pred["volume_m3"] = vol;
  pred["v_out_m_s"] = v_out;
  pred["area_m2"] = area;
  pred["step_poured_m3"] = poured;
  pred["landing_m"] = landing;
  pred["stream_exit_m"] = exits;
  pred["stream_velocity_m_s"] = velocities;
  pred["stream_time_s"] = flight;
  pred["poured_m3"] = ev.poured_m3;
  pred["into_target_m3"] = ev.into_target_m3;
  // The hold after the motion: the cup held at its last pose for hold_after_s.
  Json hold_t = Json::array(), hold_vol = Json::array();
  for (std::size_t i = ev.q.size(); i < ev.rollout.size(); ++i) {
    hold_t.push_back(static_cast<double>(i) * problem.dt());
    hold_vol.push_back(ev.rollout[i].vol);
  }
  pred["after_motion"] = {{"times_s", hold_t}, {"volume_m3", hold_vol}};
  j["predicted"] = pred;
  Json its = Json::array();
  for (const auto& it : s.iterations) {
    its.push_back({{"iteration", it.iteration},
                   {"merit", it.merit},
                   {"cost", it.cost},
                   {"violation_m", it.violation},
                   {"damping", it.damping},
                   {"gain_ratio", it.gain_ratio},
                   {"accepted", it.accepted},
                   {"penalty", it.penalty},
                   {"constraints", it.constraints},
                   {"qp_iterations", it.qp_iterations},
                   {"qp_seconds", it.qp_seconds}});
  }
  j["iterations"] = its;
  Json seeds = Json::array();
  for (const auto& so : result.seeds) {
    Json seed_violated = Json::array();
    for (const auto& v : so.summary.violated)
      seed_violated.push_back(
          {{"what", v.what}, {"kind", planner::ToString(v.kind)}, {"violation_m", v.violation}});
    seeds.push_back({{"seed", so.name},
                     {"status", so.skipped ? "not_needed" : planner::ToString(so.summary.status)},
                     {"iterations", so.summary.iterations.size()},
                     {"cost", so.cost},
                     {"costs", CostsJson(so.costs)},
                     {"poured_m3", so.poured_m3},
                     {"into_target_m3", so.into_target_m3},
                     {"violation_m", so.summary.final_violation},
                     {"violated", seed_violated},
                     {"seconds", so.summary.total_seconds}});
  }
  j["seeds"] = seeds;
  Json timing;
  timing["evaluation_seconds"] = s.evaluation_seconds;
  timing["qp_seconds"] = s.qp_seconds;
  timing["kinematics_seconds"] = s.timing.kinematics;
  timing["rollout_seconds"] = s.timing.rollout;
  timing["costs_seconds"] = s.timing.costs;
  timing["collision_seconds"] = s.timing.collision;
  timing["stream_seconds"] = s.timing.stream;
  j["timing"] = timing;
  return j;
}

Json PlanSummaryJson(const Json& plan) {
  Json j;
  for (auto it = plan.begin(); it != plan.end(); ++it) {
    const std::string& k = it.key();
    if (k == "times_s" || k == "positions_rad" || k == "container_poses" || k == "iterations") continue;
    if (k == "predicted") {
      j[k] = {{"poured_m3", (*it)["poured_m3"]}, {"into_target_m3", (*it)["into_target_m3"]}};
      continue;
    }
    j[k] = *it;
  }
  return j;
}

PoseSamples PlanContainerPoses(const planner::PlanProblem& problem, const Eigen::VectorXd& x,
                               double rate_hz) {
  if (!(rate_hz >= 100) || !std::isfinite(rate_hz) || rate_hz > 10000)
    throw InputError("poses: expected a rate in [100, 10000] Hz");
  const planner::JointTrajectory traj(planner::Waypoints(problem, x), problem.dt(),
                                      problem.robot.LowerLimits(), problem.robot.UpperLimits());
  PoseSamples out;
  const int n = static_cast<int>(std::ceil(traj.duration() * rate_hz));
  robot::KinematicsData kin;
  for (int k = 0; k <= n; ++k) {
    const double t = std::min(traj.duration(), k / rate_hz);
    robot::ForwardKinematics(problem.robot, traj.At(t), kin, problem.base_pose);
    out.times.push_back(t);
    out.poses.push_back(kin.link_poses[static_cast<std::size_t>(problem.ee_link)] * problem.grasp);
    if (t >= traj.duration()) break;
  }
  return out;
}

LoadedPlan LoadPlanFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open the plan file");
  std::stringstream buf;
  buf << in.rdbuf();
  Json j;
  try {
    j = Json::parse(buf.str());
  } catch (const std::exception& e) {
    throw InputError(path.string() + ": expected a JSON plan file, found malformed JSON (" +
                     std::string(e.what()) + ")");
  }
  return ParsePlan(j, path.string());
}

LoadedPlan ParsePlan(const nlohmann::ordered_json& j, const std::string& where) {
  auto fail = [&](const std::string& key, const std::string& what) {
    throw InputError(where + ": " + key + ": " + what);
  };
  if (!j.is_object() || !j.contains("format") || !j["format"].is_string() || j["format"] != kPlanFormat)
    fail("format", std::string("expected \"") + kPlanFormat + "\"");
  LoadedPlan p;
  if (j.contains("status") && j["status"].is_string()) p.status = j["status"];
  if (!j.contains("joint_names") || !j["joint_names"].is_array())
    fail("joint_names", "expected a list of names");
  for (const auto& n : j["joint_names"]) {
    if (!n.is_string()) fail("joint_names", "expected names");
    p.joint_names.push_back(n);
  }
  if (!j.contains("times_s") || !j["times_s"].is_array()) fail("times_s", "expected a list of times");
  if (!j.contains("positions_rad") || !j["positions_rad"].is_array())
    fail("positions_rad", "expected a list of rows");
  for (const auto& t : j["times_s"]) {
    if (!t.is_number() || !std::isfinite(t.get<double>())) fail("times_s", "expected finite numbers");
    if (!p.times_s.empty() && !(t.get<double>() > p.times_s.back()))
      fail("times_s", "expected increasing times");
    p.times_s.push_back(t);
  }
  const auto& rows = j["positions_rad"];
  if (rows.size() != p.times_s.size() || rows.size() < 2)
    fail("positions_rad", "expected one row per time (at least 2), found " + std::to_string(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    if (!r.is_array() || r.size() != p.joint_names.size())
      fail("positions_rad[" + std::to_string(i) + "]",
           "expected " + std::to_string(p.joint_names.size()) + " values");
    Eigen::VectorXd q(static_cast<Eigen::Index>(r.size()));
    for (std::size_t k = 0; k < r.size(); ++k) {
      if (!r[k].is_number() || !std::isfinite(r[k].get<double>()))
        fail("positions_rad[" + std::to_string(i) + "]", "expected finite numbers");
      q[static_cast<Eigen::Index>(k)] = r[k];
    }
    p.positions_rad.push_back(q);
  }
  // The joint trajectory is a spline over uniformly spaced waypoints from t = 0.
  const double dt = p.times_s[1] - p.times_s[0];
  for (std::size_t i = 0; i < p.times_s.size(); ++i) {
    if (std::abs(p.times_s[i] - static_cast<double>(i) * dt) > 1e-6 * (1 + p.times_s.back()))
      fail("times_s[" + std::to_string(i) + "]",
           "expected uniformly spaced times from 0 (i * " + std::to_string(dt) + " s)");
  }
  auto number = [&](const Json& v, const std::string& key) {
    if (!v.is_number() || !std::isfinite(v.get<double>())) fail(key, "expected a finite number");
    return v.get<double>();
  };
  if (j.contains("fill_m3")) {
    p.fill_m3 = number(j["fill_m3"], "fill_m3");
    if (!(p.fill_m3 > 0)) fail("fill_m3", "expected a volume > 0");
  }
  if (j.contains("predicted_share_in_target"))
    p.predicted_share_in_target = number(j["predicted_share_in_target"], "predicted_share_in_target");
  if (j.contains("predicted")) {
    const Json& pr = j["predicted"];
    if (!pr.is_object()) fail("predicted", "expected an object");
    if (pr.contains("volume_m3")) {
      const Json& v = pr["volume_m3"];
      if (!v.is_array() || v.size() != p.times_s.size())
        fail("predicted.volume_m3", "expected one volume per time");
      for (std::size_t i = 0; i < v.size(); ++i) {
        p.predicted_times_s.push_back(p.times_s[i]);
        p.predicted_volume_m3.push_back(number(v[i], "predicted.volume_m3"));
      }
      if (pr.contains("theta_rad") && pr["theta_rad"].is_array() &&
          pr["theta_rad"].size() == p.times_s.size())
        for (const auto& t : pr["theta_rad"])
          p.predicted_theta_rad.push_back(number(t, "predicted.theta_rad"));
      if (pr.contains("landing_m") && pr["landing_m"].is_array() &&
          pr["landing_m"].size() == p.times_s.size()) {
        for (const auto& l : pr["landing_m"]) {
          Eigen::Vector3d x = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
          if (l.is_array() && l.size() == 3)
            for (int d = 0; d < 3; ++d) x[d] = number(l[static_cast<std::size_t>(d)], "predicted.landing_m");
          p.predicted_landing_m.push_back(x);
        }
      }
      if (pr.contains("after_motion")) {
        const Json& h = pr["after_motion"];
        if (!h.is_object() || !h.contains("times_s") || !h.contains("volume_m3") ||
            !h["times_s"].is_array() || !h["volume_m3"].is_array() ||
            h["times_s"].size() != h["volume_m3"].size())
          fail("predicted.after_motion", "expected times_s and volume_m3 of equal sizes");
        for (std::size_t i = 0; i < h["times_s"].size(); ++i) {
          const double t = number(h["times_s"][i], "predicted.after_motion.times_s");
          if (!(t > p.predicted_times_s.back()))
            fail("predicted.after_motion.times_s", "expected increasing times");
          p.predicted_times_s.push_back(t);
          p.predicted_volume_m3.push_back(number(h["volume_m3"][i], "predicted.after_motion.volume_m3"));
        }
      }
    }
  }
  if (j.contains("scene_check")) {
    if (!j["scene_check"].is_object()) fail("scene_check", "expected an object of hashes");
    p.scene_check = j["scene_check"];
  }
  if (j.contains("iterations") && j["iterations"].is_array()) {
    for (const auto& it : j["iterations"])
      if (it.is_object() && it.contains("merit") && it["merit"].is_number())
        p.iteration_merit.push_back(it["merit"].get<double>());
  }
  return p;
}

}  // namespace pourplan::scene
