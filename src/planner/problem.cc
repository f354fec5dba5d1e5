#include "pourplan/planner/problem.h"

#include <cmath>
#include <string>

#include "pourplan/common/error.h"
#include "pourplan/common/math.h"
#include "pourplan/robot/kinematics.h"

namespace pourplan::planner {

const char* ToString(GoalMode mode) {
  return mode == GoalMode::kPaper ? "paper" : "amount";
}

GoalMode ParseGoalMode(const std::string& text, const std::string& field) {
  if (text == "paper") return GoalMode::kPaper;
  if (text == "amount") return GoalMode::kAmount;
  throw InputError(field + ": expected paper or amount, found '" + text + "'");
}

const char* ToString(PenaltyForm form) {
  return form == PenaltyForm::kL1 ? "l1" : "augmented_lagrangian";
}

const char* ToString(StreamWeight weight) {
  return weight == StreamWeight::kArea ? "area" : "volume";
}

void PlanOptions::Validate(const std::string& where) const {
  auto fail = [&](const std::string& field, const std::string& expected, double found) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", found);
    throw InputError(where + field + ": expected " + expected + ", found " + buf);
  };
  auto finite_positive = [&](double v, const std::string& field) {
    if (!(v > 0) || !std::isfinite(v)) fail(field, "a finite number > 0", v);
  };
  auto finite_nonnegative = [&](double v, const std::string& field) {
    if (!(v >= 0) || !std::isfinite(v)) fail(field, "a finite number >= 0", v);
  };
  if (waypoints < 3 || waypoints > 5000) fail("waypoints", "an integer in [3, 5000]", waypoints);
  finite_positive(duration_s, "duration_s");
  if (duration_s > 3600) fail("duration_s", "at most 3600 s", duration_s);
  if (!(theta_final_rad >= 0 && theta_final_rad <= kPi))
    fail("theta_final_deg", "a tilt in [0, 180] deg", RadToDeg(theta_final_rad));
  if (goal == GoalMode::kAmount) finite_positive(pour_volume_m3, "pour.millilitres");
  finite_nonnegative(stop_margin_rad, "stop_margin_deg");
  finite_nonnegative(smoothness_weight, "smoothness_weight");
  for (double w : joint_weights) finite_nonnegative(w, "joint_weights");
  finite_nonnegative(stream_weight, "stream_weight");
  finite_nonnegative(goal_weight, "goal_weight");
  finite_nonnegative(amount_weight, "amount_weight");
  finite_nonnegative(stop_weight, "stop_weight");
  finite_nonnegative(collision_margin_m, "collision_margin_m");
  if (collision_margin_m > 1.0) fail("collision_margin_m", "at most 1 m", collision_margin_m);
  finite_positive(collision_check_distance_m, "collision_check_distance_m");
  if (collision_check_distance_m > 1.0)
    fail("collision_check_distance_m", "at most 1 m", collision_check_distance_m);
  if (collision_substeps < 0 || collision_substeps > 20)
    fail("collision_substeps", "an integer in [0, 20]", collision_substeps);
  if (stream_samples < 2 || stream_samples > 50)
    fail("stream_samples", "an integer in [2, 50]", stream_samples);
  if (!(pouring_share > 0 && pouring_share < 1)) fail("pouring_share", "a share in (0, 1)", pouring_share);
  if (!(flow_share > 0 && flow_share <= 1)) fail("flow_share", "a share in (0, 1]", flow_share);
  if (!(film_speed_m_s >= 0 && film_speed_m_s <= 5))
    fail("film_speed_m_s", "a speed in [0, 5] m/s", film_speed_m_s);
  if (!(hold_after_s >= 0 && hold_after_s <= 60)) fail("hold_after_s", "a time in [0, 60] s", hold_after_s);
}

void PlanProblem::FindConstantPairs(const std::vector<bool>& obstacle_is_horizontal_slab) {
  robot::KinematicsData kin;
  robot::ForwardKinematics(robot, q_start, kin, base_pose);
  constant_pair.assign(static_cast<std::size_t>(bodies.size()),
                       std::vector<bool>(static_cast<std::size_t>(world.size()), false));
  for (int b = 0; b < bodies.size(); ++b) {
    std::vector<int> moving;
    for (int j : robot.AncestorJoints(bodies.link(b))) {
      const auto& joint = robot.joints()[static_cast<std::size_t>(j)];
      if (joint.dof >= 0 || joint.mimic_dof >= 0) moving.push_back(j);
    }
    const bool fixed = moving.empty();
    // One joint that turns about a vertical axis keeps every point's height.
    bool turns_level = false;
    if (moving.size() == 1) {
      const auto& joint = robot.joints()[static_cast<std::size_t>(moving[0])];
      turns_level = joint.type != robot::JointType::kPrismatic &&
                    std::abs(kin.joint_axes[static_cast<std::size_t>(moving[0])].normalized().z()) > 1 - 1e-9;
    }
    for (int o = 0; o < world.size(); ++o) {
      const bool slab = static_cast<std::size_t>(o) < obstacle_is_horizontal_slab.size() &&
                        obstacle_is_horizontal_slab[static_cast<std::size_t>(o)];
      constant_pair[static_cast<std::size_t>(b)][static_cast<std::size_t>(o)] =
          fixed || (turns_level && slab);
    }
  }
}

void PlanProblem::Validate() const {
  options.Validate("planner.");
  if (!options.joint_weights.empty() && static_cast<int>(options.joint_weights.size()) != num_dofs())
    throw InputError("planner.joint_weights: expected " + std::to_string(num_dofs()) + " weights, found " +
                     std::to_string(options.joint_weights.size()));
  robot.CheckConfiguration(q_start, "robot.start_joints");
  if (ee_link < 0 || ee_link >= static_cast<int>(robot.links().size()))
    throw InputError("robot.end_effector: expected a link of the arm");
  if (!(fill_m3 > 0)) throw InputError("source.fill: expected liquid in the cup (> 0 m^3)");
  if (options.goal == GoalMode::kAmount && !(options.pour_volume_m3 < fill_m3)) {
    throw InputError("planner.pour.millilitres: expected less than the fill (" +
                     std::to_string(fill_m3 * 1e6) + " ml), found " +
                     std::to_string(options.pour_volume_m3 * 1e6));
  }
  if (!(target_radius > 0)) throw InputError("target: expected an opening radius > 0");
  if (!(source_lip_outer_radius >= tables.lip_radius()))
    throw InputError("source: expected the lip's outer radius at least its inner radius (" +
                     std::to_string(tables.lip_radius()) + " m), found " +
                     std::to_string(source_lip_outer_radius) + " m");
  if (static_cast<int>(constant_pair.size()) != bodies.size())
    throw InputError("planner problem: FindConstantPairs was not called");
}

}  // namespace pourplan::planner
