#pragma once
/// \file
/// The pouring problem the planner solves (paper §III, Algorithm 1; docs/planner.md): the
/// constant half of the Model / Data split. Unknowns are the joint waypoints q_1 .. q_{N-1}
/// of N waypoints over a fixed duration T (q_0, the start, is fixed; dt = T / (N - 1)).
///
///   minimise  C_obj + C_reg + C_goal + collision and stream-clearance penalties
///   subject to  joint limits, |q_{i+1} - q_i| <= v_max dt
///
/// The liquid state P (volume, v_out, the model's lag state) comes from Q by the reduced
/// model's rollout (model::Rollout) and is held fixed while Q is updated (the paper's inner
/// loop). The planner sees the pour only through the tables and the model's coefficients,
/// never the full simulator.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "pourplan/geometry/container_tables.h"
#include "pourplan/model/reduced_model.h"
#include "pourplan/robot/collision.h"
#include "pourplan/robot/robot_model.h"

namespace pourplan::planner {

/// What the pour is for (docs/planner.md).
enum class GoalMode {
  kPaper,   ///< the paper's guiding term w (theta_N - theta_final)^2 and C_obj
  kAmount,  ///< pour a requested volume, then bring the cup back to a tilt at which nothing flows
};
const char* ToString(GoalMode mode);
GoalMode ParseGoalMode(const std::string& text, const std::string& field);

/// The soft collision penalty of Eq. CollCons.
enum class PenaltyForm {
  kL1,                   ///< eta sum t, t >= 0, t >= -c (TrajOpt)
  kAugmentedLagrangian,  ///< mu/2 ||c - s||^2 - lambda^T (c - s), s >= 0 (the paper's)
};
const char* ToString(PenaltyForm form);

/// How each step's stream miss is weighted in C_obj.
enum class StreamWeight {
  kArea,    ///< A_i, the flooded opening area (the paper's Eq. CObj)
  kVolume,  ///< the volume poured in the step, kappa A v dt
};
const char* ToString(StreamWeight weight);

/// The problem's weights, limits and switches, with units. Every field has a default.
struct PlanOptions {
  int waypoints = 100;       ///< N, including the fixed start q_0; >= 3
  double duration_s = 10.0;  ///< T [s]
  GoalMode goal = GoalMode::kPaper;
  double theta_final_rad = 1.5707963267948966;  ///< the guiding term's target tilt [rad]
  double pour_volume_m3 = 0.0;                  ///< kAmount: the volume to pour [m^3], in (0, fill)
  /// kAmount: the cup ends this far [rad] below the tilt at which what is left would flow.
  double stop_margin_rad = 0.2617993878;  // 15 deg

  double smoothness_weight = 1e3;     ///< w_reg on 1/2 sum ||q_{i-1} - 2 q_i + q_{i+1}||^2 [1/rad^2]
  std::vector<double> joint_weights;  ///< per-joint factors of C_reg (empty: all 1)
  double stream_weight = 1.0;         ///< w_obj on sum (weight_i / weight_ref) (miss_i / R_T)^2
  StreamWeight stream_weighting = StreamWeight::kArea;
  double goal_weight = 10.0;   ///< w on (theta_N - theta_final)^2 [1/rad^2] (kPaper)
  double amount_weight = 1e3;  ///< on ((poured - requested) / fill)^2 (kAmount)
  double stop_weight = 1e3;    ///< on (theta_N - theta_stop)_+^2 [1/rad^2] (kAmount)

