// pourplan simulate tilt | scene: the full 3D liquid simulator on a tilt test or a scene.

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "commands.h"
#include "interrupt.h"
#include "validation_options.h"
#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/format.h"
#include "pourplan/common/math.h"
#include "pourplan/fluid/output.h"
#include "pourplan/fluid/simulator.h"
#include "pourplan/fluid/tilt_motion.h"
#include "pourplan/scene/container_file.h"
#include "pourplan/scene/fluid_world.h"
#include "pourplan/scene/pose_file.h"
#include "pourplan/scene/scene.h"

namespace pourplan::apps {
namespace {
namespace fs = std::filesystem;

// The longest stretch of simulated time an option may ask for (docs/cli.md): ten minutes of
// liquid is hours of computing; inf and nan are refused with it.
constexpr double kMaxSimulatedSeconds = 600.0;

[[noreturn]] void Bad(const std::string& option, const std::string& expected, double found) {
  throw InputError(option + ": expected " + expected + ", found " + FormatNumber(found));
}

// What the two subcommands share: outputs, the step loop, progress and the summary.
struct Outputs {
  std::string out_dir;
  double fps = 30.0;
  bool json = false;
};

struct RunSummary {
  int steps = 0, frames = 0, unconverged = 0;
  long long separated_cells = 0;  // over all steps: cells the walls let go (separating walls)
  double wall_seconds = 0.0;
  double max_volume_drift = 0.0;  // largest |1 / density ratio - 1| over the measurable steps
  fluid::ParticleCounts counts;
  std::string failure;  // the simulator's, when the run blew up
};

RunSummary Run(fluid::Simulator& sim, double end_time, const Outputs& o) {
  std::ofstream csv;
  if (!o.out_dir.empty()) {
    CheckOutputDirectory(o.out_dir, "--out", {"steps.csv"});
    EnsureDirectory(o.out_dir);
    csv.open(fs::path(o.out_dir) / "steps.csv");
    if (!csv) throw InputError(o.out_dir + ": cannot write steps.csv");
    csv << fluid::StepCsvHeader();
  }
  InstallInterruptHandler();
  const bool tty = isatty(2) && !o.json;
  const auto start = std::chrono::steady_clock::now();
  const double t0 = sim.time(), duration = end_time - t0;
  RunSummary s;
  double next_frame = t0;
  auto write_frame = [&] {
    if (o.out_dir.empty()) return;
    char name[32];
    std::snprintf(name, sizeof(name), "particles_%05d.vtk", s.frames++);
    fluid::WriteParticlesVtk(sim, fs::path(o.out_dir) / name);
  };
  write_frame();
  next_frame += 1.0 / o.fps;
  fluid::StepReport last;
  while (sim.time() < end_time - 1e-9 && !Interrupted()) {
    last = sim.Step(end_time - sim.time());
    if (!last.failure.empty()) {
      s.failure = last.failure;
      break;
    }
    ++s.steps;
    if (!last.pressure_converged) ++s.unconverged;
    s.separated_cells += last.separated_cells;
    if (!std::isnan(last.density_ratio)) {
      s.max_volume_drift = std::max(s.max_volume_drift, std::abs(1.0 / last.density_ratio - 1.0));
    }
    if (csv) {
      csv << fluid::StepCsvRow(last, sim.particle_volume());
      csv.flush();
    }
    if (sim.time() >= next_frame - 1e-9) {
      write_frame();
      next_frame += 1.0 / o.fps;
    }
    if (tty) {
      const double f = (sim.time() - t0) / duration;
      const int bars = static_cast<int>(30 * f);
      const int total = std::max(1, last.counts.total);
      std::fprintf(
          stderr, "\r[%-30s] %3.0f%%  t %.2f/%.2f s  step %d  in the source %4.1f%%  in the target %4.1f%%",
          std::string(static_cast<std::size_t>(bars), '=').c_str(), 100 * f, sim.time() - t0, duration,
          s.steps, 100.0 * last.counts.in_source / total, 100.0 * last.counts.in_target / total);
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  s.counts = sim.Count();
  return s;
}

nlohmann::ordered_json SummaryJson(const fluid::Simulator& sim, const RunSummary& s) {
  const fluid::ParticleCounts& c = s.counts;
  const double total = std::max(1, c.total);
  nlohmann::ordered_json j;
  j["particles_total"] = c.total;
  j["particles_in_source"] = c.in_source;
  j["particles_in_target"] = c.in_target;
  j["particles_spilled"] = c.spilled;
  j["particles_in_solid"] = c.in_solid;
  j["volume_in_source_m3"] = c.in_source * sim.particle_volume();
  j["steps"] = s.steps;
  j["wall_seconds"] = s.wall_seconds;
  j["particles_in_flight"] = c.in_flight;
  j["fraction_in_source"] = c.in_source / total;
  j["fraction_in_target"] = c.in_target / total;
  j["fraction_spilled"] = c.spilled / total;
  j["simulated_seconds"] = sim.time();
  j["max_volume_drift"] = s.max_volume_drift;
  j["interrupted"] = Interrupted();
  j["pressure_unconverged_steps"] = s.unconverged;
  j["separated_cells"] = s.separated_cells;
  j["failure"] = s.failure.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(s.failure);
  return j;
}

void PrintCounts(const RunSummary& s, const Outputs& o) {
  const fluid::ParticleCounts& c = s.counts;
  const double total = std::max(1, c.total);
  std::printf(
      "  particles %d: in the source %d (%.1f%%), in the target %d (%.1f%%), in flight or elsewhere %d, "
      "spilled (left the domain) %d, inside solids %d\n",
      c.total, c.in_source, 100.0 * c.in_source / total, c.in_target, 100.0 * c.in_target / total,
      c.in_flight, c.spilled, c.in_solid);
  std::printf("  largest volume drift %.2f%%\n", 100 * s.max_volume_drift);
  if (s.unconverged > 0) std::printf("  pressure solve did not converge in %d steps\n", s.unconverged);
  if (!o.out_dir.empty())
    std::printf("  wrote %s/steps.csv and %d VTK frames\n", o.out_dir.c_str(), s.frames);
}

// A blow-up is said on stderr (one line) and exits 1, after the summary of what was done.
int ExitCode(const RunSummary& s) {
  if (!s.failure.empty()) {
    std::fprintf(stderr, "pourplan simulate: %s\n", s.failure.c_str());
    return kExitFailure;
  }
  return Interrupted() ? static_cast<int>(kExitInterrupted) : static_cast<int>(kExitOk);
}

// The simulator's errors about dx ("simulator options: dx: ...", "simulator: dx: ..." when
// the box holds too many cells), in the words of where dx came from ("--dx: ...", and
// "--dx 1e-05: ..." where the message does not give the value).
template <class F>
auto NamingDx(const std::string& origin, double dx, F&& f) {
  try {
    return f();
  } catch (const InputError& e) {
    fluid::RethrowNamingDx(e, origin, dx);
  }
}

// The simulator's refusal of a motion too fast for it ("simulator: motion: a wall moves at
// ..."), in the words of what gave the motion (the tilt's duration, the pose file).
template <class F>
auto NamingMotion(const std::string& origin, F&& f) {
  try {
    return f();
  } catch (const InputError& e) {
    const std::string m = e.what(), prefix = "simulator: motion: ";
    if (m.rfind(prefix, 0) == 0) throw InputError(origin + ": " + m.substr(prefix.size()));
    throw;
  }
}

void ValidateOutputs(const Outputs& o) {
  if (!(o.fps > 0 && o.fps <= 1000)) Bad("--fps", "a frame rate in (0, 1000]", o.fps);
}

// ---- simulate tilt ---------------------------------------------------------------------------
struct TiltArgs {
  std::string container;
  double fill_fraction = 0.5;
  double to_deg = 120.0;
  double tilt_seconds = 3.0;
  double hold_seconds = 1.0;
  double dx = 0.005;
  double viscosity = 0.0;
  std::string pivot = "lip";
  std::string transfer = "flip";
  std::string walls = "hold";
  double wall_friction = 0.0;
  double cfl = fluid::kDefaultCfl;
  double cfl_outliers = 0.0;
  Outputs out;
};

int RunTilt(const TiltArgs& a) {
  const geometry::Container container = scene::LoadContainerArgument(a.container);
  if (!(a.fill_fraction > 0 && a.fill_fraction <= 1))
    Bad("--fill-fraction", "a fraction in (0, 1]", a.fill_fraction);
  if (!(a.to_deg >= 0 && a.to_deg <= 180)) Bad("--to-deg", "a tilt in [0, 180] degrees", a.to_deg);
  if (!(a.tilt_seconds > 0 && a.tilt_seconds <= kMaxSimulatedSeconds))
    Bad("--tilt-seconds", "a time in (0, 600] s", a.tilt_seconds);
  if (!(a.hold_seconds >= 0 && a.hold_seconds <= kMaxSimulatedSeconds))
    Bad("--hold-seconds", "a time in [0, 600] s", a.hold_seconds);
  if (!(a.viscosity >= 0 && a.viscosity <= fluid::kMaxLiquidViscosity))
    Bad("--viscosity", "a dynamic viscosity in [0, " + FormatNumber(fluid::kMaxLiquidViscosity) + "] Pa s",
        a.viscosity);
  ValidateOutputs(a.out);
  fluid::TiltPivot pivot = fluid::TiltPivot::kLip;
  if (!fluid::ParseTiltPivot(a.pivot, &pivot)) {
    throw InputError("--pivot: expected lip or center, found '" + a.pivot + "'");
  }
  fluid::SimulatorOptions options;
  options.dx = a.dx;
  options.viscosity = a.viscosity;
  options.transfer = ParseTransfer(a.transfer);
  options.separating_walls = ParseWalls(a.walls);
  options.wall_friction = CheckWallFriction(a.wall_friction);
  options.cfl = CheckCfl(a.cfl);
  options.cfl_outliers = CheckCflOutliers(a.cfl_outliers);
  NamingDx("--dx", a.dx, [&] { options.Validate(); });

  const fluid::TiltMotion motion =
      fluid::MakeTiltMotion(container, DegToRad(a.to_deg), a.tilt_seconds, pivot, a.dx);
  auto source = std::make_shared<fluid::ContainerSolid>("source", container, motion.trajectory);
  const auto made = NamingMotion("--tilt-seconds " + FormatNumber(a.tilt_seconds), [&] {
    return NamingDx("--dx", a.dx, [&] {
      return std::make_unique<fluid::Simulator>(options, motion.domain, source, nullptr,
                                                std::vector<std::shared_ptr<const fluid::Solid>>{});
    });
  });
  fluid::Simulator& sim = *made;
  sim.FillSource(a.fill_fraction * container.bounding_volume());
  const RunSummary s = Run(sim, a.tilt_seconds + a.hold_seconds, a.out);
  if (a.out.json) {
    std::printf("%s\n", SummaryJson(sim, s).dump().c_str());
  } else {
    std::printf("%s: tilted to %.0f deg over %.2f s, held %.2f s, dx %.4g m: %d steps in %.1f s%s\n",
                container.name().c_str(), a.to_deg, a.tilt_seconds, a.hold_seconds, a.dx, s.steps,
                s.wall_seconds, Interrupted() ? " (interrupted)" : "");
    PrintCounts(s, a.out);
  }
  return ExitCode(s);
}

// ---- simulate scene --------------------------------------------------------------------------
struct SceneArgs {
  std::string scene;
  std::string poses;
  double dx = std::nan("");  // the scene's validation.dx_m unless dx_option was given
  CLI::Option* dx_option = nullptr;
  double settle_seconds = std::nan("");  // NaN: the scene's validation.settle_s
  std::string transfer = "flip";
  std::string walls = "hold";
  double wall_friction = 0.0;
  double cfl = fluid::kDefaultCfl;
  double cfl_outliers = 0.0;
  Outputs out;
};

int RunScene(const SceneArgs& a) {
  const scene::Scene sc = scene::LoadSceneFile(a.scene);
  const scene::PoseSamples poses = scene::LoadPoseFile(a.poses);
  // A given --dx is checked as given (nan and inf are refused there), never replaced.
  const double dx = a.dx_option != nullptr && a.dx_option->count() > 0 ? a.dx : sc.validation.dx_m;
  const double settle = std::isnan(a.settle_seconds) ? sc.validation.settle_s : a.settle_seconds;
  if (!(settle >= 0 && settle <= kMaxSimulatedSeconds))
    Bad("--settle-seconds", "a time in [0, 600] s", settle);
  ValidateOutputs(a.out);
  // The fill is level in the container's frame: the container must start upright.
  const double tilt = RadToDeg(std::acos(std::clamp(poses.poses.front().rotation().col(2).z(), -1.0, 1.0)));
  if (tilt > 2.0) {
    throw InputError(a.poses +
                     ": first pose: expected the container upright (its axis within 2 deg of world z), "
                     "found it tilted " +
                     FormatNumber(tilt) + " deg");
  }
  fluid::SimulatorOptions options;
  options.dx = dx;
  options.density = sc.liquid.density;
  options.viscosity = sc.liquid.viscosity;
  options.transfer = ParseTransfer(a.transfer);
  options.separating_walls = ParseWalls(a.walls);
  options.wall_friction = CheckWallFriction(a.wall_friction);
  options.cfl = CheckCfl(a.cfl);
  options.cfl_outliers = CheckCflOutliers(a.cfl_outliers);
  const std::string dx_origin = a.dx_option != nullptr && a.dx_option->count() > 0
                                    ? std::string("--dx")
                                    : a.scene + ": validation.dx_m";
  NamingDx(dx_origin, dx, [&] { options.Validate(); });
  const scene::FluidWorld world = scene::BuildFluidWorld(sc, poses.Trajectory(), dx);
  const auto made = NamingMotion(a.poses, [&] {
    return NamingDx(dx_origin, dx, [&] {
      return std::make_unique<fluid::Simulator>(options, world.domain, world.source, world.target,
                                                world.obstacles);
    });
  });
  fluid::Simulator& sim = *made;
  sim.FillSource(sc.source.fill_volume_m3);
  const double end_time = poses.times.back() + settle;
  const RunSummary s = Run(sim, end_time, a.out);
  if (a.out.json) {
    std::printf("%s\n", SummaryJson(sim, s).dump().c_str());
  } else {
    const Eigen::Vector3d size = sim.domain().sizes();
    std::printf(
        "%s: %zu poses over %.2f s, settled %.2f s, dx %.4g m, domain %.2f x %.2f x %.2f m: %d steps in %.1f "
        "s%s\n",
        sc.name.c_str(), poses.times.size(), poses.times.back() - poses.times.front(), settle, dx, size.x(),
        size.y(), size.z(), s.steps, s.wall_seconds, Interrupted() ? " (interrupted)" : "");
    PrintCounts(s, a.out);
  }
  return ExitCode(s);
}

void AddOutputs(CLI::App* cmd, Outputs* o) {
  cmd->add_option("--out", o->out_dir, "Folder for steps.csv and VTK particle frames");
  cmd->add_option("--fps", o->fps, "VTK frames per simulated second")->capture_default_str();
  cmd->add_flag("--json", o->json, "Print one JSON object instead of text");
}

}  // namespace

void RegisterSimulate(CLI::App& app, Action* action) {
  CLI::App* sim = app.add_subcommand("simulate", "Run the full 3D FLIP liquid simulator");
  sim->require_subcommand(1);
  auto args = std::make_shared<TiltArgs>();
  CLI::App* tilt =
      sim->add_subcommand("tilt", "Fill a container, tilt it from upright, hold it, and count the liquid");
  tilt->add_option("container", args->container, "Container file (YAML) or built-in name")->required();
  tilt->add_option("--fill-fraction", args->fill_fraction, "Liquid at the start, as a fraction of |B|")
      ->capture_default_str();
  tilt->add_option("--to-deg", args->to_deg, "Final tilt [deg]")->capture_default_str();
  tilt->add_option("--tilt-seconds", args->tilt_seconds, "Time to reach the final tilt [s]")
      ->capture_default_str();
  tilt->add_option("--hold-seconds", args->hold_seconds, "Time held at the final tilt [s]")
      ->capture_default_str();
  tilt->add_option("--dx", args->dx, "Cell size [m]")->capture_default_str();
  tilt->add_option("--viscosity", args->viscosity, "Dynamic viscosity [Pa s] (0: inviscid)")
      ->capture_default_str();
  tilt->add_option("--pivot", args->pivot, "Tilt about the lip or the center")->capture_default_str();
  tilt->add_option("--transfer", args->transfer, "Particle-grid transfers: flip or apic")
      ->capture_default_str();
  tilt->add_option("--walls", args->walls, kWallsHelp)->capture_default_str();
  tilt->add_option("--wall-friction", args->wall_friction, kWallFrictionHelp)->capture_default_str();
  tilt->add_option("--cfl", args->cfl, kCflHelp)->capture_default_str();
  tilt->add_option("--cfl-outliers", args->cfl_outliers, kCflOutliersHelp)->capture_default_str();
  AddOutputs(tilt, &args->out);
  tilt->callback([action, args] { *action = [args] { return RunTilt(*args); }; });

  auto sargs = std::make_shared<SceneArgs>();
  CLI::App* scene = sim->add_subcommand(
      "scene", "Simulate a scene: the source container follows a pose file, then the liquid settles");
  scene->add_option("scene", sargs->scene, "Scene file (YAML)")->required();
  scene->add_option("--poses", sargs->poses, "Pose file (CSV: t,x,y,z,qw,qx,qy,qz; docs/scene.md)")
      ->required();
  sargs->dx_option =
      scene->add_option("--dx", sargs->dx, "Cell size [m] (default: the scene's validation.dx_m)");
  scene->add_option("--settle-seconds", sargs->settle_seconds,
                    "Simulated time after the last pose [s] (default: the scene's validation.settle_s)");
  scene->add_option("--transfer", sargs->transfer, "Particle-grid transfers: flip or apic")
      ->capture_default_str();
  scene->add_option("--walls", sargs->walls, kWallsHelp)->capture_default_str();
  scene->add_option("--wall-friction", sargs->wall_friction, kWallFrictionHelp)->capture_default_str();
  scene->add_option("--cfl", sargs->cfl, kCflHelp)->capture_default_str();
  scene->add_option("--cfl-outliers", sargs->cfl_outliers, kCflOutliersHelp)->capture_default_str();
  AddOutputs(scene, &sargs->out);
  scene->callback([action, sargs] { *action = [sargs] { return RunScene(*sargs); }; });
}

}  // namespace pourplan::apps
