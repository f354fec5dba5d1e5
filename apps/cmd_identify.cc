// pourplan identify: simulated training pours -> reduced model (paper §IV-B, Eq. LSR).

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "commands.h"
#include "interrupt.h"
#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/format.h"
#include "pourplan/identify/fit.h"
#include "pourplan/identify/sample_file.h"
#include "pourplan/scene/container_file.h"
#include "pourplan/scene/model_file.h"

namespace pourplan::apps {
namespace {
namespace fs = std::filesystem;
// Attempts at a pour whose simulation blows up (particle jitter 1, 2, 3).
constexpr unsigned kJitterAttempts = 3;

struct IdentifyArgs {
  std::string container;
  std::string liquid = "water";
  int runs = 127;
  int stop_test_pours = identify::kStopTestPours;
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

// Every output path, before any work: the model, the samples and the plots' folder.
void CheckOutputs(const std::string& output, const std::string& samples, const std::string& plots) {
  CheckOutputFile(output, "-o");
  if (!samples.empty()) CheckOutputFile(samples, "--samples");
  if (!plots.empty()) CheckOutputDirectory(plots, "--plots", identify::PourPlotNames());
}

// Fits every form, assesses it (identify::FitModelFile), writes the model and prints it.
int FitAndWrite(const identify::SampleSet& set, double held_out, std::optional<model::ModelForm> use,
                const std::string& output, const std::string& plots, int runs_requested, double wall_before,
                bool json) {
  identify::FitOptions options;
  options.held_out = held_out;
  options.use = use;
  options.runs_requested = runs_requested;
  options.wall_seconds_before = wall_before;
  const scene::ModelFile m = identify::FitModelFile(set, options);
  scene::SaveModelFile(m, output);
  if (!plots.empty()) {
    if (const identify::PourResult* pour = identify::FirstHeldOutPour(set, held_out)) {
      const geometry::ContainerTables tables =
          geometry::ContainerTables::Build(geometry::Container(set.container));
      identify::WritePourPlots(plots, *pour, "held-out pour " + std::to_string(pour->spec.index), tables,
                               m.Selected());
    }
  }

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
    if (q.stop_test) {
      std::printf("; stop test (%d pours): volume error max %.1f %%, final max %.1f %% mean %.1f %%",
                  q.stop_test->pours, 100 * q.stop_test->max_volume_error,
                  100 * q.stop_test->max_final_volume_error, 100 * q.stop_test->mean_final_volume_error);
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
    j["stop_test_pours"] = static_cast<int>(set.stop_test.size());
    j["simulation_seconds"] = set.wall_seconds;
    j["seconds_per_pour"] = m.runs + set.stop_test.size() > 0
                                ? set.wall_seconds / static_cast<double>(m.runs + set.stop_test.size())
                                : 0.0;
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
      if (q->stop_test) {
        f["stop_test"] = {{"pours", q->stop_test->pours},
                          {"max_volume_error", q->stop_test->max_volume_error},
                          {"max_final_volume_error", q->stop_test->max_final_volume_error},
                          {"mean_final_volume_error", q->stop_test->mean_final_volume_error}};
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
  if (a.stop_test_pours < 0 || a.stop_test_pours > identify::kStopTestPours)
    throw InputError("--stop-test: expected 0 to " + std::to_string(identify::kStopTestPours) +
                     " pours of the standing stop test, found " + std::to_string(a.stop_test_pours));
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
  CheckOutputs(a.output, a.samples, a.plots);
  const geometry::ContainerTables tables = geometry::ContainerTables::Build(container);

  // The work: the run's training pours, then the standing stop test's; a shard takes every
  // n-th of the two lists joined.
  struct Item {
    bool stop_test;
    int index;
  };
  std::vector<Item> mine;
  for (int k = 0; k < a.runs + a.stop_test_pours; ++k) {
    if (k % shard_n == shard_i - 1) mine.push_back(k < a.runs ? Item{false, k} : Item{true, k - a.runs});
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
  std::vector<identify::PourResult> results(mine.size());

  InstallInterruptHandler();
  const bool tty = isatty(2);
  const auto start = std::chrono::steady_clock::now();
  std::atomic<int> next{0}, done{0};
  std::mutex print;
  std::vector<double> fraction(static_cast<std::size_t>(a.jobs), 0.0);
  std::string failure;
  std::string blew_up;              // the first pour whose simulation blew up at every attempt
  std::vector<std::string> reruns;  // each attempt that blew up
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
        const Item item = mine[static_cast<std::size_t>(k)];
        identify::PourSpec attempt = item.stop_test ? identify::StopTestPour(item.index, &tables)
                                                    : identify::RandomPour(a.seed, item.index, &tables);
        identify::PourResult& result = results[static_cast<std::size_t>(k)];
        // A simulation that blows up is a rare event of one seeding (docs/identify.md): the
        // same motion is rerun with another particle jitter, twice at most.
        for (attempt.jitter_seed = 1; attempt.jitter_seed <= kJitterAttempts; ++attempt.jitter_seed) {
          result = identify::SimulatePour(
              container, tables, liquid, attempt, a.dx, identify::kDefaultSampleSeconds,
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
          if (result.failure.empty() || result.interrupted) break;
          std::lock_guard<std::mutex> lock(print);
          reruns.push_back(attempt.Describe() + " (particle jitter " + std::to_string(attempt.jitter_seed) +
                           "): " + result.failure);
        }
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(print);
        if (failure.empty()) failure = e.what();
        return;
      }
      std::lock_guard<std::mutex> lock(print);
      fraction[static_cast<std::size_t>(slot)] = 0.0;
      const identify::PourResult& pour = results[static_cast<std::size_t>(k)];
      if (!pour.failure.empty() && blew_up.empty())
        blew_up = std::string(mine[static_cast<std::size_t>(k)].stop_test ? "stop-test " : "") +
                  pour.spec.Describe() + ": " + pour.failure;
      if (!pour.interrupted) ++done;
      report();
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < a.jobs; ++j) threads.emplace_back(worker, j);
  for (auto& t : threads) t.join();
  if (tty) std::fprintf(stderr, "\n");
  // Finished pours into their lists (an interrupted one has no place in either).
  auto keep = [&](bool all) {
    identify::SampleSet out = set;
    for (std::size_t k = 0; k < mine.size(); ++k) {
      const identify::PourResult& p = results[k];
      if (!all && (p.samples.empty() || p.interrupted || !p.failure.empty())) continue;
      (mine[k].stop_test ? out.stop_test : out.pours).push_back(p);
    }
    return out;
  };
  if (!failure.empty()) throw InputError("identify: a pour failed: " + failure);
  for (const std::string& r : reruns) std::fprintf(stderr, "pourplan identify: warning: %s\n", r.c_str());
  // After a blow-up or an interrupt the finished pours are kept where samples were asked for
  // (the shard's file or --samples), so a long run's work is not lost; `identify merge` fits
  // from them. No model is written from such a run.
  const std::string keep_in = !a.shard.empty() ? a.output : a.samples;
  if (!blew_up.empty()) {
    // A numerical failure, not bad input.
    const identify::SampleSet finished = keep(false);
    if (!keep_in.empty() && !(finished.pours.empty() && finished.stop_test.empty())) {
      identify::SaveSampleSet(finished, keep_in);
      std::fprintf(stderr, "pourplan identify: %s; the samples of the %zu other pours -> %s, no model\n",
                   blew_up.c_str(), finished.pours.size() + finished.stop_test.size(), keep_in.c_str());
    } else {
      std::fprintf(stderr, "pourplan identify: %s; nothing written\n", blew_up.c_str());
    }
    return kExitFailure;
  }
  if (Interrupted()) {
    if (!keep_in.empty() && done.load() > 0) {
      identify::SampleSet finished = keep(false);
      finished.wall_seconds = elapsed();
      identify::SaveSampleSet(finished, keep_in);
      std::fprintf(stderr,
                   "pourplan identify: interrupted after %d of %zu pours; their samples -> %s, no model\n",
                   done.load(), mine.size(), keep_in.c_str());
    } else {
      std::fprintf(stderr, "pourplan identify: interrupted after %d of %zu pours; nothing written\n",
                   done.load(), mine.size());
    }
    return kExitInterrupted;
  }
  set = keep(true);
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
  if (a.samples.empty())
    return FitAndWrite(set, a.held_out, use, a.output, a.plots, a.runs, set.wall_seconds, a.json);
  // The samples are the run's expensive part (minutes of simulation): written before the fit
  // on purpose, so that a fit refused for its data leaves them to refit, and the error says so.
  identify::SaveSampleSet(set, a.samples);
  try {
    return FitAndWrite(set, a.held_out, use, a.output, a.plots, a.runs, set.wall_seconds, a.json);
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + " (the pours' samples are kept in " + a.samples +
                     ": refit them with 'pourplan identify merge " + a.samples + "')");
  }
}

int RunMerge(const MergeArgs& a, const std::string& command) {
  CheckHeldOut(a.held_out);
  const std::optional<model::ModelForm> use = ParseUse(a.use);
  CheckOutputs(a.output, "", a.plots);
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
  id->add_option("--stop-test", args->stop_test_pours,
                 "Pours of the standing stop test to simulate and report (0: none)")
      ->capture_default_str();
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
