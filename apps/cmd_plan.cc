// pourplan plan: the trust-region SQP planner (the paper's Algorithm 1) on a scene.

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.h"
#include "interrupt.h"
#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/planner/planner.h"
#include "pourplan/scene/plan_file.h"
#include "pourplan/scene/plan_setup.h"
#include "pourplan/scene/pose_file.h"
#include "pourplan/scene/scene.h"

namespace pourplan::apps {
namespace {
namespace fs = std::filesystem;

struct PlanArgs {
  std::string scene;
  std::string out;
  std::string poses;
  bool json = false;
  bool parallel = false;
  bool verbose = false;
};

int RunPlan(const PlanArgs& a) {
  const scene::Scene s = scene::LoadSceneFile(a.scene);
  // Nothing the user gave is overwritten: the outputs may not be an input.
  for (const std::string* out : {&a.out, &a.poses}) {
    if (out->empty()) continue;
    CheckOutputFile(*out, out == &a.out ? "-o" : "--poses");
    if (SameFile(*out, a.scene) || (s.liquid.model && SameFile(*out, *s.liquid.model)))
      throw InputError(*out +
                       ": expected an output file, found an input of this run (the scene or its model)");
  }
  scene::PlanSetup setup = scene::BuildPlanSetup(s);
  setup.planner.parallel = a.parallel;
  InstallInterruptHandler();
  const bool tty = isatty(2) && !a.json;
  planner::IterationCallback progress = [&](const planner::SqpIteration& it) {
    if (a.verbose) {
      std::fprintf(stderr, "  iter %3d merit %.5g cost %.5g violation %.2f mm damping %.3g ratio %.3g %s\n",
                   it.iteration, it.merit, it.cost, it.violation * 1e3, it.damping, it.gain_ratio,
                   it.accepted ? "accepted" : "rejected");
    } else if (tty) {
      std::fprintf(stderr, "\r  SQP iteration %3d  merit %.5g  violation %.2f mm   ", it.iteration, it.merit,
                   it.violation * 1e3);
    }
    return !Interrupted();
  };
  const planner::PlanResult result = planner::Plan(setup.problem, setup.planner, progress);
  if (tty && !a.verbose) std::fprintf(stderr, "\r%70s\r", "");
  scene::PlanFileInfo info;
  info.scene_file = a.scene;
  info.scene = &s;
  info.model_file = setup.model_file.string();
  info.setup_seconds = setup.setup_seconds;
  info.seed_policy = planner::ToString(setup.planner.policy);
  const auto plan = scene::PlanToJson(setup.problem, result, info);
  if (!a.out.empty()) WriteFileAtomically(a.out, plan.dump(1) + "\n");
  if (!a.poses.empty()) {
    scene::SavePoseFile(a.poses, scene::PlanContainerPoses(setup.problem, result.x),
                        "the cup's poses along the plan of " + a.scene + " (pourplan plan)");
  }
  const std::string status = plan["status"];
  if (a.json) {
    std::printf("%s\n", scene::PlanSummaryJson(plan).dump(1).c_str());
  } else {
    std::printf("pourplan plan: %s (%s) in %.3f s (seed '%s', %zu SQP iterations; setup %.2f s)\n",
                status.c_str(), result.summary.message.c_str(), result.planning_seconds, result.seed.c_str(),
                result.summary.iterations.size(), setup.setup_seconds);
    const auto& ev = result.evaluation;
    std::printf(
        "  predicted: %.1f ml of %.1f ml poured (%.1f ml while held %.1f s after the motion), %.1f ml "
        "(%.1f%%) landing in the target",
        ev.poured_m3 * 1e6, setup.problem.fill_m3 * 1e6, ev.poured_after_motion_m3 * 1e6,
        setup.problem.options.hold_after_s, ev.into_target_m3 * 1e6,
        100.0 * ev.into_target_m3 / setup.problem.fill_m3);
    if (setup.problem.options.goal == planner::GoalMode::kAmount)
      std::printf("; requested %.1f ml", setup.problem.options.pour_volume_m3 * 1e6);
    std::printf("\n  clearance %.1f mm (margin %.1f mm), largest joint speed %.0f%% of its limit\n",
                ev.min_clearance_m * 1e3, setup.problem.options.collision_margin_m * 1e3,
                100 * ev.max_velocity_ratio);
    for (const auto& v : result.summary.violated)
      std::printf("  violated: %s by %.2f mm\n", v.what.c_str(), v.violation * 1e3);
    if (!a.out.empty()) std::printf("  wrote %s\n", a.out.c_str());
    if (!a.poses.empty()) std::printf("  wrote %s\n", a.poses.c_str());
  }
  if (Interrupted()) return kExitInterrupted;
  return status == "infeasible" || status == "failed" ? static_cast<int>(kExitFailure)
                                                      : static_cast<int>(kExitOk);
}

}  // namespace

void RegisterPlan(CLI::App& app, Action* action) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd =
      app.add_subcommand("plan", "Plan a pour for a scene (trust-region SQP, the paper's Algorithm 1)");
  cmd->add_option("scene", args->scene, "Scene file (YAML, docs/scene.md)")->required();
  cmd->add_option("-o,--output", args->out, "Plan file to write (JSON, pourplan.plan/1)");
  cmd->add_option("--poses", args->poses,
                  "Also write the cup's poses at 200 Hz (for simulate scene --poses)");
  cmd->add_flag("--json", args->json, "Print a one-object JSON summary instead of text");
  cmd->add_flag("--parallel", args->parallel, "Run the seeds in parallel (TBB)");
  cmd->add_flag("-v,--verbose", args->verbose, "Print every SQP iteration");
  cmd->callback([action, args] { *action = [args] { return RunPlan(*args); }; });
}

}  // namespace pourplan::apps
