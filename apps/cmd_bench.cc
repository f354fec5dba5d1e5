// pourplan bench paper: plan and validate every benchmark scene, beside the paper's Table I.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "interrupt.h"
#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/format.h"
#include "pourplan/planner/planner.h"
#include "pourplan/scene/container_file.h"
#include "pourplan/scene/full_sim_planner.h"
#include "pourplan/scene/plan_file.h"
#include "pourplan/scene/plan_setup.h"
#include "pourplan/scene/scene.h"
#include "pourplan/scene/validation.h"
#include "validation_options.h"

namespace pourplan::apps {
namespace {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

struct BenchArgs {
  std::string scenes;  // folder of scene files (default: data/scenes/bench)
  std::string out = "bench/results";
  std::string only;         // run only the rows whose name contains this
  std::string convergence;  // the row validated at dx and dx / 2 (empty: the first row)
  double dx = std::nan("");
  bool dx_given = false;
  bool no_convergence = false;
  std::string full_sim;  // the row planned the ICAPS'16 way too (empty: the convergence row)
  bool no_full_sim = false;
  int full_sim_iterations = 4;
  bool json = false;
};

// The paper's Table I (Pan & Manocha): benchmark, viscosity, planning, validation, quality.
struct PaperRow {
  const char* benchmark;
  double mu;
  const char* planning;
  const char* validation;
  double quality;
};
constexpr PaperRow kPaper[] = {{"a", 0.01, "5 min", "2.1 h", 0.957},
                               {"a", 0.001, "5 min", "2.5 h", 0.895},
                               {"c", 0.01, "7 min", "1.9 h", 0.932},
                               {"c", 0.001, "7 min", "2.2 h", 0.871}};

struct Row {
  std::string name, scene_file, benchmark, source, status, seed;
  double mu = 0.0, planning_s = 0.0, setup_s = 0.0;
  double predicted = 0.0;
  scene::ValidationReport report;
};

// The paper's letter for a scene: (a) pouring from afar, (c) a high block.
std::string BenchmarkOf(const std::string& name) {
  if (name.rfind("afar", 0) == 0) return "a";
  if (name.rfind("block", 0) == 0) return "c";
  return "-";
}

Row RunRow(const fs::path& file, double dx, bool dx_given, bool tty) {
  Row row;
  row.name = file.stem().string();
  row.scene_file = file.string();
  row.benchmark = BenchmarkOf(row.name);
  const scene::Scene s = scene::LoadSceneFile(file);
  row.source = s.source.container->name();
  row.mu = s.liquid.viscosity;
  scene::PlanSetup setup = scene::BuildPlanSetup(s);
  row.setup_s = setup.setup_seconds;
  const planner::PlanResult result = planner::Plan(setup.problem, setup.planner);
  row.planning_s = result.planning_seconds;
  row.seed = result.seed;
  scene::PlanFileInfo info;
  info.scene_file = row.scene_file;
  info.model_file = setup.model_file.string();
  info.setup_seconds = setup.setup_seconds;
  info.scene = &s;
  const Json plan_json = scene::PlanToJson(setup.problem, result, info);
  row.status = plan_json["status"];
  row.predicted = plan_json["predicted_share_in_target"];
  const scene::LoadedPlan plan = scene::ParsePlan(plan_json, row.name);
  scene::ValidationOptions o;
  o.dx_m = dx_given ? dx : s.validation.dx_m;
  o.dx_origin = dx_given ? "--dx" : row.name + ": validation.dx_m";
  o.settle_s = s.validation.settle_s;
  o.max_settle_s = std::max(o.settle_s, 5.0);
  row.report = scene::ValidatePlan(s, plan, o, [&](const fluid::StepReport& step, double end) {
    if (tty)
      std::fprintf(stderr, "\r  %-24s validating: t %.2f / %.2f s, in the target %4.1f%%   ",
                   row.name.c_str(), step.time, end,
                   100.0 * step.counts.in_target / std::max(1, step.counts.total));
    return !Interrupted();
  });
  if (tty) std::fprintf(stderr, "\r%90s\r", "");
  if (row.report.stop == scene::ValidationStop::kFailed)
    throw RunFailure("bench paper: " + row.name + ": validation: " + row.report.failure);
  return row;
}

Json RowJson(const Row& r) {
  Json j;
  j["row"] = r.name;
  j["scene"] = r.scene_file;
  j["benchmark"] = r.benchmark;
  j["source"] = r.source;
  j["viscosity_pa_s"] = r.mu;
  j["plan_status"] = r.status;
  j["seed"] = r.seed;
  j["planning_seconds"] = r.planning_s;
  j["setup_seconds"] = r.setup_s;
  j["predicted_share_in_target"] = r.predicted;
  j["validation_seconds"] = r.report.validation_seconds;
  j["dx_m"] = r.report.dx_m;
  j["particles_total"] = r.report.particles_total;
  j["quality"] = r.report.quality();
  j["fraction_spilled"] = r.report.fraction_spilled;
  j["fraction_in_source"] = r.report.fraction_in_source;
  j["fraction_in_flight"] = r.report.fraction_in_flight;
  j["max_volume_error"] = r.report.max_volume_error;
  j["validation_stop"] = scene::ToString(r.report.stop);
  j["simulated_seconds"] = r.report.simulated_seconds;
  return j;
}

std::string Percent(double f) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f %%", 100 * f);
  return b;
}
std::string Seconds(double s) {
  char b[32];
  std::snprintf(b, sizeof b, s < 10 ? "%.2f s" : "%.0f s", s);
  return b;
}

struct FullSimRow {
  std::string name;
  double reduced_planning_s = 0.0, reduced_quality = 0.0;
  scene::FullSimPlanResult result;
};

std::string Markdown(const std::vector<Row>& rows, const std::vector<Row>& convergence,
                     const FullSimRow* full, const std::string& when) {
  std::string md =
      "# pourplan bench paper\n\nMeasured " + when +
      " on this machine by `pourplan bench paper` (plans with the shipped models, validation in the "
      "full simulator; docs/validation.md).\n\n";
  md +=
      "| scene | benchmark | source | mu [Pa s] | plan | planning | validation | dx | quality | spilled | in "
      "the "
      "cup | predicted |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    char line[512];
    std::snprintf(line, sizeof line, "| %s | (%s) | %s | %g | %s | %s | %s | %.1f mm | %s | %s | %s | %s |\n",
                  r.name.c_str(), r.benchmark.c_str(), r.source.c_str(), r.mu, r.status.c_str(),
                  Seconds(r.planning_s).c_str(), Seconds(r.report.validation_seconds).c_str(),
                  r.report.dx_m * 1e3, Percent(r.report.quality()).c_str(),
                  Percent(r.report.fraction_spilled).c_str(), Percent(r.report.fraction_in_source).c_str(),
                  Percent(r.predicted).c_str());
    md += line;
  }
  md +=
      "\nThe paper's Table I (Pan & Manocha, their planner and CFD validation):\n\n"
      "| benchmark | mu [Pa s] | planning | validation | quality |\n|---|---|---|---|---|\n";
  for (const PaperRow& p : kPaper) {
    char line[256];
    std::snprintf(line, sizeof line, "| (%s) | %g | %s | %s | %s |\n", p.benchmark, p.mu, p.planning,
                  p.validation, Percent(p.quality).c_str());
    md += line;
  }
  if (convergence.size() == 2) {
    const Row &a = convergence[0], &b = convergence[1];
    char line[512];
    md +=
        "\nConvergence: the same plan validated at dx and dx / 2.\n\n"
        "| scene | dx | particles | validation | quality | spilled | in the cup "
        "|\n|---|---|---|---|---|---|---|\n";
    for (const Row* r : {&a, &b}) {
      std::snprintf(line, sizeof line, "| %s | %.2f mm | %d | %s | %s | %s | %s |\n", r->name.c_str(),
                    r->report.dx_m * 1e3, r->report.particles_total,
                    Seconds(r->report.validation_seconds).c_str(), Percent(r->report.quality()).c_str(),
                    Percent(r->report.fraction_spilled).c_str(),
                    Percent(r->report.fraction_in_source).c_str());
      md += line;
    }
    std::snprintf(line, sizeof line, "\nQuality differs by %.1f points between dx and dx / 2.\n",
                  100 * std::abs(a.report.quality() - b.report.quality()));
    md += line;
  }
  if (full != nullptr) {
    const auto& f = full->result;
    char line[512];
    md +=
        "\nThe paper's headline claim: the same planner with P from the full simulator in each outer "
        "iteration "
        "(ICAPS'16: P fixed in the inner loop), same seed, same dx, same run.\n\n"
        "| scene | planner | outer iterations | SQP iterations | planning | of which simulation | quality |\n"
        "|---|---|---|---|---|---|---|\n";
    std::snprintf(line, sizeof line, "| %s | reduced model (this paper) | - | - | %s | - | %s |\n",
                  full->name.c_str(), Seconds(full->reduced_planning_s).c_str(),
                  Percent(full->reduced_quality).c_str());
    md += line;
    std::snprintf(line, sizeof line, "| %s | full simulator (ICAPS'16) | %d%s | %d | %s | %s | %s |\n",
                  full->name.c_str(), f.outer_iterations, f.converged ? "" : " (limit)", f.sqp_iterations,
                  Seconds(f.planning_seconds).c_str(), Seconds(f.simulation_seconds).c_str(),
                  Percent(f.validation.quality()).c_str());
    md += line;
    std::snprintf(line, sizeof line, "\nPlanning with the reduced model is %.0f times faster.\n",
                  f.planning_seconds / std::max(full->reduced_planning_s, 1e-9));
    md += line;
  }
  return md;
}

