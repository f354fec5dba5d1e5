// pourplan simulate tilt

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "interrupt.h"
#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/format.h"
#include "pourplan/common/math.h"
#include "pourplan/fluid/output.h"
#include "pourplan/fluid/simulator.h"
#include "pourplan/fluid/tilt_motion.h"
#include "pourplan/scene/container_file.h"

namespace pourplan::apps {
namespace {
namespace fs = std::filesystem;

struct TiltArgs {
  std::string container;
  double fill_fraction = 0.5;
  double to_deg = 120.0;
  double tilt_seconds = 3.0;
  double hold_seconds = 1.0;
  double dx = 0.005;
  std::string pivot = "lip";
  std::string out_dir;
  double fps = 30.0;
  bool json = false;
};

int RunTilt(const TiltArgs& a) {
  const geometry::Container container = scene::LoadContainerArgument(a.container);
  auto bad = [](const std::string& option, const std::string& expected, double found) {
    throw InputError(option + ": expected " + expected + ", found " + FormatNumber(found));
  };
  if (!(a.fill_fraction > 0 && a.fill_fraction <= 1))
    bad("--fill-fraction", "a fraction in (0, 1]", a.fill_fraction);
  if (!(a.to_deg >= 0 && a.to_deg <= 180)) bad("--to-deg", "a tilt in [0, 180] degrees", a.to_deg);
  if (!(a.tilt_seconds > 0)) bad("--tilt-seconds", "a time > 0 s", a.tilt_seconds);
  if (!(a.hold_seconds >= 0)) bad("--hold-seconds", "a time >= 0 s", a.hold_seconds);
  if (!(a.fps > 0)) bad("--fps", "a frame rate > 0", a.fps);
  if (a.pivot != "lip" && a.pivot != "center") {
    throw InputError("--pivot: expected lip or center, found '" + a.pivot + "'");
  }
  fluid::SimulatorOptions options;
  options.dx = a.dx;
  options.Validate();

  const double duration = a.tilt_seconds + a.hold_seconds;
  const fluid::TiltMotion motion =
      fluid::MakeTiltMotion(container, DegToRad(a.to_deg), a.tilt_seconds,
                            a.pivot == "lip" ? fluid::TiltPivot::kLip : fluid::TiltPivot::kCenter, a.dx);
  const Eigen::AlignedBox3d& domain = motion.domain;
  auto source = std::make_shared<fluid::ContainerSolid>("source", container, motion.trajectory);

  std::ofstream csv;
  if (!a.out_dir.empty()) {
    EnsureDirectory(a.out_dir);
    csv.open(fs::path(a.out_dir) / "steps.csv");
    if (!csv) throw InputError(a.out_dir + ": cannot write steps.csv");
    csv << fluid::StepCsvHeader();
  }
  fluid::Simulator sim(options, domain, source, nullptr, {});
  sim.FillSource(a.fill_fraction * container.bounding_volume());

  InstallInterruptHandler();
  const bool tty = isatty(2) && !a.json;
  const auto start = std::chrono::steady_clock::now();
  int steps = 0, frame = 0, unconverged = 0;
  double next_frame = 0.0;
  fluid::StepReport last;
  auto write_frame = [&] {
    if (a.out_dir.empty()) return;
    char name[32];
    std::snprintf(name, sizeof(name), "particles_%05d.vtk", frame++);
    fluid::WriteParticlesVtk(sim, fs::path(a.out_dir) / name);
  };
  write_frame();
  next_frame += 1.0 / a.fps;
  while (sim.time() < duration - 1e-9 && !Interrupted()) {
    last = sim.Step(duration - sim.time());
    ++steps;
    if (!last.pressure_converged) ++unconverged;
    if (csv) {
      csv << fluid::StepCsvRow(last, sim.particle_volume());
      csv.flush();
    }
    if (sim.time() >= next_frame - 1e-9) {
      write_frame();
      next_frame += 1.0 / a.fps;
    }
    if (tty) {
      const double f = sim.time() / duration;
      const int bars = static_cast<int>(30 * f);
      std::fprintf(stderr, "\r[%-30s] %3.0f%%  t %.2f/%.2f s  step %d  in the cup %4.1f%%",
                   std::string(bars, '=').c_str(), 100 * f, sim.time(), duration, steps,
                   100.0 * last.counts.in_source / std::max(1, last.counts.total));
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const fluid::ParticleCounts c = sim.Count();
  if (a.json) {
    nlohmann::ordered_json j;
    j["particles_total"] = c.total;
    j["particles_in_source"] = c.in_source;
    j["particles_in_target"] = c.in_target;
    j["particles_spilled"] = c.spilled;
    j["particles_in_solid"] = c.in_solid;
    j["volume_in_source_m3"] = c.in_source * sim.particle_volume();
    j["steps"] = steps;
    j["wall_seconds"] = wall;
    j["particles_in_flight"] = c.in_flight;
    j["simulated_seconds"] = sim.time();
    j["interrupted"] = Interrupted();
    j["pressure_unconverged_steps"] = unconverged;
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("%s: tilted to %.0f deg over %.2f s, held %.2f s, dx %.4g m: %d steps in %.1f s%s\n",
                container.name().c_str(), a.to_deg, a.tilt_seconds, a.hold_seconds, a.dx, steps, wall,
                Interrupted() ? " (interrupted)" : "");
    std::printf(
        "  particles %d: in the cup %d (%.1f%%), poured and in flight %d, spilled (left the domain) %d, "
        "inside solids %d\n",
        c.total, c.in_source, 100.0 * c.in_source / std::max(1, c.total), c.in_flight, c.spilled, c.in_solid);
    if (unconverged > 0) std::printf("  pressure solve did not converge in %d steps\n", unconverged);
    if (!a.out_dir.empty()) std::printf("  wrote %s/steps.csv and %d VTK frames\n", a.out_dir.c_str(), frame);
  }
  return Interrupted() ? static_cast<int>(kExitInterrupted) : static_cast<int>(kExitOk);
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
  tilt->add_option("--pivot", args->pivot, "Tilt about the lip or the center")->capture_default_str();
  tilt->add_option("--out", args->out_dir, "Folder for steps.csv and VTK particle frames");
  tilt->add_option("--fps", args->fps, "VTK frames per simulated second")->capture_default_str();
  tilt->add_flag("--json", args->json, "Print one JSON object instead of text");
  tilt->callback([action, args] { *action = [args] { return RunTilt(*args); }; });
  CLI::App* scene =
      sim->add_subcommand("scene", "Simulate a scene with the source following a pose file [not built yet]");
  scene->allow_extras();
  scene->callback([action] {
    *action = [] {
      std::fprintf(stderr,
                   "pourplan simulate scene: not built yet: pose-file replay of a whole scene comes next\n");
      return static_cast<int>(kExitNotBuilt);
    };
  });
}

}  // namespace pourplan::apps
