// pourplan model check: a reduced model against the full simulator on a user's own tilt motion.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.h"
#include "interrupt.h"
#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/format.h"
#include "pourplan/common/math.h"
#include "pourplan/common/svg_plot.h"
#include "pourplan/identify/fit.h"
#include "pourplan/identify/model_check.h"
#include "pourplan/scene/container_file.h"
#include "pourplan/scene/model_file.h"
#include "pourplan/scene/tilt_file.h"

namespace pourplan::apps {
namespace {

struct CheckArgs {
  std::string model, tilt, samples, container, pivot = "lip", plot;
  std::optional<double> fill_fraction, fill_ml, dx;
  bool json = false;
};

nlohmann::ordered_json Seconds(const std::optional<double>& t) {
  return t ? nlohmann::ordered_json(*t) : nlohmann::ordered_json(nullptr);
}

// --samples: the model replayed on recorded pours (a sample file's training pours and stop
// test), no simulation.
int RunReplay(const CheckArgs& a, const scene::ModelFile& mf) {
  const identify::SampleSet set = identify::LoadSampleSet(a.samples);
  if (set.container_hash != mf.container_hash) {
    throw InputError(a.samples + ": container.hash: expected " + mf.container_hash + " (the model's " +
                     mf.container_name + "), found " + set.container_hash);
  }
  const geometry::ContainerTables tables =
      geometry::ContainerTables::Build(geometry::Container(set.container));
  nlohmann::ordered_json j;
  j["model"] = a.model;
  j["form"] = model::ToString(mf.use);
  j["samples"] = a.samples;
  if (!a.json) {
    std::printf("%s (%s form) replayed on %s (volume error: model minus simulator, share of the fill)\n",
                a.model.c_str(), model::ToString(mf.use), a.samples.c_str());
  }
  for (const auto& [name, list] :
       {std::pair<const char*, const std::vector<identify::PourResult>*>{"pours", &set.pours},
        {"stop_test_pours", &set.stop_test}}) {
    std::vector<const identify::PourResult*> pours;
    for (const auto& p : *list) pours.push_back(&p);
    const identify::ReplayErrors e = identify::Replay(tables, mf.Selected(), pours);
    nlohmann::ordered_json per_pour = nlohmann::ordered_json::array();
    for (const auto& p : e.per_pour) {
      per_pour.push_back({{"index", p.spec.index},
                          {"kind", identify::ToString(p.spec.kind)},
                          {"pivot", fluid::ToString(p.spec.pivot)},
                          {"fill_fraction", p.spec.fill_fraction},
                          {"peak_theta_deg", RadToDeg(p.spec.peak_theta)},
                          {"peak_rate_deg_s", RadToDeg(p.peak_rate)},
                          {"max_volume_error", p.volume_error},
                          {"max_volume_error_seconds", p.volume_error_seconds},
                          {"final_volume_error", p.final_volume_error}});
    }
    j[name] = {{"pours", e.pours},
               {"max_volume_error", e.max_volume_error},
               {"mean_volume_error", e.mean_volume_error},
               {"max_final_volume_error", e.max_final_volume_error},
               {"mean_final_volume_error", e.mean_final_volume_error},
               {"per_pour", per_pour}};
    if (!a.json && e.pours > 0) {
      std::printf(
          "  %-15s %3d pours: over time max %.2f %% mean %.2f %%; at the end max %.2f %% mean %.2f %%\n",
          name, e.pours, 100 * e.max_volume_error, 100 * e.mean_volume_error, 100 * e.max_final_volume_error,
          100 * e.mean_final_volume_error);
      // The worst few over time, with what they were.
      std::vector<const identify::PourReplayError*> worst;
      for (const auto& p : e.per_pour) worst.push_back(&p);
      std::stable_sort(worst.begin(), worst.end(), [](const auto* l, const auto* r) {
        return std::abs(l->volume_error) > std::abs(r->volume_error);
      });
      for (std::size_t k = 0; k < worst.size() && k < 3; ++k) {
        const auto& p = *worst[k];
        std::printf("    %s, peak %.0f deg/s: %+.2f %% at %.2f s, %+.2f %% at the end\n",
                    p.spec.Describe().c_str(), RadToDeg(p.peak_rate), 100 * p.volume_error,
                    p.volume_error_seconds, 100 * p.final_volume_error);
      }
    }
  }
  if (a.json) std::printf("%s\n", j.dump(2).c_str());
  return kExitOk;
}

int RunCheck(const CheckArgs& a) {
  const scene::ModelFile mf = scene::LoadModelFile(a.model);
  if (a.tilt.empty() == a.samples.empty())
    throw InputError("model check: expected one of --tilt or --samples");
  if (!a.samples.empty()) return RunReplay(a, mf);
  const geometry::Container container =
      scene::LoadContainerArgument(a.container.empty() ? mf.container_name : a.container);
  if (container.content_hash() != mf.container_hash) {
    throw InputError(
        (a.container.empty() ? "container '" + mf.container_name + "'" : "--container " + a.container) +
        ": expected the geometry " + a.model + " was identified for (hash " + mf.container_hash +
        "), found hash " + container.content_hash());
  }
  if (a.fill_fraction.has_value() == a.fill_ml.has_value())
    throw InputError("model check: expected one of --fill-fraction or --fill-ml");
  double fill = 0.0;
  if (a.fill_fraction) {
    fill = *a.fill_fraction;
    if (!(fill > 0 && fill <= 1))
      throw InputError("--fill-fraction: expected a share of the container in (0, 1], found " +
                       FormatNumber(fill));
  } else {
    const double bounding_ml = 1e6 * container.bounding_volume();
    if (!(*a.fill_ml > 0 && *a.fill_ml <= bounding_ml)) {
      throw InputError("--fill-ml: expected a volume in (0, " + FormatNumber(bounding_ml) + "] ml, found " +
                       FormatNumber(*a.fill_ml));
    }
    fill = *a.fill_ml / bounding_ml;
  }
  fluid::TiltPivot pivot = fluid::TiltPivot::kLip;
  if (!fluid::ParseTiltPivot(a.pivot, &pivot))
    throw InputError("--pivot: expected lip or center, found '" + a.pivot + "'");
  const double dx = a.dx.value_or(mf.dx);
  fluid::SimulatorOptions check;
  check.dx = dx;
  check.density = mf.liquid.density;
  check.viscosity = mf.liquid.viscosity;
  try {
    check.Validate();
  } catch (const InputError& e) {
    throw InputError(std::string("--dx: ") + e.what());
  }
  const scene::TiltSamples tilt = scene::LoadTiltFile(a.tilt);
  if (!a.plot.empty() && SameFile(a.plot, a.tilt))
    throw InputError("--plot: " + a.plot + ": expected a folder");
  if (!a.plot.empty()) CheckOutputDirectory(a.plot, "--plot", {"volume.svg"});

  identify::PourSpec spec;
  spec.kind = identify::PourKind::kStop;
  spec.fill_fraction = fill;
  spec.pivot = pivot;
  for (std::size_t i = 0; i < tilt.times.size(); ++i) {
    spec.knot_times.push_back(tilt.times[i] - tilt.times.front());
    spec.knot_thetas.push_back(tilt.thetas[i]);
  }
  spec.tilt_seconds = spec.knot_times.back();
  spec.hold_seconds = 0.0;
  spec.peak_theta = *std::max_element(spec.knot_thetas.begin(), spec.knot_thetas.end());
  const geometry::ContainerTables tables = geometry::ContainerTables::Build(container);

  InstallInterruptHandler();
  const bool tty = isatty(2) && !a.json;
  const identify::ModelCheck c = identify::CheckModel(
      container, tables, mf.liquid, mf.Selected(), spec, dx, [] { return Interrupted(); },
      [&](double f) {
        if (!tty) return;
        const int bars = static_cast<int>(30 * f);
        std::fprintf(stderr, "\r[%-30s] %3.0f%%  simulating %.2f s of tilt   ",
                     std::string(static_cast<std::size_t>(bars), '=').c_str(), 100 * f, spec.tilt_seconds);
      });
  if (tty) std::fprintf(stderr, "\n");
  if (c.pour.interrupted) {
    std::fprintf(stderr, "pourplan model check: interrupted; nothing written\n");
    return kExitInterrupted;
  }
  if (!c.pour.failure.empty()) throw RunFailure("model check: the simulation failed: " + c.pour.failure);

  if (!a.plot.empty()) {
    EnsureDirectory(a.plot);
    std::vector<double> sim_ml, pred_ml;
    for (double v : c.replay.simulated) sim_ml.push_back(1e6 * v);
    for (double v : c.replay.predicted) pred_ml.push_back(1e6 * v);
    LinePlot volume{
        "Volume in the cup: " + std::filesystem::path(a.tilt).filename().string(),
        "time [s]",
        "volume [ml]",
        {{"simulated", c.replay.time, sim_ml, false},
         {std::string("predicted (") + model::ToString(mf.use) + ")", c.replay.time, pred_ml, false}}};
    WriteFileAtomically(std::filesystem::path(a.plot) / "volume.svg", RenderLinePlotSvg(volume));
  }
  if (a.json) {
    nlohmann::ordered_json j;
    j["model"] = a.model;
    j["form"] = model::ToString(mf.use);
    j["tilt"] = a.tilt;
    j["container"] = mf.container_name;
    j["liquid"] = mf.liquid.name;
    j["dx_m"] = dx;
    j["pivot"] = a.pivot;
    j["fill_m3"] = c.fill_volume;
    j["particles"] = c.pour.particles;
    j["final_volume_error"] = c.final_volume_error;
    j["max_volume_error"] = c.max_volume_error;
    j["max_volume_error_seconds"] = c.max_volume_error_seconds;
    j["final_volume_error_m3"] = c.final_volume_error * c.fill_volume;
    j["max_volume_error_m3"] = c.max_volume_error * c.fill_volume;
    j["simulated_poured_m3"] = c.simulated_poured;
    j["predicted_poured_m3"] = c.predicted_poured;
    j["stop_seconds_simulated"] = Seconds(c.stop_seconds_simulated);
    j["stop_seconds_predicted"] = Seconds(c.stop_seconds_predicted);
    j["still_flowing"] = c.still_flowing;
    j["recorded_seconds"] = c.replay.time.empty() ? 0.0 : c.replay.time.back();
    j["wall_seconds"] = c.wall_seconds;
    std::printf("%s\n", j.dump(2).c_str());
    return kExitOk;
  }
  auto stop = [](const std::optional<double>& t) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3f s", t.value_or(0.0));
    return t ? std::string(text) : std::string("never");
  };
  std::printf("%s (%s form) on %s: %s with %s, %.0f ml (%.0f %% full), about the %s, dx %s m, %d particles\n",
              a.model.c_str(), model::ToString(mf.use), a.tilt.c_str(), mf.container_name.c_str(),
              mf.liquid.name.c_str(), 1e6 * c.fill_volume, 100 * fill, a.pivot.c_str(),
              FormatNumber(dx).c_str(), c.pour.particles);
  std::printf("  poured: simulated %.1f ml, predicted %.1f ml\n", 1e6 * c.simulated_poured,
              1e6 * c.predicted_poured);
  std::printf(
      "  volume left, model minus simulator: at the end %+.2f %% of the fill, largest %+.2f %% at %.2f s\n",
      100 * c.final_volume_error, 100 * c.max_volume_error, c.max_volume_error_seconds);
  std::printf("  the flow stopped: simulated %s, predicted %s%s\n", stop(c.stop_seconds_simulated).c_str(),
              stop(c.stop_seconds_predicted).c_str(),
              c.still_flowing ? " (the simulated stream still ran when recording ended)" : "");
  std::printf("  %.0f s\n", c.wall_seconds);
  return kExitOk;
}

}  // namespace

