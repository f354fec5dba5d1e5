#pragma once
/// \file
/// Plan files (JSON, "format": "pourplan.plan/1", schema in docs/planner.md): the joint
/// waypoints, the cup's poses, the reduced model's prediction along them, the costs, the
/// clearance and velocity use, and the SQP's iterations.

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pourplan/planner/planner.h"
#include "pourplan/planner/problem.h"
#include "pourplan/scene/pose_file.h"
#include "pourplan/scene/scene.h"

namespace pourplan::scene {

inline constexpr const char* kPlanFormat = "pourplan.plan/1";

struct PlanFileInfo {
  std::string scene_file, model_file;
  double setup_seconds = 0.0;
  std::string seed_policy = "first_good";
  /// When set, the plan records the scene's fingerprint (SceneCheckJson) so that validation
  /// can refuse the plan for another scene.
  const Scene* scene = nullptr;
};

/// Content hashes of the parts of a scene a plan depends on: {"robot", "source", "target",
/// "obstacles", "liquid"} (16 hex digits each; the robot's includes the URDF file's bytes).
nlohmann::ordered_json SceneCheckJson(const Scene& scene);

/// The plan as its file's JSON object.
nlohmann::ordered_json PlanToJson(const planner::PlanProblem& problem, const planner::PlanResult& result,
                                  const PlanFileInfo& info);
/// The same without the per-waypoint arrays (what `plan --json` prints).
nlohmann::ordered_json PlanSummaryJson(const nlohmann::ordered_json& plan);

/// The cup's poses along the plan's continuous trajectory (planner::JointTrajectory), sampled
/// at `rate_hz` (>= 100), for `simulate scene --poses`.
PoseSamples PlanContainerPoses(const planner::PlanProblem& problem, const Eigen::VectorXd& x,
                               double rate_hz = 200.0);

/// What a plan file gives back: the joint waypoints and their times.
struct LoadedPlan {
  std::string status;
  std::vector<std::string> joint_names;
  std::vector<double> times_s;  ///< uniformly spaced, from 0
  std::vector<Eigen::VectorXd> positions_rad;
  double fill_m3 = 0.0;  ///< 0 when the file has none
  double predicted_share_in_target = 0.0;
  /// The reduced model's vol(t) along the plan and through the hold after it (empty when the
  /// file has none).
  std::vector<double> predicted_times_s, predicted_volume_m3;
  /// Per waypoint: the cup's tilt [rad] and where its predicted stream lands (world [m]; NaN
  /// where it pours nothing). Empty when the file has none.
  std::vector<double> predicted_theta_rad;
  std::vector<Eigen::Vector3d> predicted_landing_m;
  nlohmann::ordered_json scene_check;  ///< null when the file has none
  /// The plan's SQP cost per iteration (for reports; empty when the file has none).
  std::vector<double> iteration_merit;
};
/// Reads a plan file. Throws InputError "FILE: KEY: expected ..., found ..." for a file that
/// is not JSON, another format, or arrays of mismatched sizes or non-finite values.
LoadedPlan LoadPlanFile(const std::filesystem::path& path);
/// The same from a plan's JSON object (`where` names it in errors).
LoadedPlan ParsePlan(const nlohmann::ordered_json& plan, const std::string& where);

}  // namespace pourplan::scene