int RunBench(const BenchArgs& a) {
  if (a.dx_given) ValidateDxOption(a.dx);
  const fs::path dir = a.scenes.empty() ? scene::DataDir() / "scenes" / "bench" : fs::path(a.scenes);
  if (!fs::is_directory(dir)) throw InputError(dir.string() + ": expected a folder of scene files");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".yaml" && e.path().stem().string().find(a.only) != std::string::npos)
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty())
    throw InputError(dir.string() + ": expected scene files (*.yaml) matching '" + a.only + "'");
  CheckOutputDirectory(a.out, "-o", {"paper.json", "paper.md"});
  EnsureDirectory(a.out);
  // Every scene loads before any work starts: a bad one is a located error up front.
  for (const auto& f : files) (void)scene::LoadSceneFile(f);
  InstallInterruptHandler();
  const bool tty = isatty(2) && !a.json;
  std::vector<Row> rows;
  for (const auto& f : files) {
    if (Interrupted()) break;
    rows.push_back(RunRow(f, a.dx, a.dx_given, tty));
    const Row& r = rows.back();
    if (!a.json)
      std::printf(
          "%-24s plan %s in %.3f s; validation at dx %.1f mm in %.0f s: quality %.1f %%, spilled %.1f %%\n",
          r.name.c_str(), r.status.c_str(), r.planning_s, r.report.dx_m * 1e3, r.report.validation_seconds,
          100 * r.report.quality(), 100 * r.report.fraction_spilled);
    std::fflush(stdout);
  }
  // Convergence: one row again at dx / 2.
  std::vector<Row> convergence;
  if (!a.no_convergence && !Interrupted() && !rows.empty()) {
    const Row* pick = &rows.front();
    for (const Row& r : rows)
      if (!a.convergence.empty() && r.name == a.convergence) pick = &r;
    const Row half = RunRow(pick->scene_file, 0.5 * pick->report.dx_m, true, tty);
    convergence = {*pick, half};
    if (!a.json)
      std::printf("%-24s at dx %.2f mm: quality %.1f %% (%.1f points from dx %.1f mm) in %.0f s\n",
                  half.name.c_str(), half.report.dx_m * 1e3, 100 * half.report.quality(),
                  100 * std::abs(half.report.quality() - pick->report.quality()), pick->report.dx_m * 1e3,
                  half.report.validation_seconds);
  }
  // The paper's claim measured: the ICAPS'16 planner on one row, beside the reduced one.
  std::optional<FullSimRow> full;
  if (!a.no_full_sim && !Interrupted() && !rows.empty()) {
    const Row* pick = &rows.front();
    const std::string want = a.full_sim.empty() ? a.convergence : a.full_sim;
    for (const Row& r : rows)
      if (!want.empty() && r.name == want) pick = &r;
    const scene::Scene s = scene::LoadSceneFile(pick->scene_file);
    const scene::PlanSetup setup = scene::BuildPlanSetup(s);
    scene::FullSimPlanOptions fo;
    fo.max_outer_iterations = a.full_sim_iterations;
    fo.simulation.dx_m = pick->report.dx_m;
    fo.simulation.settle_s = s.validation.settle_s;
    fo.simulation.max_settle_s = std::max(fo.simulation.settle_s, 5.0);
    FullSimRow f;
    f.name = pick->name;
    f.reduced_planning_s = pick->planning_s;
    f.reduced_quality = pick->report.quality();
    f.result = scene::PlanWithFullSimulator(s, setup, fo, [&](const fluid::StepReport& step, double end) {
      if (tty)
        std::fprintf(stderr, "\r  %-24s full-simulator planner: simulating t %.2f / %.2f s   ",
                     pick->name.c_str(), step.time, end);
      return !Interrupted();
    });
    if (tty) std::fprintf(stderr, "\r%90s\r", "");
    if (!f.result.failure.empty())
      throw RunFailure("bench paper: full-simulator planner: " + f.result.failure);
    if (!a.json)
      std::printf(
          "%-24s full-simulator planner (ICAPS'16): %d outer iterations in %.0f s, quality %.1f %%; "
          "%.0f x the reduced planner's %.3f s\n",
          f.name.c_str(), f.result.outer_iterations, f.result.planning_seconds,
          100 * f.result.validation.quality(),
          f.result.planning_seconds / std::max(f.reduced_planning_s, 1e-9), f.reduced_planning_s);
    full = std::move(f);
  }
  const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%d", std::gmtime(&now));
  Json j;
  j["format"] = "pourplan.bench_paper/1";
  j["date"] = when;
  j["interrupted"] = Interrupted();
  Json jr = Json::array();
  for (const Row& r : rows) jr.push_back(RowJson(r));
  j["rows"] = jr;
  if (convergence.size() == 2) {
    j["convergence"] = {{"row", convergence[0].name},
                        {"dx_m", convergence[0].report.dx_m},
                        {"half_dx_m", convergence[1].report.dx_m},
                        {"quality", convergence[0].report.quality()},
                        {"half_dx_quality", convergence[1].report.quality()},
                        {"half_dx_validation_seconds", convergence[1].report.validation_seconds},
                        {"half_dx_particles", convergence[1].report.particles_total},
                        {"difference_points",
                         100 * std::abs(convergence[0].report.quality() - convergence[1].report.quality())}};
  }
  if (full) {
    const auto& f = full->result;
    Json q = Json::array();
    for (double v : f.quality_per_iteration) q.push_back(v);
    j["full_simulator_planner"] = {
        {"row", full->name},
        {"seed", f.seed},
        {"outer_iterations", f.outer_iterations},
        {"converged", f.converged},
        {"sqp_iterations", f.sqp_iterations},
        {"planning_seconds", f.planning_seconds},
        {"simulation_seconds", f.simulation_seconds},
        {"quality", f.validation.quality()},
        {"quality_per_iteration", q},
        {"dx_m", f.validation.dx_m},
        {"reduced_planning_seconds", full->reduced_planning_s},
        {"reduced_quality", full->reduced_quality},
        {"speedup", f.planning_seconds / std::max(full->reduced_planning_s, 1e-9)}};
  }
  Json paper = Json::array();
  for (const PaperRow& p : kPaper)
    paper.push_back({{"benchmark", p.benchmark},
                     {"viscosity_pa_s", p.mu},
                     {"planning", p.planning},
                     {"validation", p.validation},
                     {"quality", p.quality}});
  j["paper_table_1"] = paper;
  const fs::path json_file = fs::path(a.out) / "paper.json", md_file = fs::path(a.out) / "paper.md";
  WriteFileAtomically(json_file, j.dump(1) + "\n");
  WriteFileAtomically(md_file, Markdown(rows, convergence, full ? &*full : nullptr, when));
  if (a.json) {
    std::printf("%s\n", j.dump(1).c_str());
  } else {
    std::printf("wrote %s and %s\n", json_file.c_str(), md_file.c_str());
  }
  return Interrupted() ? static_cast<int>(kExitInterrupted) : static_cast<int>(kExitOk);
}

}  // namespace

