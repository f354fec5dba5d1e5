// pourplan demo: the main job on the built-in scene: tables, the arm, a plan, its validation.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <utility>
#include <vector>

#include "commands.h"
#include "interrupt.h"
#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/format.h"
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
#include "pourplan/scene/particle_frames.h"
#include "pourplan/scene/plan_file.h"
#include "pourplan/scene/plan_setup.h"
#include "pourplan/scene/pose_file.h"
#include "pourplan/scene/report_html.h"
#include "pourplan/scene/scene.h"
#include "pourplan/scene/scene_world.h"
#include "pourplan/scene/validation.h"
#include "pourplan/scene/view_data.h"
#include "table_output.h"
#include "validation_options.h"
#include "view_folder.h"

namespace pourplan::apps {
namespace {
namespace fs = std::filesystem;

struct DemoArgs {
  std::string scene;
  std::string out_dir = "pourplan-demo";
  double dx = 0.0;
  bool dx_given = false;
};

int RunDemo(const DemoArgs& a) {
  if (a.dx_given) ValidateDxOption(a.dx);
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

  // Everything that can be refused is, before any output: the plan's setup loads the model,
  // and every file the demo writes must be new or a regular file.
  scene::PlanSetup setup = scene::BuildPlanSetup(s);
  std::vector<std::string> outputs = TablePlotNames(source.name());
  for (const char* f : {"plan.json", "plan_poses.csv", "report.json", "report.html"}) outputs.push_back(f);
  outputs.push_back(source.name() + ".tables.json");
  outputs.push_back(scene::kParticleFramesFileName);
  CheckOutputDirectory(a.out_dir, "--out", outputs);
  // The web viewer's folder, when its bundle is built (the C++ build does not need it).
  std::optional<fs::path> bundle;
  std::string viewer_note;
  try {
    bundle = ViewerBundleDir(POURPLAN_VIEWER_DIR);
  } catch (const RunFailure& e) {
    viewer_note = std::string(e.what()).substr(std::string("pourplan view: ").size());
  }
  const fs::path view_dir = fs::path(a.out_dir) / "view";
  if (bundle) CheckViewFolder(view_dir, {scene_file.string()});
  EnsureDirectory(a.out_dir);
  geometry::TableBuildSummary summary;
  const auto tables = geometry::ContainerTables::Build(source, {}, &summary);
  const fs::path table_file = fs::path(a.out_dir) / (source.name() + ".tables.json");
  tables.Save(table_file);
  std::printf("\n[1/4] container tables: %s\n", summary.BriefReport().c_str());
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
      "\n[2/4] robot: %s, %d joints; at the start the cup is at (%.3f, %.3f, %.3f) m, tilted %.1f deg\n",
      arm.name().c_str(), arm.num_dofs(), cup.x(), cup.y(), cup.z(), RadToDeg(tilt.theta));
  if (closest != nullptr) {
    std::printf("  closest pair: %s and %s, %.1f mm apart\n", bodies.name(closest->robot_body).c_str(),
                world.name(closest->obstacle).c_str(), closest->distance * 1e3);
  }
  // The planner (the paper's Algorithm 1) on the scene, with the same reduced model.
  {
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
        "\n[3/4] SQP planner (%s penalty, %d waypoints over %.1f s): %s in %.3f s, %zu iterations (seed "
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
    std::printf("  wrote %s and %s\n", plan_file.string().c_str(), pose_file.string().c_str());

    // Validation: the plan replayed in the full simulator.
    const scene::LoadedPlan loaded = scene::ParsePlan(j, plan_file.string());
    scene::ValidationOptions o;
    o.dx_m = a.dx_given ? a.dx : s.validation.dx_m;
    o.dx_origin = a.dx_given ? "--dx" : scene_file.string() + ": validation.dx_m";
    o.settle_s = s.validation.settle_s;
    o.max_settle_s = std::max(o.settle_s, 5.0);
    o.view_frames_file = fs::path(a.out_dir) / scene::kParticleFramesFileName;
    InstallInterruptHandler();
    const bool tty = isatty(2);
    const scene::ValidationReport r =
        scene::ValidatePlan(s, loaded, o, [&](const fluid::StepReport& step, double end) {
          if (tty)
            std::fprintf(stderr,
                         "\r  simulating: t %.2f / %.2f s, in the cup %4.1f%%, in the target %4.1f%%   ",
                         step.time, end, 100.0 * step.counts.in_source / std::max(1, step.counts.total),
                         100.0 * step.counts.in_target / std::max(1, step.counts.total));
          return !Interrupted();
        });
    if (tty) std::fprintf(stderr, "\r%80s\r", "");
    if (r.stop == scene::ValidationStop::kFailed) {
      std::fprintf(stderr, "pourplan demo: validation: %s\n", r.failure.c_str());
      return kExitFailure;
    }
    const fs::path report_file = fs::path(a.out_dir) / "report.json",
                   html_file = fs::path(a.out_dir) / "report.html";
    const auto report_json = scene::ValidationToJson(r, scene_file.string(), plan_file.string());
    WriteFileAtomically(report_file, report_json.dump(1) + "\n");
    if (bundle && !Interrupted())
      WriteViewFolder(
          view_dir, *bundle,
          scene::BuildViewData(s, j, loaded, plan_file.string(), report_json, report_file.string()),
          ReadFile(r.view_frames_file));
    WriteFileAtomically(html_file, scene::ValidationHtmlReport(
                                       s, loaded, r, plan.planning_seconds, bundle ? "view/index.html" : "",
                                       bundle ? "" : "No web viewer: " + viewer_note));
    std::printf(
        "\n[4/4] validation in the full simulator (FLIP, dx %.1f mm, %d particles): %.1f s simulated in %.1f "
        "s\n",
        r.dx_m * 1e3, r.particles_total, r.simulated_seconds, r.validation_seconds);
    std::printf(
        "  quality %.1f%% in the target (predicted %.1f%%), spilled %.1f%%, left in the cup %.1f%%, in "
        "flight %.1f%%\n",
        100 * r.fraction_in_target, 100 * r.predicted_in_target, 100 * r.fraction_spilled,
        100 * r.fraction_in_source, 100 * r.fraction_in_flight);
    std::printf("  the cup's volume, predicted against simulated: largest difference %.1f%% of the fill\n",
                100 * r.max_volume_error);
    std::printf("  wrote %s and %s (open it in a browser)\n", report_file.string().c_str(),
                html_file.string().c_str());
    if (bundle)
      std::printf("  wrote the web viewer to %s (open it in a browser)\n",
                  (view_dir / "index.html").string().c_str());
    else
      std::printf("  no web viewer: %s\n", viewer_note.c_str());
    std::printf("\nplanning %.3f s, validation %.1f s, quality %.1f%%, spilled %.1f%%\n",
                plan.planning_seconds, r.validation_seconds, 100 * r.fraction_in_target,
                100 * r.fraction_spilled);
    if (Interrupted()) return kExitInterrupted;
  }
  return kExitOk;
}

}  // namespace

void RegisterDemo(CLI::App& app, Action* action) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* demo = app.add_subcommand("demo", "Run the pipeline on the built-in demo scene");
  demo->add_option("--scene", args->scene, "Scene file [default: the built-in data/scenes/demo.yaml]");
  demo->add_option("--out", args->out_dir, "Folder for the outputs")->capture_default_str();
  demo->add_option("--dx", args->dx, "Validation cell size [m] (default: the scene's validation.dx_m)")
      ->each([args](const std::string&) { args->dx_given = true; });
  demo->callback([action, args] { *action = [args] { return RunDemo(*args); }; });
}

}  // namespace pourplan::apps
