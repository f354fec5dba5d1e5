#include "pourplan/scene/model_file.h"

#include <algorithm>
#include <sstream>
#include <vector>

#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/format.h"
#include "pourplan/scene/container_file.h"
#include "yaml_reader.h"

namespace pourplan::scene {
namespace fs = std::filesystem;
namespace {

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string Num(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

void WriteQuality(std::ostringstream& o, const char* indent, const model::FitQuality& q) {
  o << indent << "samples: " << q.samples << "\n"
    << indent << "r2: " << Num(q.r2) << "\n"
    << indent << "v_out_rmse_m_s: " << Num(q.rmse) << "\n"
    << indent << "v_out_relative_rmse: " << Num(q.relative_rmse) << "\n";
}

void WriteForm(std::ostringstream& o, const char* name, const model::ModelCoefficients& c,
               const ModelQuality& q) {
  o << "  " << name << ":\n"
    << "    coefficients: {a: " << Num(c.g[0]) << ", b: " << Num(c.g[1]) << ", c: " << Num(c.g[2])
    << ", d: " << Num(c.g[3]) << ", e: " << Num(c.g[4]) << ", f: " << Num(c.g[5]);
  if (c.form == model::ModelForm::kLagged)  // the lagged form's cross terms s w, s w^2, s^2 w
    o << ", sw: " << Num(c.g[6]) << ", sw2: " << Num(c.g[7]) << ", s2w: " << Num(c.g[8]);
  o << "}\n"
    << "    discharge: " << Num(c.discharge) << "\n"
    << "    discharge_tilt: " << Num(c.discharge_tilt) << "\n";
  if (c.form == model::ModelForm::kLagged) {
    o << "    discharge_lead: " << Num(c.discharge_lead) << "\n"
      << "    discharge_head: " << Num(c.discharge_head) << "\n"
      << "    discharge_head_tilt: " << Num(c.discharge_head_tilt) << "\n"
      << "    discharge_tilt2: " << Num(c.discharge_tilt2) << "\n"
      << "    spin_head: " << Num(c.spin_head) << "\n"
      << "    slosh_frequency: " << Num(c.slosh_frequency) << "\n"
      << "    slosh_damping: " << Num(c.slosh_damping) << "\n";
  }
  o << "    lag_seconds: " << Num(c.lag_seconds) << "\n"
    << "    training:\n";
  WriteQuality(o, "      ", q.training);
  if (q.held_out) {
    o << "    held_out:\n";
    WriteQuality(o, "      ", *q.held_out);
    o << "      max_volume_error: " << Num(q.held_out_max_volume_error.value_or(0)) << "\n"
      << "      mean_volume_error: " << Num(q.held_out_mean_volume_error.value_or(0)) << "\n";
  }
  if (q.cross_validation_max_volume_error) {
    o << "    cross_validation: {folds: " << q.cross_validation_folds
      << ", max_volume_error: " << Num(*q.cross_validation_max_volume_error)
      << ", mean_volume_error: " << Num(q.cross_validation_mean_volume_error.value_or(0)) << "}\n";
  }
  if (q.stop_test) {
    o << "    stop_test: {pours: " << q.stop_test->pours
      << ", max_volume_error: " << Num(q.stop_test->max_volume_error)
      << ", max_final_volume_error: " << Num(q.stop_test->max_final_volume_error)
      << ", mean_final_volume_error: " << Num(q.stop_test->mean_final_volume_error) << "}\n";
  }
}

model::FitQuality ReadQuality(const YamlReader& in, const YAML::Node& node, const std::string& key) {
  in.ExpectMap(
      node, key,
      {"samples", "r2", "v_out_rmse_m_s", "v_out_relative_rmse", "max_volume_error", "mean_volume_error"});
  model::FitQuality q;
  q.samples = in.Integer(in.Require(node, key, "samples"), YamlReader::Join(key, "samples"));
  q.r2 = in.Number(in.Require(node, key, "r2"), YamlReader::Join(key, "r2"));
  q.rmse = in.Number(in.Require(node, key, "v_out_rmse_m_s"), YamlReader::Join(key, "v_out_rmse_m_s"));
  q.relative_rmse =
      in.Number(in.Require(node, key, "v_out_relative_rmse"), YamlReader::Join(key, "v_out_relative_rmse"));
  return q;
}

void ReadForm(const YamlReader& in, const YAML::Node& forms, model::ModelForm form,
              model::ModelCoefficients* c, ModelQuality* q) {
  const char* name = model::ToString(form);
  const std::string key = std::string("forms.") + name;
  const YAML::Node node = in.Require(forms, "forms", name);
  in.ExpectMap(node, key,
               {"coefficients", "discharge", "discharge_tilt", "discharge_lead", "discharge_head",
                "discharge_head_tilt", "discharge_tilt2", "spin_head", "slosh_frequency", "slosh_damping",
                "lag_seconds", "training", "held_out", "cross_validation", "stop_test"});
  const std::string ck = key + ".coefficients";
  const YAML::Node co = in.Require(node, key, "coefficients");
  in.ExpectMap(co, ck, {"a", "b", "c", "d", "e", "f", "sw", "sw2", "s2w"});
  const char* names[9] = {"a", "b", "c", "d", "e", "f", "sw", "sw2", "s2w"};
  c->form = form;
  for (int i = 0; i < 6; ++i) {
    c->g[static_cast<std::size_t>(i)] =
        in.Number(in.Require(co, ck, names[i]), YamlReader::Join(ck, names[i]));
  }
  // The lagged form's cross terms and lead (absent in version-2 files: 0, the same model).
  if (form == model::ModelForm::kLagged) {
    for (int i = 6; i < 9; ++i) {
      if (co[names[i]])
        c->g[static_cast<std::size_t>(i)] = in.Number(co[names[i]], YamlReader::Join(ck, names[i]));
    }
    if (node["discharge_lead"])
      c->discharge_lead = in.Number(node["discharge_lead"], key + ".discharge_lead");
    // kappa's head terms (absent before version 5: 0, the same model).
    for (auto [name_k, value] : {std::pair<const char*, double*>{"discharge_head", &c->discharge_head},
                                 {"discharge_head_tilt", &c->discharge_head_tilt},
                                 {"discharge_tilt2", &c->discharge_tilt2}}) {
      if (node[name_k]) *value = in.Number(node[name_k], key + "." + name_k);
    }
    if (node["spin_head"]) {  // absent before version 4: 0, no centrifugal head
      c->spin_head = in.Number(node["spin_head"], key + ".spin_head");
      if (!(c->spin_head >= 0 && c->spin_head <= 2))
        in.Fail(node["spin_head"], key + ".spin_head", "expected a gain in [0, 2] (1: the physical head)");
    }
    if (node["slosh_frequency"]) {  // absent before version 4: 0, the first-order lag
      c->slosh_frequency = in.Number(node["slosh_frequency"], key + ".slosh_frequency");
      if (!(c->slosh_frequency >= 0))
        in.Fail(node["slosh_frequency"], key + ".slosh_frequency", "expected a frequency >= 0 rad/s");
      const YAML::Node damping = in.Require(node, key, "slosh_damping");
      c->slosh_damping = in.Number(damping, key + ".slosh_damping");
      if (c->slosh_frequency > 0 && !(c->slosh_damping > 0))
        in.Fail(damping, key + ".slosh_damping", "expected a damping ratio > 0");
    }
  }
  c->discharge = in.Number(in.Require(node, key, "discharge"), key + ".discharge");
  c->discharge_tilt = in.Number(in.Require(node, key, "discharge_tilt"), key + ".discharge_tilt");
  const YAML::Node lag = in.Require(node, key, "lag_seconds");
  c->lag_seconds = in.Number(lag, key + ".lag_seconds");
  if (!(c->lag_seconds >= 0)) in.Fail(lag, key + ".lag_seconds", "expected a time >= 0 s");
  if (form == model::ModelForm::kPaper) {  // the paper's form has no discharge factor, no lag
    c->discharge = 1.0;
    c->discharge_tilt = 0.0;
  }
  if (form != model::ModelForm::kLagged) c->lag_seconds = 0.0;
  q->training = ReadQuality(in, in.Require(node, key, "training"), key + ".training");
  if (node["held_out"]) {
    const YAML::Node h = node["held_out"];
    q->held_out = ReadQuality(in, h, key + ".held_out");
    q->held_out_max_volume_error =
        in.Number(in.Require(h, key + ".held_out", "max_volume_error"), key + ".held_out.max_volume_error");
    q->held_out_mean_volume_error =
        in.Number(in.Require(h, key + ".held_out", "mean_volume_error"), key + ".held_out.mean_volume_error");
  }
  if (node["cross_validation"]) {  // optional: files made before it have none
    const YAML::Node cv = node["cross_validation"];
    const std::string cvk = key + ".cross_validation";
    in.ExpectMap(cv, cvk, {"folds", "max_volume_error", "mean_volume_error"});
    const YAML::Node folds = in.Require(cv, cvk, "folds");
    q->cross_validation_folds = in.Integer(folds, cvk + ".folds");
    if (q->cross_validation_folds < 2) in.Fail(folds, cvk + ".folds", "expected at least 2 folds");
    q->cross_validation_max_volume_error =
        in.Number(in.Require(cv, cvk, "max_volume_error"), cvk + ".max_volume_error");
    q->cross_validation_mean_volume_error =
        in.Number(in.Require(cv, cvk, "mean_volume_error"), cvk + ".mean_volume_error");
  }
  if (node["stop_test"]) {  // optional: files made before it, or runs without it, have none
    const YAML::Node st = node["stop_test"];
    const std::string sk = key + ".stop_test";
    in.ExpectMap(st, sk, {"pours", "max_volume_error", "max_final_volume_error", "mean_final_volume_error"});
    ModelQuality::StopTest t;
    const YAML::Node pours = in.Require(st, sk, "pours");
    t.pours = in.Integer(pours, sk + ".pours");
    if (t.pours < 1) in.Fail(pours, sk + ".pours", "expected at least 1 pour");
    auto share = [&](const char* field) {
      const YAML::Node v = in.Require(st, sk, field);
      const double x = in.Number(v, sk + "." + field);
      if (!(x >= 0)) in.Fail(v, sk + "." + field, "expected a share of the fill >= 0");
      return x;
    };
    t.max_volume_error = share("max_volume_error");
    t.max_final_volume_error = share("max_final_volume_error");
    t.mean_final_volume_error = share("mean_final_volume_error");
    q->stop_test = t;
  }
}

}  // namespace

void SaveModelFile(const ModelFile& m, const fs::path& path) {
  std::ostringstream o;
  o << "# pourplan reduced model (docs/identify.md): v_out = g(theta, vol), Eq. Pred / Eq. Model\n"
    << "version: 6\n"
    << "container: {name: " << Quote(m.container_name) << ", hash: " << Quote(m.container_hash) << "}\n"
    << "liquid: {name: " << Quote(m.liquid.name) << ", density: " << Num(m.liquid.density)
    << ", viscosity: " << Num(m.liquid.viscosity) << "}\n"
    << "dx_m: " << Num(m.dx) << "\n"
    << "runs: " << m.runs << "\n"
    << "runs_requested: " << m.runs_requested << "\n"
    << "held_out_runs: " << m.held_out_runs << "\n"
    << "seed: " << m.seed << "\n"
    << "samples: " << m.samples << "\n"
    << "outflow_samples: " << m.outflow_samples << "\n"
    << "use: " << model::ToString(m.use) << "   # the form the planner uses: paper | discharge | lagged\n"
    << "forms:\n";
  for (model::ModelForm f : kModelForms)
    WriteForm(o, model::ToString(f), m.Form(f).coefficients, m.Form(f).quality);
  o << "command: " << Quote(m.command) << "\n"
    << "wall_seconds: " << Num(m.wall_seconds) << "\n"
    << "note: " << Quote(m.note) << "\n";
  WriteFileAtomically(path, o.str());
}

ModelFile LoadModelFile(const fs::path& path) {
  const YamlReader in(path);
  const YAML::Node& root = in.root();
  in.ExpectMap(root, "",
               {"version", "container", "liquid", "dx_m", "runs", "runs_requested", "held_out_runs", "seed",
                "samples", "outflow_samples", "use", "forms", "command", "wall_seconds", "note"});
  const YAML::Node version = in.Require(root, "", "version");
  // Version 1 (two forms, no lag) is not read: its samples can be refitted with
  // `pourplan identify merge SAMPLES -o MODEL`. Version 2 is version 3 without the lagged
  // form's cross terms and lead term, version 3 is version 4 without its centrifugal head
  // and second-order lag, version 4 is version 5 without kappa's head terms (each read as 0:
  // the model it was fitted as); version 6 adds the stop test's figures (absent: none).
  const int v = in.Integer(version, "version");
  if (v < 2 || v > 6)
    in.Fail(version, "version", "expected 2 to 6 (remake older models with pourplan identify merge)");
  ModelFile m;
  const YAML::Node c = in.Require(root, "", "container");
  in.ExpectMap(c, "container", {"name", "hash"});
  m.container_name = in.String(in.Require(c, "container", "name"), "container.name");
  m.container_hash = in.String(in.Require(c, "container", "hash"), "container.hash");
  const YAML::Node l = in.Require(root, "", "liquid");
  in.ExpectMap(l, "liquid", {"name", "density", "viscosity"});
  m.liquid.name = in.String(in.Require(l, "liquid", "name"), "liquid.name");
  m.liquid.density = in.Number(in.Require(l, "liquid", "density"), "liquid.density");
  m.liquid.viscosity = in.Number(in.Require(l, "liquid", "viscosity"), "liquid.viscosity");
  m.dx = in.Number(in.Require(root, "", "dx_m"), "dx_m");
  m.runs = in.Integer(in.Require(root, "", "runs"), "runs");
  m.runs_requested = in.Integer(in.Require(root, "", "runs_requested"), "runs_requested");
  m.held_out_runs = in.Integer(in.Require(root, "", "held_out_runs"), "held_out_runs");
  m.seed = static_cast<unsigned>(in.Integer(in.Require(root, "", "seed"), "seed"));
  m.samples = in.Integer(in.Require(root, "", "samples"), "samples");
  m.outflow_samples = in.Integer(in.Require(root, "", "outflow_samples"), "outflow_samples");
  const YAML::Node use = in.Require(root, "", "use");
  try {
    m.use = model::ParseModelForm(in.String(use, "use"), "use");
  } catch (const InputError&) {
    in.Fail(use, "use", "expected paper, discharge or lagged");
  }
  const YAML::Node forms = in.Require(root, "", "forms");
  in.ExpectMap(forms, "forms", {"paper", "discharge", "lagged"});
  for (model::ModelForm f : kModelForms) ReadForm(in, forms, f, &m.Form(f).coefficients, &m.Form(f).quality);
  m.command = in.String(in.Require(root, "", "command"), "command");
  m.wall_seconds = in.Number(in.Require(root, "", "wall_seconds"), "wall_seconds");
  m.note = root["note"] ? in.String(root["note"], "note", /*allow_empty=*/true) : "";
  return m;
}

model::Liquid LoadLiquidFile(const fs::path& path) {
  const YamlReader in(path);
  const YAML::Node& root = in.root();
  in.ExpectMap(root, "", {"name", "density", "viscosity"});
  model::Liquid l;
  l.name = in.String(in.Require(root, "", "name"), "name");
  const YAML::Node d = in.Require(root, "", "density"), v = in.Require(root, "", "viscosity");
  l.density = in.Number(d, "density");
  l.viscosity = in.Number(v, "viscosity");
  if (!(l.density > 0))
    in.Fail(d, "density", "expected a density > 0 kg/m^3, found " + FormatNumber(l.density));
  if (!(l.viscosity >= 0 && l.viscosity <= 1e4)) {
    in.Fail(v, "viscosity",
            "expected a dynamic viscosity in [0, 1e4] Pa s, found " + FormatNumber(l.viscosity));
  }
  return l;
}

model::Liquid LoadLiquidArgument(const std::string& argument) {
  std::error_code ec;
  if (fs::exists(argument, ec)) return LoadLiquidFile(argument);
  const bool plain =
      argument.find('/') == std::string::npos && fs::path(argument).extension().empty() && !argument.empty();
  if (plain) {
    const fs::path builtin = DataDir() / "liquids" / (argument + ".yaml");
    if (fs::exists(builtin, ec)) return LoadLiquidFile(builtin);
  }
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(DataDir() / "liquids", ec)) {
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw InputError(argument + ": file not found, expected a liquid file or a built-in name (" + list + ")");
}

}  // namespace pourplan::scene