void RegisterModel(CLI::App& app, Action* action) {
  CLI::App* model = app.add_subcommand("model", "Work with reduced models");
  model->require_subcommand(1);
  auto a = std::make_shared<CheckArgs>();
  CLI::App* check = model->add_subcommand(
      "check", "Simulate a tilt motion in the full simulator and compare the model's prediction of it");
  check->add_option("model", a->model, "Model file (YAML)")->required();
  check->add_option("--tilt", a->tilt, "Tilt file (CSV: t,theta_deg) to simulate and predict");
  check->add_option("--samples", a->samples,
                    "Or: a sample file (identify --samples) whose recorded pours to replay, no simulation");
  check->add_option("--fill-fraction", a->fill_fraction, "Fill, share of the container's volume");
  check->add_option("--fill-ml", a->fill_ml, "Fill [ml]");
  check->add_option("--pivot", a->pivot, "Point the container turns about: lip or center")
      ->capture_default_str();
  check->add_option("--dx", a->dx, "Simulator cell size [m] (default: the model's)");
  check->add_option("--container", a->container,
                    "Container file or built-in name (default: the model's, by name; its hash must match)");
  check->add_option("--plot", a->plot, "Folder for volume.svg (simulated and predicted volume)");
  check->add_flag("--json", a->json, "Print one JSON object");
  check->callback([action, a] { *action = [a] { return RunCheck(*a); }; });
}

}  // namespace pourplan::apps
