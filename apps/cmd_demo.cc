// pourplan demo: the main job on the built-in scene, as far as the pipeline is built.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <utility>
#include <vector>

#include "commands.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/math.h"
#include "pourplan/fluid/simulator.h"
#include "pourplan/fluid/tilt_motion.h"
#include "pourplan/geometry/container_tables.h"
#include "pourplan/model/reduced_model.h"
#include "pourplan/planner/planner.h"
#include "pourplan/robot/collision.h"
#include "pourplan/robot/kinematics.h"
#include "pourplan/scene/container_file.h"
#include "pourplan/scene/model_file.h"
#include "pourplan/scene/plan_file.h"
#include "pourplan/scene/plan_setup.h"
#include "pourplan/scene/pose_file.h"
#include "pourplan/scene/scene.h"
#include "pourplan/scene/scene_world.h"
#include "table_output.h"

namespace pourplan::apps {
namespace {
namespace fs = std::filesystem;

struct DemoArgs {
  std::string scene;
  std::string out_dir = "pourplan-demo";
};

int RunDemo(const DemoArgs& a) {
  const fs::path scene_file = a.scene.empty() ? scene::DataDir() / "scenes" / "demo.yaml" : fs::path(a.scene);
  const scene::Scene s = scene::LoadSceneFile(scene_file);
  const auto& source = *s.source.container;
  const auto& target = *s.target.container;
  std::printf("pourplan demo: scene '%s' (%s)\n", s.name.c_str(), scene_file.string().c_str());
  std::printf("  robot   %s, %zu joints, end effector %s\n", s.robot.urdf.filename().string().c_str(),
              s.robot.start_joints.size(), s.robot.end_effector_link.c_str());
  std::printf("  source  %s: |B| %.1f ml, filled with %.1f ml of liquid (rho %.0f kg/m^3, mu %.4g Pa s)\n",
              source.name().c_str(), source.bounding_volume() * 1e6, s.source.fill_volume_m3 * 1e6,
              s.liquid.density, s.liquid.viscosity);
  std::printf("  target  %s at (%.3f, %.3f, %.3f) m, opening radius %.1f cm\n", target.name().c_str(),
              s.target.pose.xyz.x(), s.target.pose.xyz.y(), s.target.pose.xyz.z(), target.lip_radius() * 100);
  std::printf("  scene   %zu obstacles%s\n", s.obstacles.size(), s.table ? ", a table" : "");

  EnsureDirectory(a.out_dir);
  geometry::TableBuildSummary summary;
  const auto tables = geometry::ContainerTables::Build(source, {}, &summary);
  const fs::path table_file = fs::path(a.out_dir) / (source.name() + ".tables.json");
  tables.Save(table_file);
  std::printf("\n[1/5] container tables: %s\n", summary.BriefReport().c_str());
  // The tilt at which the fill first reaches the opening: the start of the pour.
  double onset_deg = 180.0;
  for (int i = 0; i < tables.theta_samples(); ++i) {
    if (tables.CapacityAt(i) < s.source.fill_volume_m3) {
      onset_deg = RadToDeg(i * tables.theta_step());
      break;
    }
  }
  std::printf(
      "  %.0f ml starts to pour at a tilt of %.0f deg; capacity at 30/60/90 deg: %.0f / %.0f / %.0f ml\n",
      s.source.fill_volume_m3 * 1e6, onset_deg, tables.Capacity(DegToRad(30)) * 1e6,
      tables.Capacity(DegToRad(60)) * 1e6, tables.Capacity(DegToRad(90)) * 1e6);
  const auto at90 = tables.Lookup(kPi / 2, s.source.fill_volume_m3);
  std::printf(
      "  tilted to 90 deg with all of it still inside: head over the lip %.1f mm, outflow area %.2f cm^2\n",
      at90.dh_m * 1e3, at90.area_m2 * 1e4);
  std::printf("  wrote %s\n", table_file.string().c_str());
  for (const auto& p : WriteTablePlots(tables, a.out_dir)) std::printf("  wrote %s\n", p.string().c_str());
  // The arm at its start pose: where the cup is, how it is tilted, what is closest.
  const robot::RobotModel& arm = *s.robot.model;
  robot::KinematicsData kin;
  const Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(
      s.robot.start_joints.data(), static_cast<Eigen::Index>(s.robot.start_joints.size()));
  robot::ForwardKinematics(arm, q0, kin, scene::RobotBasePose(s));
  const auto tilt = robot::ComputeContainerTilt(arm, kin, arm.LinkIndex(s.robot.end_effector_link),
                                                s.source.grasp.ToIsometry());
  const robot::RobotCollision bodies = scene::BuildRobotCollision(s);
  const robot::CollisionWorld world = scene::BuildCollisionWorld(s);
  robot::DistanceOptions near;
  near.cutoff = 0.5;
  const auto distances = robot::ComputeDistances(bodies, kin, world, near);
  const robot::SignedDistance* closest = nullptr;
  for (const auto& d : distances) {
    // Leave out the pairs that cannot change: links that only turn about the base's vertical
    // axis (the base and link1) against the table they stand on.
    if (arm.AncestorJoints(bodies.link(d.robot_body)).size() <= 1 && world.name(d.obstacle) == "table")
      continue;
    if (closest == nullptr || d.distance < closest->distance) closest = &d;
  }
  const Eigen::Vector3d cup = tilt.pose.translation();
  std::printf(
      "\n[2/5] robot: %s, %d joints; at the start the cup is at (%.3f, %.3f, %.3f) m, tilted %.1f deg\n",
      arm.name().c_str(), arm.num_dofs(), cup.x(), cup.y(), cup.z(), RadToDeg(tilt.theta));
  if (closest != nullptr) {
    std::printf("  closest pair: %s and %s, %.1f mm apart\n", bodies.name(closest->robot_body).c_str(),
                world.name(closest->obstacle).c_str(), closest->distance * 1e3);
  }
  // The full simulator on the source cup alone: tilt it about its lip and see at which tilt
  // the liquid starts to leave, against the tables' onset.
  {
    constexpr double kDx = 0.006, kTo = 90.0, kSeconds = 2.0;
    const fluid::TiltMotion motion =
        fluid::MakeTiltMotion(source, DegToRad(kTo), kSeconds, fluid::TiltPivot::kLip, kDx);
    fluid::SimulatorOptions options;
    options.dx = kDx;
    options.density = s.liquid.density;
    auto held_cup = std::make_shared<fluid::ContainerSolid>("source", source, motion.trajectory);
    fluid::Simulator sim(options, motion.domain, held_cup, nullptr, {});
    const double seeded = sim.FillSource(s.source.fill_volume_m3);
    const int total = sim.Count().total;
    double sim_onset = -1.0;
    int steps = 0;
    const auto start = std::chrono::steady_clock::now();
    fluid::StepReport r;
    // In frames of 1/60 s (the identification's samples): the volume left in the cup at the
    // end of each, for the reduced model's prediction of the same pour below.
    constexpr int kFrames = static_cast<int>(kSeconds * 60 + 0.5);
    std::vector<double> frame_theta, frame_volume;
    for (int frame = 1; frame <= kFrames; ++frame) {
      const double frame_end = frame / 60.0;
      while (sim.time() < frame_end - 1e-9) {
        r = sim.Step(frame_end - sim.time());
        ++steps;
        // Onset: the first 0.5 % of the liquid has left the cup.
        if (sim_onset < 0 && r.counts.in_source < 0.995 * total) {
          sim_onset = RadToDeg(fluid::TiltAngleAt(sim.time(), DegToRad(kTo), kSeconds));
        }
      }
      frame_theta.push_back(fluid::TiltAngleAt(frame_end, DegToRad(kTo), kSeconds));
      frame_volume.push_back(seeded * static_cast<double>(r.counts.in_source) / total);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf(
        "\n[3/5] full simulator (FLIP, dx %.0f mm, %d particles, %.0f ml): tilted about the lip to %.0f deg "
        "in %.1f s\n",
        kDx * 1e3, total, seeded * 1e6, kTo, kSeconds);
    std::printf(
        "  outflow began at %.0f deg (tables: %.0f deg); %.0f%% poured by %.0f deg; %d steps in %.1f s\n",
        sim_onset, onset_deg, 100.0 * (1.0 - static_cast<double>(r.counts.in_source) / total), kTo, steps,
        wall);
    // The same pour predicted by the identified reduced model (Eq. Pred on the same tilt,
    // turned about the same lip), against the simulator's volume frame by frame.
    model::Liquid liquid;
    liquid.density = s.liquid.density;
    liquid.viscosity = s.liquid.viscosity;
    const auto found = scene::FindShippedModel(source, liquid);
    if (!found) {
      std::printf(
          "\n[4/5] reduced model: no identified model of %s with this liquid in %s (make one with "
          "pourplan identify)\n",
          source.name().c_str(), (scene::DataDir() / "models").string().c_str());
    } else {
      const model::ModelCoefficients& m = found->second.Selected();
      const auto model_start = std::chrono::steady_clock::now();
      const std::vector<Eigen::Vector2d> lip(frame_theta.size(),
                                             Eigen::Vector2d(source.lip_radius(), source.height()));
      const double vol0 = std::min(seeded, tables.bounding_volume());
      const auto steps_m = model::Rollout(tables, m, frame_theta, 1.0 / 60, vol0, lip);
      const double model_wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - model_start).count();
      double model_onset = -1.0, worst = 0.0, worst_t = 0.0;
      for (std::size_t i = 0; i < steps_m.size(); ++i) {
        if (model_onset < 0 && steps_m[i].vol < 0.995 * vol0) model_onset = RadToDeg(frame_theta[i]);
        const double e = std::abs(steps_m[i].vol - frame_volume[i]) / seeded;
        if (e > worst) {
          worst = e;
          worst_t = (static_cast<double>(i) + 1) / 60;
        }
      }
      std::printf("\n[4/5] reduced model (%s form of %s): the same pour in %.2f ms\n",
                  model::ToString(m.form), found->first.filename().string().c_str(), model_wall * 1e3);
      if (model_onset < 0) {
        std::printf("  outflow never began (simulator: %.0f deg)", sim_onset);
      } else {
        std::printf("  outflow began at %.0f deg (simulator: %.0f deg)", model_onset, sim_onset);
      }
      std::printf("; %.0f%% poured by %.0f deg (simulator: %.0f%%)\n",
                  100.0 * (1.0 - steps_m.back().vol / vol0), kTo,
                  100.0 * (1.0 - frame_volume.back() / seeded));
      std::printf(
          "  largest difference in the volume poured: %.1f%% of the fill, at %.2f s (fitted at dx %.0f mm)\n",
          100.0 * worst, worst_t, found->second.dx * 1e3);
    }
  }
  // The planner (the paper's Algorithm 1) on the scene, with the same reduced model.
  {
    scene::PlanSetup setup = scene::BuildPlanSetup(s);
    const planner::PlanResult plan = planner::Plan(setup.problem, setup.planner);
    scene::PlanFileInfo info;
    info.scene_file = scene_file.string();
    info.scene = &s;
    info.model_file = setup.model_file.string();
    info.setup_seconds = setup.setup_seconds;
    info.seed_policy = planner::ToString(setup.planner.policy);
    const auto j = scene::PlanToJson(setup.problem, plan, info);
    const fs::path plan_file = fs::path(a.out_dir) / "plan.json",
                   pose_file = fs::path(a.out_dir) / "plan_poses.csv";
    WriteFileAtomically(plan_file, j.dump(1) + "\n");
    scene::SavePoseFile(pose_file, scene::PlanContainerPoses(setup.problem, plan.x),
                        "the demo plan's cup poses");
    const auto& ev = plan.evaluation;
    std::printf(
        "\n[5/5] SQP planner (%s penalty, %d waypoints over %.1f s): %s in %.3f s, %zu iterations (seed "
        "'%s')\n",
        planner::ToString(setup.problem.options.penalty), setup.problem.num_waypoints(),
        setup.problem.options.duration_s, j["status"].get<std::string>().c_str(), plan.planning_seconds,
        plan.summary.iterations.size(), plan.seed.c_str());
    std::printf(
        "  predicted: %.0f ml of %.0f ml poured during the motion, %.1f%% of it landing in the target\n",
        ev.poured_m3 * 1e6, setup.problem.fill_m3 * 1e6,
        ev.poured_m3 > 0 ? 100.0 * ev.into_target_m3 / ev.poured_m3 : 0.0);
    std::printf("  clearance %.1f mm (margin %.1f mm); largest joint speed %.0f%% of its limit\n",
                ev.min_clearance_m * 1e3, setup.problem.options.collision_margin_m * 1e3,
                100 * ev.max_velocity_ratio);
    std::printf("  wrote %s and %s (simulate scene --poses replays it)\n", plan_file.string().c_str(),
                pose_file.string().c_str());
  }
  std::printf(
      "\nThe demo grows with the pipeline: today it loads the scene, builds the source's tables,\n"
      "checks the arm against the world, pours the cup in the simulator, predicts the same pour\n"
      "with the identified reduced model and plans the pour; validation of the plan in the full\n"
      "simulator is next (docs/roadmap.md).\n");
  return kExitOk;
}

}  // namespace

void RegisterDemo(CLI::App& app, Action* action) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* demo = app.add_subcommand("demo", "Run the pipeline on the built-in demo scene");
  demo->add_option("--scene", args->scene, "Scene file [default: the built-in data/scenes/demo.yaml]");
  demo->add_option("--out", args->out_dir, "Folder for the outputs")->capture_default_str();
  demo->callback([action, args] { *action = [args] { return RunDemo(*args); }; });
}

}  // namespace pourplan::apps
