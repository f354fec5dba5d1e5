#include "pourplan/scene/plan_setup.h"

#include <algorithm>
#include <chrono>
#include <vector>

#include "pourplan/common/error.h"
#include "pourplan/common/math.h"
#include "pourplan/geometry/container_tables.h"
#include "pourplan/scene/container_file.h"
#include "pourplan/scene/scene_world.h"

namespace pourplan::scene {
namespace fs = std::filesystem;

std::optional<std::pair<fs::path, ModelFile>> FindShippedModel(const geometry::Container& container,
                                                               const model::Liquid& liquid) {
  const fs::path dir = DataDir() / "models";
  if (!fs::is_directory(dir)) return std::nullopt;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    ModelFile m = LoadModelFile(f);
    if (m.container_hash == container.content_hash() && m.liquid.density == liquid.density &&
        m.liquid.viscosity == liquid.viscosity)
      return std::make_pair(f, std::move(m));
  }
  return std::nullopt;
}

namespace {

planner::PlanOptions OptionsFrom(const Scene& s) {
  const PlannerSpec& p = s.planner;
  planner::PlanOptions o;
  o.waypoints = p.waypoints;
  o.duration_s = p.duration_s;
  o.theta_final_rad = DegToRad(p.theta_final_deg);
  o.collision_margin_m = p.collision_margin_m;
  o.penalty = p.collision_penalty == CollisionPenalty::kL1 ? planner::PenaltyForm::kL1
                                                           : planner::PenaltyForm::kAugmentedLagrangian;
  o.goal = p.goal == PlannerGoal::kAmount ? planner::GoalMode::kAmount : planner::GoalMode::kPaper;
  o.pour_volume_m3 = p.pour_m3;
  o.collision_substeps = p.collision_substeps;
  o.stream_clearance = p.stream_clearance;
  o.stream_weighting = p.weight_by_volume ? planner::StreamWeight::kVolume : planner::StreamWeight::kArea;
  o.joint_weights = p.joint_weights;
  if (p.smoothness_weight) o.smoothness_weight = *p.smoothness_weight;
  if (p.stream_weight) o.stream_weight = *p.stream_weight;
  if (p.goal_weight) o.goal_weight = *p.goal_weight;
  o.hold_after_s = p.hold_after_s ? *p.hold_after_s : std::min(s.validation.settle_s, 60.0);
  return o;
}

}  // namespace

PlanSetup BuildPlanSetup(const Scene& scene) {
  const auto start = std::chrono::steady_clock::now();
  const geometry::Container& source = *scene.source.container;
  // The model: the scene's, or the shipped one for this container and liquid.
  ModelFile model;
  fs::path model_path;
  if (scene.liquid.model) {
    model_path = *scene.liquid.model;
    model = LoadModelFile(model_path);
    if (model.container_hash != source.content_hash()) {
      throw InputError(scene.file.string() +
                       ": liquid.model: expected a model made from the source container '" + source.name() +
                       "', found one made from '" + model.container_name + "' (" + model_path.string() + ")");
    }
  } else {
    model::Liquid liquid;
    liquid.density = scene.liquid.density;
    liquid.viscosity = scene.liquid.viscosity;
    auto found = FindShippedModel(source, liquid);
    if (!found) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "density %g kg/m^3 and viscosity %g Pa s", liquid.density,
                    liquid.viscosity);
      throw InputError(scene.file.string() +
                       ": liquid.model: expected a reduced model of the source container '" + source.name() +
                       "' with " + buf + ": none is shipped in " + (DataDir() / "models").string() +
                       "; make one with 'pourplan identify' and name it in liquid.model");
    }
    model_path = found->first;
    model = std::move(found->second);
  }
  const robot::RobotModel& arm = *scene.robot.model;
  planner::PlanProblem problem(arm, BuildRobotCollision(scene), BuildCollisionWorld(scene),
                               geometry::ContainerTables::Build(source));
  problem.base_pose = RobotBasePose(scene);
  problem.ee_link = arm.LinkIndex(scene.robot.end_effector_link);
  problem.grasp = scene.source.grasp.ToIsometry();
  problem.cup_body = problem.bodies.size() - 1;
  problem.target_obstacle = problem.world.size() - 1;
  problem.model = model.Selected();
  problem.fill_m3 = scene.source.fill_volume_m3;
  const geometry::Container& target = *scene.target.container;
  problem.target_opening = scene.target.pose.ToIsometry() * Eigen::Vector3d(0, 0, target.height());
  problem.target_radius = target.lip_radius();
  problem.source_lip_outer_radius = source.lip_radius() + source.spec().wall_thickness;
  problem.q_start = Eigen::Map<const Eigen::VectorXd>(
      scene.robot.start_joints.data(), static_cast<Eigen::Index>(scene.robot.start_joints.size()));
  problem.options = OptionsFrom(scene);
  std::vector<bool> slab(static_cast<std::size_t>(problem.world.size()), false);
  if (scene.table) slab[0] = true;
  problem.FindConstantPairs(slab);
  problem.Validate();

  PlanSetup setup{std::move(problem), {}, model_path, 0.0};
  setup.planner.seeds = scene.planner.seeds;
  setup.planner.policy =
      scene.planner.all_seeds ? planner::SeedPolicy::kBest : planner::SeedPolicy::kFirstGood;
  setup.planner.sqp.max_iterations = scene.planner.max_iterations;
  setup.planner.Validate();
  setup.setup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return setup;
}

}  // namespace pourplan::scene
