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

namespace pourplan::scene {

inline constexpr const char* kPlanFormat = "pourplan.plan/1";

struct PlanFileInfo {
  std::string scene_file, model_file;
  double setup_seconds = 0.0;
  std::string seed_policy = "first_good";
};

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
  std::vector<double> times_s;
  std::vector<Eigen::VectorXd> positions_rad;
};
/// Reads a plan file. Throws InputError "FILE: KEY: expected ..., found ..." for a file that
/// is not JSON, another format, or arrays of mismatched sizes or non-finite values.
LoadedPlan LoadPlanFile(const std::filesystem::path& path);

}  // namespace pourplan::scene
