// pourplan tables build | query

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "commands.h"
#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/format.h"
#include "pourplan/common/math.h"
#include "pourplan/geometry/container_tables.h"
#include "pourplan/scene/container_file.h"
#include "table_output.h"

namespace pourplan::apps {
namespace {
namespace fs = std::filesystem;

struct TableCliOptions {
  double theta_step_deg = 1.0;
  int volume_samples = 201;
  int slice_cells = 256;
};

void AddTableOptions(CLI::App* sub, TableCliOptions* o) {
  sub->add_option("--theta-step-deg", o->theta_step_deg, "Tilt sampling [deg] in [0.1, 1], dividing 180")
      ->capture_default_str();
  sub->add_option("--volume-samples", o->volume_samples, "Samples of the volume over [0, |B|], 3 to 1001")
      ->capture_default_str();
  sub->add_option("--slice-cells", o->slice_cells,
                  "Flood cells across the larger of the container's diameter and height, 16 to 2048")
      ->capture_default_str();
}

geometry::TableOptions ToTableOptions(const TableCliOptions& o) {
  geometry::TableOptions t;
  t.theta_step_deg = o.theta_step_deg;
  t.volume_samples = o.volume_samples;
  t.slice_cells = o.slice_cells;
  try {
    t.Validate();
  } catch (const InputError& e) {
    // The library names its fields ("table options: volume_samples: ..."); a user typed flags.
    std::string m = e.what();
    const std::string prefix = "table options: ";
    if (m.rfind(prefix, 0) == 0) m = m.substr(prefix.size());
    for (const auto& [field, flag] :
         {std::pair<std::string, std::string>{"theta_step_deg", "--theta-step-deg"},
          {"volume_samples", "--volume-samples"},
          {"slice_cells", "--slice-cells"}}) {
      if (m.rfind(field + ":", 0) == 0) m = flag + m.substr(field.size());
    }
    throw InputError(m);
  }
  return t;
}

struct BuildArgs {
  std::string container;
  std::string output;
  std::string plot_dir;
  TableCliOptions table;
};

int RunBuild(const BuildArgs& a) {
  // Validate everything before any work or output.
  const geometry::Container container = scene::LoadContainerArgument(a.container);
  const geometry::TableOptions options = ToTableOptions(a.table);
  const fs::path out = a.output.empty() ? fs::path(container.name() + ".tables.json") : fs::path(a.output);
  CheckOutputFile(out, "-o");
  if (!a.plot_dir.empty()) CheckOutputDirectory(a.plot_dir, "--plot", TablePlotNames(container.name()));
  geometry::TableBuildSummary summary;
  const auto tables = geometry::ContainerTables::Build(container, options, &summary);
  tables.Save(out);
  std::printf("%s: %s\n", container.name().c_str(), summary.BriefReport().c_str());
  std::printf("  |B| = %.1f ml, capacity at 30/60/90 deg = %.1f / %.1f / %.1f ml\n",
              tables.bounding_volume() * 1e6, tables.Capacity(DegToRad(30)) * 1e6,
              tables.Capacity(DegToRad(60)) * 1e6, tables.Capacity(DegToRad(90)) * 1e6);
  std::printf("  wrote %s (tables hash %s)\n", out.string().c_str(), tables.tables_hash().c_str());
  if (!a.plot_dir.empty()) {
    for (const auto& p : WriteTablePlots(tables, a.plot_dir)) std::printf("  wrote %s\n", p.string().c_str());
  }
  return kExitOk;
}

struct QueryArgs {
  std::string container;
  double theta_deg = 0.0;
  std::optional<double> volume_m3;
  std::optional<double> volume_ml;
  std::string tables_file;
  TableCliOptions table;
};

int RunQuery(const QueryArgs& a) {
  const geometry::Container container = scene::LoadContainerArgument(a.container);
  const geometry::TableOptions options = ToTableOptions(a.table);
  if (!(a.theta_deg >= 0.0 && a.theta_deg <= 180.0)) {
    throw InputError("--theta-deg: expected a tilt in [0, 180] degrees, found " + FormatNumber(a.theta_deg));
  }
  if (a.volume_m3.has_value() == a.volume_ml.has_value()) {
    throw InputError("--volume: expected exactly one of --volume [m^3] or --volume-ml, found " +
                     std::string(a.volume_m3 ? "both" : "neither"));
  }
  const double vol = a.volume_m3 ? *a.volume_m3 : *a.volume_ml * 1e-6;
  const double vb = container.bounding_volume();
  if (!(vol >= 0.0 && vol <= vb * (1 + 1e-12))) {
    throw InputError(std::string(a.volume_m3 ? "--volume" : "--volume-ml") + ": expected a volume in [0, " +
                     (a.volume_m3 ? FormatNumber(vb) + "] m^3" : FormatNumber(vb * 1e6) + "] ml") +
                     " (the container's |B|), found " +
                     (a.volume_m3 ? FormatNumber(*a.volume_m3) : FormatNumber(*a.volume_ml)));
  }
  std::optional<geometry::ContainerTables> tables;
  if (!a.tables_file.empty()) {
    tables = geometry::ContainerTables::Load(a.tables_file, container, options);
    if (!tables) {
      std::fprintf(stderr,
                   "pourplan: note: %s was built for another geometry or other options (stale); "
                   "rebuilt in memory, the file is left as it is\n",
                   a.tables_file.c_str());
    }
  }
  if (!tables) tables = geometry::ContainerTables::Build(container, options);
  const double theta = DegToRad(a.theta_deg);
  const geometry::TableSample s = tables->Lookup(theta, vol);
  nlohmann::ordered_json j;
  j["level_m"] = s.level_m;
  j["dh_m"] = s.dh_m;
  j["area_m2"] = s.area_m2;
  j["centroid_m"] = {s.centroid_m.x(), s.centroid_m.y()};
  j["capacity_m3"] = tables->Capacity(theta);
  j["bounding_volume_m3"] = tables->bounding_volume();
  std::printf("%s\n", j.dump().c_str());
  return kExitOk;
}

}  // namespace

void RegisterTables(CLI::App& app, Action* action) {
  CLI::App* tables =
      app.add_subcommand("tables", "Container tables A, dh, h_w, e and capacity over (theta, vol)");
  tables->require_subcommand(1);

  auto build_args = std::make_shared<BuildArgs>();
  CLI::App* build =
      tables->add_subcommand("build", "Build the tables by watershed, save them, and plot them");
  build->add_option("container", build_args->container, "Container file (YAML) or built-in name")->required();
  build->add_option("-o,--output", build_args->output, "Table file to write [default: NAME.tables.json]");
  build->add_option("--plot", build_args->plot_dir, "Folder for heat maps of A and dh (SVG)");
  AddTableOptions(build, &build_args->table);
  build->callback([action, build_args] { *action = [build_args] { return RunBuild(*build_args); }; });

  auto query_args = std::make_shared<QueryArgs>();
  CLI::App* query = tables->add_subcommand("query", "Print one table lookup as JSON");
  query->add_option("container", query_args->container, "Container file (YAML) or built-in name")->required();
  query->add_option("--theta-deg", query_args->theta_deg, "Tilt [deg], 0..180")->required();
  query->add_option("--volume", query_args->volume_m3, "Liquid volume in the container [m^3]");
  query->add_option("--volume-ml", query_args->volume_ml, "Liquid volume in the container [ml]");
  query->add_option("--tables", query_args->tables_file,
                    "Use this table file when it matches the container and options (else rebuild)");
  AddTableOptions(query, &query_args->table);
  query->callback([action, query_args] { *action = [query_args] { return RunQuery(*query_args); }; });
}

}  // namespace pourplan::apps
