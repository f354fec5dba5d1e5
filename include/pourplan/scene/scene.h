#pragma once
/// \file
/// A scene: the robot, the held source container and its fill, the target, the liquid, the
/// obstacles and table, and the planner and validation options. Schema version 1, documented
/// in docs/scene.md; later versions only add keys.

#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pourplan/geometry/container.h"
#include "pourplan/robot/robot_model.h"

namespace pourplan::scene {

inline constexpr int kSceneSchemaVersion = 1;

/// A rigid transform written as {xyz: [x, y, z] m, rpy: [roll, pitch, yaw] rad} (URDF order:
/// R = Rz(yaw) Ry(pitch) Rx(roll)).
struct Pose {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  Eigen::Isometry3d ToIsometry() const;
};

struct RobotSpec {
  std::filesystem::path urdf;  ///< resolved against the scene file's folder
  std::string base_link;
  std::string end_effector_link;
  Pose base_pose;                    ///< robot base in the world
  std::vector<double> start_joints;  ///< [rad], one per actuated chain joint
  /// The arm, chain base_link -> end_effector; always set by LoadSceneFile.
  std::optional<robot::RobotModel> model;
};

struct SourceSpec {
  std::filesystem::path container_file;
  std::optional<geometry::Container> container;  ///< always set by LoadSceneFile
  Pose grasp;                                    ///< container frame in the end-effector frame
  double fill_volume_m3 = 0.0;                   ///< liquid at the start, <= |B|
};

struct TargetSpec {
  std::filesystem::path container_file;
  std::optional<geometry::Container> container;  ///< always set by LoadSceneFile
  Pose pose;                                     ///< container frame in the world
};

struct LiquidSpec {
  double density = 1000.0;                     ///< [kg/m^3]
  double viscosity = 0.001;                    ///< dynamic [Pa s]
  std::optional<std::filesystem::path> model;  ///< identified reduced model file
};

enum class ObstacleType { kBox, kCylinder, kSphere, kCapsule, kConvex };
const char* ToString(ObstacleType type);

struct Obstacle {
  std::string name;
  ObstacleType type = ObstacleType::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box full extents [m]
  double radius = 0.0;                             ///< cylinder, sphere, capsule [m]
  double length = 0.0;                             ///< cylinder, capsule: along local z [m]
  std::vector<Eigen::Vector3d> vertices;           ///< convex: hull points in the obstacle frame [m]
  Pose pose;                                       ///< centre in the world
};

struct TableSpec {
  double height = 0.0;                               ///< z of the table top in the world [m]
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  ///< [m]
  Eigen::Vector2d size = Eigen::Vector2d(2.0, 2.0);  ///< x, y extent [m]
};

enum class CollisionPenalty { kL1, kAugmentedLagrangian };
const char* ToString(CollisionPenalty penalty);

enum class PlannerGoal { kPaper, kAmount };

struct PlannerSpec {
  int waypoints = 100;            ///< N
  double duration_s = 10.0;       ///< trajectory duration [s]
  double theta_final_deg = 90.0;  ///< guiding term target
  double collision_margin_m = 0.01;
  CollisionPenalty collision_penalty = CollisionPenalty::kL1;
  int max_iterations = 100;
  /// paper: the guiding term to theta_final; amount: pour `pour_m3`, then stop the flow.
  PlannerGoal goal = PlannerGoal::kPaper;
  double pour_m3 = 0.0;               ///< planner.pour: {millilitres: X} or {fraction: f of the fill}
  int seeds = 3;                      ///< initial trajectories tried
  bool all_seeds = false;             ///< planner.seed_policy: first_good (default) | best
  int collision_substeps = 1;         ///< states checked between two waypoints
  bool stream_clearance = true;       ///< the predicted arc keeps the margin
  bool weight_by_volume = false;      ///< planner.stream_weighting: area (default) | volume
  std::vector<double> joint_weights;  ///< per-joint factors of the smoothness term (empty: 1)
  std::optional<double> smoothness_weight, stream_weight, goal_weight;  ///< planner defaults when unset
  /// The hold after the motion the planner rolls out [s]; unset: validation.settle_s.
  std::optional<double> hold_after_s;
};

struct ValidationSpec {
  double dx_m = 0.005;    ///< simulator cell size
  double settle_s = 1.5;  ///< simulated time after the motion ends
};

struct Scene {
  int version = kSceneSchemaVersion;
  std::string name;
  std::filesystem::path file;
  RobotSpec robot;
  SourceSpec source;
  TargetSpec target;
  LiquidSpec liquid;
  std::optional<TableSpec> table;
  std::vector<Obstacle> obstacles;
  PlannerSpec planner;
  ValidationSpec validation;
};

/// Reads and validates a scene file, with the container and URDF files it names. Throws
/// InputError "FILE:LINE: KEY: expected ..., found ..." for any bad or unknown key or value, a
/// missing referenced file, a link the URDF lacks, start joints of the wrong count or outside
/// the limits, or a fill above the source container's volume.
Scene LoadSceneFile(const std::filesystem::path& path);

}  // namespace pourplan::scene