  double collision_margin_m = 0.01;  ///< signed distance kept from every obstacle [m]
  /// Pairs closer than margin + this are linearized into the QP [m] (TrajOpt's safety band).
  double collision_check_distance_m = 0.04;
  int collision_substeps = 1;  ///< states checked between two waypoints, >= 0
  PenaltyForm penalty = PenaltyForm::kL1;
  bool stream_clearance = true;  ///< keep the predicted arc the margin from obstacles and rim
  /// With stream_clearance: the stream's slow edge lands inside the rim too. The liquid leaving
  /// near the free surface, and all of it as the head falls at the end of a pour, leaves
  /// slowly over the lip and drops almost straight down from its outer edge: the lip's lowest
  /// point (outer edge) must be over the target's opening (the margin inside the rim), not
  /// only the mean stream's landing.
  bool drip_landing = true;
  /// With drip_landing, below 90 deg of tilt: the liquid that wraps round the lip runs back
  /// down the cup's outside (its wall under the lip faces down there) and falls moving away
  /// from the pour at u = film_speed_m_s sin 2 theta [m/s] (0: not checked). Where it lands,
  /// D - u h t_fall (h the pour's horizontal direction, t_fall from D's height to the
  /// opening's), keeps the margin inside the rim as the slow edge does.
  double film_speed_m_s = 0.4;
  int stream_samples = 6;  ///< arc points checked per pouring step, >= 2
  /// A step counts as pouring (its stream is checked) when it pours more than this share
  /// of the fill.
  double pouring_share = 1e-4;
  /// After the motion the cup is held at its last pose this long [s] (the validation's
  /// settle time): the liquid it pours then is rolled out too, its streams weigh in C_obj and
  /// must land like the others, and the amount goal counts it.
  double hold_after_s = 1.5;
  /// A step's stream constraints are scaled by min(1, poured / (flow_share fill)): full weight
  /// once the step pours this share of the fill.
  double flow_share = 0.01;

  /// Throws InputError naming the field (prefix `where`, e.g. "planner.") when out of range.
  void Validate(const std::string& where = "") const;
};

/// Everything constant about one pour: the arm, what it holds, the world, the liquid.
struct PlanProblem {
  robot::RobotModel robot;
  Eigen::Isometry3d base_pose = Eigen::Isometry3d::Identity();
  int ee_link = -1;                                         ///< the link holding the cup
  Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();  ///< container frame in the ee link
  robot::RobotCollision bodies;                             ///< the arm's bodies; the held cup is `cup_body`
  int cup_body = -1;
  robot::CollisionWorld world;  ///< table, obstacles and the target's outer hull
  int target_obstacle = -1;     ///< index of the target's hull in `world` (for stream rules)
  /// World obstacles whose distance to a body cannot change (pairs left out), per body.
  std::vector<std::vector<bool>> constant_pair;
  geometry::ContainerTables tables;  ///< the held (source) container's tables
  model::ModelCoefficients model;    ///< the reduced model
  double fill_m3 = 0.0;              ///< liquid in the cup at the start [m^3]
  Eigen::Vector3d target_opening =
      Eigen::Vector3d::Zero();  ///< centre of the target's opening disk, world [m]
  double target_radius = 0.0;   ///< the opening's radius [m]
  /// The source's lip edge, outer radius [m] (inner lip radius plus the wall): where the slow
  /// edge of the stream drips from. At least the tables' (inner) lip radius (Validate).
  double source_lip_outer_radius = 0.0;
  Eigen::VectorXd q_start;  ///< q_0 [rad], within the limits
  PlanOptions options;

  PlanProblem(robot::RobotModel robot_model, robot::RobotCollision robot_bodies,
              robot::CollisionWorld obstacles, geometry::ContainerTables source_tables)
      : robot(std::move(robot_model)),
        bodies(std::move(robot_bodies)),
        world(std::move(obstacles)),
        tables(std::move(source_tables)) {}

  int num_dofs() const { return robot.num_dofs(); }
  int num_waypoints() const { return options.waypoints; }
  /// Unknowns: (N - 1) num_dofs.
  int num_variables() const { return (options.waypoints - 1) * robot.num_dofs(); }
  double dt() const { return options.duration_s / (options.waypoints - 1); }
  /// Rollout steps after the motion (the cup held): ceil(hold_after_s / dt).
  int hold_steps() const { return static_cast<int>(std::ceil(options.hold_after_s / dt() - 1e-9)); }
  /// The waypoint a rollout step's pose is that of (steps past the motion: the last).
  int WaypointOf(std::size_t step) const { return std::min(static_cast<int>(step), options.waypoints - 1); }
  /// Fills `constant_pair`: bodies no dof moves, and bodies only turned about vertical axes
  /// against horizontal slabs (the table), never change their distance.
  void FindConstantPairs(const std::vector<bool>& obstacle_is_horizontal_slab);
  /// Validates the options and the sizes (throws InputError naming the field).
  void Validate() const;
};

}  // namespace pourplan::planner
