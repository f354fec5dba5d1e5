// pourplan validate: replay a plan in the full simulator and report where the liquid lands.

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.h"
#include "interrupt.h"
#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/format.h"
#include "pourplan/scene/particle_frames.h"
#include "pourplan/scene/plan_file.h"
#include "pourplan/scene/scene.h"
#include "pourplan/scene/validation.h"
#include "validation_options.h"

namespace pourplan::apps {
namespace {
namespace fs = std::filesystem;

struct ValidateArgs {
  std::string scene, plan, out, frames_dir, transfer = "flip", walls = "hold";
  double dx = std::nan("");              // NaN: the scene's validation.dx_m
  double settle_seconds = std::nan("");  // NaN: the scene's validation.settle_s
  double max_settle_seconds = std::nan("");
  double fps = 30.0, view_fps = 10.0;
  int view_particles = 3000;
  double min_quality = 0.0;
  double wall_friction = 0.0;
  double cfl = fluid::kDefaultCfl;
  double cfl_outliers = 0.0;
  bool json = false;
  // Whether the user gave the option (NaN given on the command line is refused, not a default).
  bool dx_given = false, settle_given = false, max_settle_given = false;
};

void RequireFinite(const char* option, double value, bool given) {
  if (given && !std::isfinite(value))
    throw InputError(std::string(option) + ": expected a finite number, found " + FormatNumber(value));
}

int RunValidate(const ValidateArgs& a) {
  RequireFinite("--dx", a.dx, a.dx_given);
  RequireFinite("--settle-seconds", a.settle_seconds, a.settle_given);
  RequireFinite("--max-settle-seconds", a.max_settle_seconds, a.max_settle_given);
  if (!(a.min_quality >= 0 && a.min_quality <= 1))
    throw InputError("--min-quality: expected a share in [0, 1], found " + FormatNumber(a.min_quality));
  CheckWallFriction(a.wall_friction);
  CheckCfl(a.cfl);
  CheckCflOutliers(a.cfl_outliers);
  const scene::Scene sc = scene::LoadSceneFile(a.scene);
  const scene::LoadedPlan plan = scene::LoadPlanFile(a.plan);
  scene::CheckPlanMatchesScene(sc, plan, a.plan);
  for (const std::string* out : {&a.out}) {
    if (out->empty()) continue;
    CheckOutputFile(*out, "-o");
    if (SameFile(*out, a.scene) || SameFile(*out, a.plan))
      throw InputError(*out +
                       ": expected an output file, found an input of this run (the scene or the plan)");
  }
  scene::ValidationOptions o;
  o.dx_m = a.dx_given ? a.dx : sc.validation.dx_m;
  o.dx_origin = a.dx_given ? "--dx" : a.scene + ": validation.dx_m";
  o.settle_s = a.settle_given ? a.settle_seconds : sc.validation.settle_s;
  o.max_settle_s = a.max_settle_given ? a.max_settle_seconds : std::max(o.settle_s, 5.0);
  o.transfer = ParseTransfer(a.transfer);
  o.separating_walls = ParseWalls(a.walls);
  o.wall_friction = a.wall_friction;
  o.cfl = a.cfl;
  o.cfl_outliers = a.cfl_outliers;
  o.frames_dir = a.frames_dir;
  if (!a.frames_dir.empty()) o.view_frames_file = fs::path(a.frames_dir) / scene::kParticleFramesFileName;
  o.fps = a.fps;
  o.view_fps = a.view_fps;
  o.view_particles = a.view_particles;
  ValidateValidationOptions(o);
  if (!a.frames_dir.empty() && (SameFile(a.frames_dir, a.scene) || SameFile(a.frames_dir, a.plan)))
    throw InputError(a.frames_dir + ": expected a folder for frames, found an input file");
  if (!a.frames_dir.empty()) CheckOutputDirectory(a.frames_dir, "--out", {scene::kParticleFramesFileName});

  InstallInterruptHandler();
  const bool tty = isatty(2) && !a.json;
  scene::ValidationProgress progress = [&](const fluid::StepReport& step, double end_time) {
    if (tty) {
      const double f = std::clamp(step.time / std::max(end_time, 1e-9), 0.0, 1.0);
      const int bars = static_cast<int>(30 * f);
      const int total = std::max(1, step.counts.total);
      std::fprintf(stderr, "\r[%-30s] %3.0f%%  t %.2f/%.2f s  in the cup %4.1f%%  in the target %4.1f%%   ",
                   std::string(static_cast<std::size_t>(bars), '=').c_str(), 100 * f, step.time, end_time,
                   100.0 * step.counts.in_source / total, 100.0 * step.counts.in_target / total);
    }
    return !Interrupted();
  };
  const scene::ValidationReport r = scene::ValidatePlan(sc, plan, o, progress);
  if (tty) std::fprintf(stderr, "\n");
  const auto j = scene::ValidationToJson(r, a.scene, a.plan);
  if (!a.out.empty()) WriteFileAtomically(a.out, j.dump(1) + "\n");
  if (a.json) {
    nlohmann::ordered_json brief;
    for (auto it = j.begin(); it != j.end(); ++it)
      if (it.key() != "series" && it.key() != "landing") brief[it.key()] = *it;
    std::printf("%s\n", brief.dump(1).c_str());
  } else {
    std::printf("pourplan validate: %s\n", r.BriefReport().c_str());
    std::printf(
        "  the cup's volume against the plan's prediction: largest error %.1f %% of the fill, %+.1f %% at "
        "the "
        "prediction's end\n",
        100 * r.max_volume_error, 100 * r.final_volume_error);
    for (const auto& s : r.spilled)
      std::printf("  spilled: %.2f %% %s %s\n", 100 * s.fraction, s.where == "left the domain" ? "" : "on",
                  s.where.c_str());
    if (r.stop != scene::ValidationStop::kSettled) std::printf("  stopped: %s\n", scene::ToString(r.stop));
    if (!a.out.empty()) std::printf("  wrote %s\n", a.out.c_str());
    if (!a.frames_dir.empty())
      std::printf("  wrote %d VTK frames to %s and %d packed frames for pourplan view to %s\n", r.frames,
                  a.frames_dir.c_str(), r.view_frames, r.view_frames_file.string().c_str());
  }
  if (Interrupted()) return kExitInterrupted;
  if (r.stop == scene::ValidationStop::kFailed) {
    std::fprintf(stderr, "pourplan validate: %s\n", r.failure.c_str());
    return kExitFailure;
  }
  return r.quality() + 1e-12 < a.min_quality ? static_cast<int>(kExitFailure) : static_cast<int>(kExitOk);
}

}  // namespace

void RegisterValidate(CLI::App& app, Action* action) {
  auto args = std::make_shared<ValidateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "validate",
      "Replay a plan in the full simulator and report where the liquid lands (docs/validation.md)");
  cmd->add_option("scene", args->scene, "Scene file (YAML) the plan was made for")->required();
  cmd->add_option("plan", args->plan, "Plan file (JSON, pourplan.plan/1, from pourplan plan)")->required();
  cmd->add_option("-o,--output", args->out, "Report file to write (JSON, pourplan.validation/1)");
  cmd->add_option("--dx", args->dx, "Cell size [m] (default: the scene's validation.dx_m)")
      ->each([args](const std::string&) { args->dx_given = true; });
  cmd->add_option(
         "--settle-seconds", args->settle_seconds,
         "Simulated at least this long after the motion [s] (default: the scene's validation.settle_s)")
      ->each([args](const std::string&) { args->settle_given = true; });
  cmd->add_option("--max-settle-seconds", args->max_settle_seconds,
                  "...and on until nothing is in flight, at most this long [s] (default: max(settle, 5))")
      ->each([args](const std::string&) { args->max_settle_given = true; });
  cmd->add_option(
      "--out", args->frames_dir,
      "Folder for VTK particle frames (ParaView) and the viewer's packed frames (particles.frames)");
  cmd->add_option("--fps", args->fps, "VTK frames per simulated second")->capture_default_str();
  cmd->add_option("--view-fps", args->view_fps, "Packed frames for pourplan view per simulated second")
      ->capture_default_str();
  cmd->add_option("--view-particles", args->view_particles, "At most this many particles per packed frame")
      ->capture_default_str();
  cmd->add_option("--transfer", args->transfer, "Particle-grid transfers: flip or apic")
      ->capture_default_str();
  cmd->add_option("--walls", args->walls, kWallsHelp)->capture_default_str();
  cmd->add_option("--wall-friction", args->wall_friction, kWallFrictionHelp)->capture_default_str();
  cmd->add_option("--cfl", args->cfl, kCflHelp)->capture_default_str();
  cmd->add_option("--cfl-outliers", args->cfl_outliers, kCflOutliersHelp)->capture_default_str();
  cmd->add_option("--min-quality", args->min_quality,
                  "Exit with 1 when the share landed in the target is below this [0, 1]")
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "Print the report (without its time series) as JSON instead of text");
  cmd->callback([action, args] { *action = [args] { return RunValidate(*args); }; });
}

}  // namespace pourplan::apps