void RegisterBench(CLI::App& app, Action* action) {
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks that plan and validate (docs/validation.md)");
  bench->require_subcommand(1);
  auto args = std::make_shared<BenchArgs>();
  CLI::App* paper = bench->add_subcommand(
      "paper",
      "Plan and validate every benchmark scene; a table beside the paper's Table I (JSON + markdown)");
  paper->add_option("--scenes", args->scenes,
                    "Folder of scene files (default: the built-in data/scenes/bench)");
  paper->add_option("-o,--out", args->out, "Folder for paper.json and paper.md")->capture_default_str();
  paper->add_option("--only", args->only, "Only the scenes whose name contains this");
  paper->add_option("--dx", args->dx, "Validation cell size [m] (default: each scene's validation.dx_m)")
      ->each([args](const std::string&) { args->dx_given = true; });
  paper->add_option("--convergence-row", args->convergence,
                    "The scene validated again at dx / 2 (default: the first)");
  paper->add_flag("--no-convergence", args->no_convergence, "Skip the dx / 2 run");
  paper->add_option(
      "--full-sim-row", args->full_sim,
      "The scene also planned with P from the full simulator, ICAPS'16 (default: the convergence row)");
  paper->add_option("--full-sim-iterations", args->full_sim_iterations, "Its outer iterations at most")
      ->capture_default_str();
  paper->add_flag("--no-full-sim", args->no_full_sim, "Skip the full-simulator planner");
  paper->add_flag("--json", args->json, "Print the JSON instead of text");
  paper->callback([action, args] { *action = [args] { return RunBench(*args); }; });
}

}  // namespace pourplan::apps
