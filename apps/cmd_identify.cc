// pourplan identify: simulated training pours -> reduced model (paper §IV-B, Eq. LSR).

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "commands.h"
#include "interrupt.h"
#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/format.h"
#include "pourplan/common/math.h"
#include "pourplan/common/svg_plot.h"
#include "pourplan/identify/sample_file.h"
#include "pourplan/scene/container_file.h"
#include "pourplan/scene/model_file.h"

namespace pourplan::apps {
namespace {
namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct IdentifyArgs {
  std::string container;
  std::string liquid = "water";
  int runs = 127;
  unsigned seed = 1;
  double dx = 0.005;
  int jobs = 1;
  std::string shard;
  std::string output;
  std::string samples;
  std::string plots;
  double held_out = 0.2;
  std::string use = "auto";
  bool json = false;
};

struct MergeArgs {
  std::vector<std::string> shards;
  std::string output;
  std::string plots;
  double held_out = 0.2;
  std::string use = "auto";
  bool json = false;
};

// --use: "auto" (empty result) or a form the planner must take.
std::optional<model::ModelForm> ParseUse(const std::string& text) {
  if (text == "auto") return std::nullopt;
  try {
    return model::ParseModelForm(text, "--use");
  } catch (const InputError&) {
    throw InputError("--use: expected auto, paper, discharge or lagged, found '" + text + "'");
  }
}

void CheckHeldOut(double share) {
  if (!(share >= 0 && share < 1))
    throw InputError("--held-out: expected a fraction in [0, 1), found " + FormatNumber(share));
}

void CheckOutputFolder(const std::string& option, const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    throw InputError(option + ": " + path + ": expected a path in an existing folder");
  }
}

// Plots of one held-out pour (Fig. Error and Fig. Synthesis of the paper).
void WritePlots(const fs::path& dir, const identify::PourResult& pour,
                const geometry::ContainerTables& tables, const model::ModelCoefficients& m) {
  EnsureDirectory(dir);
  const std::string which = "held-out pour " + std::to_string(pour.spec.index);
  std::vector<double> t, v_meas, v_model, bern, theta, theta_liquid, dh, dh_dyn;
  const std::vector<model::SpeedPrediction> predicted = model::PredictSpeeds(m, pour.samples, &tables);
  for (std::size_t i = 0; i < pour.samples.size(); ++i) {
    const model::PourSample& s = pour.samples[i];
    t.push_back(s.time);
    v_meas.push_back(model::IsOutflowSample(s) ? s.v_out : kNaN);
    v_model.push_back(predicted[i].v_out);
    bern.push_back(s.area > 0 ? model::BernoulliSpeed(s.dh_table) : kNaN);
    theta.push_back(s.theta * 180 / kPi);
    theta_liquid.push_back(predicted[i].theta_liquid * 180 / kPi);
    dh.push_back(1e3 * s.dh_table);
    dh_dyn.push_back(1e3 * s.dh_dynamic);
  }
  LinePlot speed{"Outflow speed, " + which,
                 "time [s]",
                 "speed [m/s]",
                 {{"v_out simulated", t, v_meas, true},
                  {"g(theta, vol)", t, v_model, false},
                  {"sqrt(2 g dh)", t, bern, false}}};
  WriteFileAtomically(dir / "error_speed.svg", RenderLinePlotSvg(speed));
  LinePlot state{"Tilt and head, " + which,
                 "time [s]",
                 "theta [deg] / dh [mm]",
                 {{"theta [deg]", t, theta, false},
                  {"theta seen by the liquid [deg]", t, theta_liquid, false},
                  {"dh tables [mm]", t, dh, false},
                  {"dh dynamic [mm]", t, dh_dyn, false}}};
  WriteFileAtomically(dir / "error_state.svg", RenderLinePlotSvg(state));
  const model::VolumeReplay r = model::ReplayVolume(tables, m, pour.samples);
  std::vector<double> sim_ml, pred_ml;
  for (double v : r.simulated) sim_ml.push_back(1e6 * v);
  for (double v : r.predicted) pred_ml.push_back(1e6 * v);
  LinePlot volume{"Volume in the cup, " + which,
                  "time [s]",
                  "volume [ml]",
                  {{"simulated", r.time, sim_ml, false}, {"predicted (Eq. Pred)", r.time, pred_ml, false}}};
  WriteFileAtomically(dir / "synthesis_volume.svg", RenderLinePlotSvg(volume));
}

scene::ModelQuality Assess(const model::ModelCoefficients& m, const std::vector<model::PourSample>& training,
                           const std::vector<const identify::PourResult*>& held,
                           const geometry::ContainerTables& tables) {
  scene::ModelQuality q;
  q.training = model::EvaluateSpeed(m, training, &tables);
  if (held.empty()) return q;
  std::vector<model::PourSample> all;
  double worst = 0, sum = 0;
  for (const auto* p : held) {
    all.insert(all.end(), p->samples.begin(), p->samples.end());
    if (p->samples.empty()) continue;
    const double e = model::ReplayVolume(tables, m, p->samples).max_error_fraction;
    worst = std::max(worst, e);
    sum += e;
  }
  q.held_out = model::EvaluateSpeed(m, all, &tables);
  q.held_out_max_volume_error = worst;
  q.held_out_mean_volume_error = sum / static_cast<double>(held.size());
  return q;
}

// K-fold cross-validation of `form` over the training pours: pour r (in order) is in fold
// r % K; each fold is replayed with the model refitted on the other folds. Leaves the
// quality's cross-validation unset when there are fewer than 2 pours per fold or a fold's
// fit has too few outflow samples (InputError from FitModel).
constexpr int kCrossValidationFolds = 4;
void CrossValidate(model::ModelForm form, const std::vector<const identify::PourResult*>& pours,
                   const geometry::ContainerTables& tables, scene::ModelQuality* q) {
  const int k = kCrossValidationFolds;
  if (static_cast<int>(pours.size()) < 2 * k) return;
  double worst = 0.0, sum = 0.0;
  int replayed = 0;
  for (int fold = 0; fold < k; ++fold) {
    std::vector<model::PourSample> fit;
    for (std::size_t r = 0; r < pours.size(); ++r) {
      if (static_cast<int>(r % k) != fold)
        fit.insert(fit.end(), pours[r]->samples.begin(), pours[r]->samples.end());
    }
    model::ModelCoefficients m;
    try {
      m = model::FitModel(fit, form, &tables);
    } catch (const InputError&) {
      return;
    }
    for (std::size_t r = static_cast<std::size_t>(fold); r < pours.size(); r += static_cast<std::size_t>(k)) {
      if (pours[r]->samples.empty()) continue;
      const double e = model::ReplayVolume(tables, m, pours[r]->samples).max_error_fraction;
      worst = std::max(worst, e);
      sum += e;
      ++replayed;
    }
  }
  if (replayed == 0) return;
  q->cross_validation_folds = k;
  q->cross_validation_max_volume_error = worst;
  q->cross_validation_mean_volume_error = sum / replayed;
}

// Fits every form on the training pours, assesses them on the held-out ones, writes the model.
int FitAndWrite(const identify::SampleSet& set, double held_out, std::optional<model::ModelForm> use,
                const std::string& output, const std::string& plots, int runs_requested, double wall_before,
                bool json) {
  const auto start = std::chrono::steady_clock::now();
  const geometry::Container container(set.container);
  const geometry::ContainerTables tables = geometry::ContainerTables::Build(container);
  std::vector<model::PourSample> training;
  std::vector<const identify::PourResult*> held, training_pours;
  for (const auto& p : set.pours) {
    if (model::IsHeldOut(p.spec.index, held_out)) {
      held.push_back(&p);
    } else {
      training.insert(training.end(), p.samples.begin(), p.samples.end());
      training_pours.push_back(&p);
    }
  }
  scene::ModelFile m;
  m.container_name = set.container.name;
  m.container_hash = set.container_hash;
  m.liquid = set.liquid;
  m.dx = set.dx;
  m.runs = static_cast<int>(set.pours.size());
  m.runs_requested = runs_requested;
  m.held_out_runs = static_cast<int>(held.size());
  m.seed = set.seed;
  for (const auto& p : set.pours) {
    m.samples += static_cast<int>(p.samples.size());
    for (const auto& s : p.samples) m.outflow_samples += model::IsOutflowSample(s);
  }
  for (model::ModelForm f : scene::kModelForms) {
    scene::FittedForm& form = m.Form(f);
    form.coefficients = model::FitModel(training, f, &tables);
    form.quality = Assess(form.coefficients, training, held, tables);
    CrossValidate(f, training_pours, tables, &form.quality);
  }
  // The planner uses the form asked for, or else the one that predicts the held-out volumes
  // best (the paper's when nothing was held out); all stay in the file.
  m.use = model::ModelForm::kPaper;
  for (model::ModelForm f : scene::kModelForms) {
    const scene::ModelQuality& q = m.Form(f).quality;
    if (q.held_out && *q.held_out_max_volume_error < *m.Form(m.use).quality.held_out_max_volume_error)
      m.use = f;
  }
  if (use) m.use = *use;
  m.command = set.command;
  m.wall_seconds =
      wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (m.runs < 127)
    m.note = "made from " + std::to_string(m.runs) + " pours, fewer than the paper's and the default 127";
  if (held.empty())
    m.note += std::string(m.note.empty() ? "" : "; ") + "no pour held out: no held-out errors";
  scene::SaveModelFile(m, output);
  if (!plots.empty() && !held.empty()) WritePlots(plots, *held.front(), tables, m.Selected());

  auto line = [&](const char* name, const scene::ModelQuality& q) {
    std::printf("  %-9s training R2 %.3f, v_out RMSE %.3f m/s (%.1f %%)", name, q.training.r2,
                q.training.rmse, 100 * q.training.relative_rmse);
    if (q.held_out) {
      std::printf(
          "; held out: v_out RMSE %.1f %%, R2 %.3f, volume error max %.1f %% mean %.1f %% of the fill",
          100 * q.held_out->relative_rmse, q.held_out->r2, 100 * *q.held_out_max_volume_error,
          100 * *q.held_out_mean_volume_error);
    }
    if (q.cross_validation_max_volume_error) {
      std::printf("; %d-fold cross-validation: volume error max %.1f %% mean %.1f %%",
                  q.cross_validation_folds, 100 * *q.cross_validation_max_volume_error,
                  100 * *q.cross_validation_mean_volume_error);
    }
    std::printf("\n");
  };
  if (json) {
    // One object (docs/identify.md): what the benchmark records.
    nlohmann::ordered_json j;
    j["container"] = m.container_name;
    j["liquid"] = m.liquid.name;
    j["dx_m"] = m.dx;
    j["runs"] = m.runs;
    j["held_out_runs"] = m.held_out_runs;
    j["samples"] = m.samples;
    j["outflow_samples"] = m.outflow_samples;
    j["simulation_seconds"] = set.wall_seconds;
    j["seconds_per_pour"] = m.runs > 0 ? set.wall_seconds / m.runs : 0.0;
    j["wall_seconds"] = m.wall_seconds;
    j["use"] = model::ToString(m.use);
    for (model::ModelForm form : scene::kModelForms) {
      const scene::ModelQuality* q = &m.Form(form).quality;
      auto& f = j["forms"][model::ToString(form)];
      f["lag_seconds"] = m.Form(form).coefficients.lag_seconds;
      f["discharge_lead"] = m.Form(form).coefficients.discharge_lead;
      f["discharge_head"] = m.Form(form).coefficients.discharge_head;
      f["discharge_head_tilt"] = m.Form(form).coefficients.discharge_head_tilt;
      f["discharge_tilt2"] = m.Form(form).coefficients.discharge_tilt2;
      f["spin_head"] = m.Form(form).coefficients.spin_head;
      f["slosh_frequency"] = m.Form(form).coefficients.slosh_frequency;
      f["slosh_damping"] = m.Form(form).coefficients.slosh_damping;
      f["training_r2"] = q->training.r2;
      f["training_v_out_relative_rmse"] = q->training.relative_rmse;
      if (q->held_out) {
        f["held_out_r2"] = q->held_out->r2;
        f["held_out_v_out_relative_rmse"] = q->held_out->relative_rmse;
        f["held_out_max_volume_error"] = *q->held_out_max_volume_error;
        f["held_out_mean_volume_error"] = *q->held_out_mean_volume_error;
      }
      if (q->cross_validation_max_volume_error) {
        f["cross_validation_folds"] = q->cross_validation_folds;
        f["cross_validation_max_volume_error"] = *q->cross_validation_max_volume_error;
        f["cross_validation_mean_volume_error"] = *q->cross_validation_mean_volume_error;
      }
    }
    j["model_file"] = output;
    std::printf("%s\n", j.dump(2).c_str());
    return kExitOk;
  }
  std::printf("%s with %s: %d pours (%d held out), %d samples (%d with outflow), dx %s m -> %s\n",
              m.container_name.c_str(), m.liquid.name.c_str(), m.runs, m.held_out_runs, m.samples,
              m.outflow_samples, FormatNumber(m.dx).c_str(), output.c_str());
  for (model::ModelForm f : scene::kModelForms) line(model::ToString(f), m.Form(f).quality);
  const model::ModelCoefficients& lagged = m.Form(model::ModelForm::kLagged).coefficients;
  char lag[96];
  if (lagged.slosh_frequency > 0) {
    std::snprintf(lag, sizeof lag, "second-order lag: omega %.1f rad/s, zeta %.2f", lagged.slosh_frequency,
                  lagged.slosh_damping);
  } else {
    std::snprintf(lag, sizeof lag, "tau %.3f s", lagged.lag_seconds);
  }
  std::printf(
      "  uses: %s (lagged: kappa = %.3f %+.3f w %+.3f (theta - phi) %+.3f s %+.3f s w %+.3f w^2, %s, "
      "centrifugal head %s); %.0f s in all\n",
      model::ToString(m.use), lagged.discharge, lagged.discharge_tilt, lagged.discharge_lead,
      lagged.discharge_head, lagged.discharge_head_tilt, lagged.discharge_tilt2, lag,
      lagged.spin_head > 0 ? "in" : "off", m.wall_seconds);
  return kExitOk;
}

int RunIdentify(const IdentifyArgs& a, const std::string& command) {
  const geometry::Container container = scene::LoadContainerArgument(a.container);
  const model::Liquid liquid = scene::LoadLiquidArgument(a.liquid);
  if (a.runs < 1 || a.runs > identify::kMaxRuns)
    throw InputError("--runs: expected 1 to " + std::to_string(identify::kMaxRuns) + " pours, found " +
                     std::to_string(a.runs));
  if (a.jobs < 1 || a.jobs > 256)
    throw InputError("--jobs: expected 1 to 256, found " + std::to_string(a.jobs));
  CheckHeldOut(a.held_out);
  const std::optional<model::ModelForm> use = ParseUse(a.use);
  fluid::SimulatorOptions check;
  check.dx = a.dx;
  check.density = liquid.density;
  check.viscosity = liquid.viscosity;
  check.Validate();
  int shard_i = 1, shard_n = 1;
  if (!a.shard.empty()) std::tie(shard_i, shard_n) = identify::ParseShard(a.shard, "--shard");
  CheckOutputFolder("-o", a.output);
  if (!a.samples.empty()) CheckOutputFolder("--samples", a.samples);
  const geometry::ContainerTables tables = geometry::ContainerTables::Build(container);

  std::vector<int> mine;
  for (int i = 0; i < a.runs; ++i) {
    if (i % shard_n == shard_i - 1) mine.push_back(i);
  }
  identify::SampleSet set;
  set.container = container.spec();
  set.container_hash = container.content_hash();
  set.liquid = liquid;
  set.dx = a.dx;
  set.seed = a.seed;
  set.runs = a.runs;
  set.shard = a.shard;
  set.command = command;
  set.pours.resize(mine.size());

  InstallInterruptHandler();
  const bool tty = isatty(2);
  const auto start = std::chrono::steady_clock::now();
  std::atomic<int> next{0}, done{0};
  std::mutex print;
  std::vector<double> fraction(static_cast<std::size_t>(a.jobs), 0.0);
  std::string failure;
  std::string blew_up;  // the first pour whose simulation blew up
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  auto report = [&] {
    if (!tty) return;
    double running = 0;
    for (double f : fraction) running += f;
    const double progress = (done.load() + running) / static_cast<double>(mine.size());
    const double t = elapsed();
    const int bars = static_cast<int>(30 * progress);
    std::fprintf(stderr, "\r[%-30s] %3.0f%%  pours %d/%zu  %.0f s, about %.0f s left   ",
                 std::string(bars, '=').c_str(), 100 * progress, done.load(), mine.size(), t,
                 progress > 0.01 ? t * (1 - progress) / progress : 0.0);
  };
  auto worker = [&](int slot) {
    while (!Interrupted()) {
      const int k = next.fetch_add(1);
      if (k >= static_cast<int>(mine.size())) return;
      try {
        identify::PourSpec spec = identify::RandomPour(a.seed, mine[static_cast<std::size_t>(k)]);
        set.pours[static_cast<std::size_t>(k)] = identify::SimulatePour(
            container, tables, liquid, spec, a.dx, identify::kDefaultSampleSeconds,
            [] { return Interrupted(); },
            [&](double f) {
              std::lock_guard<std::mutex> lock(print);
              fraction[static_cast<std::size_t>(slot)] = f;
              static auto last = std::chrono::steady_clock::now();
              if (std::chrono::steady_clock::now() - last > std::chrono::milliseconds(250)) {
                last = std::chrono::steady_clock::now();
                report();
              }
            });
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(print);
        if (failure.empty()) failure = e.what();
        return;
      }
      std::lock_guard<std::mutex> lock(print);
      fraction[static_cast<std::size_t>(slot)] = 0.0;
      const identify::PourResult& pour = set.pours[static_cast<std::size_t>(k)];
      if (!pour.failure.empty() && blew_up.empty())
        blew_up = "pour " + std::to_string(pour.spec.index) + ": " + pour.failure;
      if (!pour.interrupted) ++done;
      report();
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < a.jobs; ++j) threads.emplace_back(worker, j);
  for (auto& t : threads) t.join();
  if (tty) std::fprintf(stderr, "\n");
  if (!failure.empty()) throw InputError("identify: a pour failed: " + failure);
  if (!blew_up.empty()) {
    // A numerical failure, not bad input: nothing is fitted or written from a run with one.
    std::fprintf(stderr, "pourplan identify: %s; nothing written\n", blew_up.c_str());
    return kExitFailure;
  }
  if (Interrupted()) {
    // The finished pours are kept where samples were asked for (the shard's file or
    // --samples), so a long run's work is not lost; `identify merge` fits from them. No
    // model is written from an interrupted run.
    const std::string keep = !a.shard.empty() ? a.output : a.samples;
    if (!keep.empty() && done.load() > 0) {
      identify::SampleSet finished = set;
      finished.pours.clear();
      for (const auto& p : set.pours) {
        if (!p.samples.empty() && !p.interrupted) finished.pours.push_back(p);
      }
      finished.wall_seconds = elapsed();
      identify::SaveSampleSet(finished, keep);
      std::fprintf(stderr,
                   "pourplan identify: interrupted after %d of %zu pours; their samples -> %s, no model\n",
                   done.load(), mine.size(), keep.c_str());
    } else {
      std::fprintf(stderr, "pourplan identify: interrupted after %d of %zu pours; nothing written\n",
                   done.load(), mine.size());
    }
    return kExitInterrupted;
  }
  set.wall_seconds = elapsed();
  if (!a.json) {
    std::printf("%zu pours simulated in %.0f s (%.1f s per pour, %d at a time)\n", mine.size(),
                set.wall_seconds, set.wall_seconds / static_cast<double>(mine.size()), a.jobs);
  }
  if (!a.shard.empty()) {
    identify::SaveSampleSet(set, a.output);
    std::printf("shard %s: samples of %zu pours -> %s (fit them with 'pourplan identify merge')\n",
                a.shard.c_str(), mine.size(), a.output.c_str());
    return kExitOk;
  }
  if (!a.samples.empty()) identify::SaveSampleSet(set, a.samples);
  return FitAndWrite(set, a.held_out, use, a.output, a.plots, a.runs, set.wall_seconds, a.json);
}

int RunMerge(const MergeArgs& a, const std::string& command) {
  CheckHeldOut(a.held_out);
  const std::optional<model::ModelForm> use = ParseUse(a.use);
  CheckOutputFolder("-o", a.output);
  std::vector<identify::SampleSet> shards;
  for (const auto& s : a.shards) shards.push_back(identify::LoadSampleSet(s));
  identify::SampleSet merged = identify::MergeSampleSets(shards, a.shards);
  const int requested = merged.runs;
  merged.command = shards.front().command + " (shards merged by: " + command + ")";
  if (static_cast<int>(merged.pours.size()) < requested) {
    std::fprintf(stderr, "pourplan identify merge: warning: %zu of the run's %d pours are present\n",
                 merged.pours.size(), requested);
  }
  return FitAndWrite(merged, a.held_out, use, a.output, a.plots, requested, merged.wall_seconds, a.json);
}

}  // namespace

void RegisterIdentify(CLI::App& app, Action* action, const std::string* command_line) {
  CLI::App* id =
      app.add_subcommand("identify", "Fit the reduced outflow model g(theta, vol) from simulated pours");
  auto args = std::make_shared<IdentifyArgs>();
  id->add_option("container", args->container, "Container file (YAML) or built-in name");
  id->add_option("--liquid", args->liquid, "Liquid file (YAML) or built-in name (water, viscous)")
      ->capture_default_str();
  id->add_option("--runs", args->runs, "Training pours in the whole run")->capture_default_str();
  id->add_option("--seed", args->seed, "Seed of the random pours")->capture_default_str();
  id->add_option("--dx", args->dx, "Simulator cell size [m]")->capture_default_str();
  id->add_option("--jobs", args->jobs, "Pours simulated at a time")->capture_default_str();
  id->add_option("--shard", args->shard,
                 "Make only pours i, i+n, ... of the run (1-based i/n) and write their samples");
  id->add_option("--samples", args->samples, "Also write the samples of the whole run (JSON) here");
  id->add_option("--plots", args->plots, "Folder for the plots of the first held-out pour (SVG)");
  id->add_option("--held-out", args->held_out, "Share of pours held out of the fit")->capture_default_str();
  id->add_option("--use", args->use,
                 "Form the planner takes: auto (the best held-out volume), paper, discharge or lagged")
      ->capture_default_str();
  id->add_option("-o,--output", args->output, "Model file (YAML), or the sample file (JSON) with --shard");
  id->add_flag("--json", args->json, "Print one JSON object with the fit's numbers");
  auto merge = std::make_shared<MergeArgs>();
  CLI::App* m = id->add_subcommand("merge", "Fit a model from the sample files of shards");
  m->add_option("shards", merge->shards, "Sample files made with --shard")->required();
  m->add_option("-o,--output", merge->output, "Model file (YAML)")->required();
  m->add_option("--plots", merge->plots, "Folder for the plots of the first held-out pour (SVG)");
  m->add_option("--held-out", merge->held_out, "Share of pours held out of the fit")->capture_default_str();
  m->add_option("--use", merge->use,
                "Form the planner takes: auto (the best held-out volume), paper, discharge or lagged")
      ->capture_default_str();
  m->add_flag("--json", merge->json, "Print one JSON object with the fit's numbers");
  m->callback([action, merge, command_line] {
    *action = [merge, command_line] { return RunMerge(*merge, *command_line); };
  });
  id->callback([action, args, command_line, m] {
    if (m->parsed()) return;
    *action = [args, command_line] {
      if (args->container.empty()) throw InputError("identify: expected a container (file or built-in name)");
      if (args->output.empty()) throw InputError("identify: -o: expected the model file to write");
      return RunIdentify(*args, *command_line);
    };
  });
}

}  // namespace pourplan::apps
