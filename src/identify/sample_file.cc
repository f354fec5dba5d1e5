#include "pourplan/identify/sample_file.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/format.h"

namespace pourplan::identify {
namespace {

using Json = nlohmann::ordered_json;
constexpr const char* kSchema = "pourplan.samples/1";
// One row per step; NaN (no dynamic head) is written as null.
const std::vector<std::string> kColumns = {"pour",  "time", "dt",       "theta",      "vol", "vol_before",
                                           "v_out", "left", "dh_table", "dh_dynamic", "area"};

Json Number(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

}  // namespace

std::vector<model::PourSample> SampleSet::AllSamples() const {
  std::vector<model::PourSample> all;
  for (const auto& p : pours) all.insert(all.end(), p.samples.begin(), p.samples.end());
  return all;
}

void SaveSampleSet(const SampleSet& set, const std::filesystem::path& path) {
  Json j;
  j["schema"] = kSchema;
  Json profile = Json::array();
  for (const auto& rz : set.container.profile) profile.push_back(Json::array({rz.x(), rz.y()}));
  j["container"] = {{"name", set.container.name},
                    {"hash", set.container_hash},
                    {"profile", profile},
                    {"wall_thickness", set.container.wall_thickness},
                    {"base_thickness", set.container.base_thickness}};
  j["liquid"] = {
      {"name", set.liquid.name}, {"density", set.liquid.density}, {"viscosity", set.liquid.viscosity}};
  j["dx_m"] = set.dx;
  j["seed"] = set.seed;
  j["runs"] = set.runs;
  j["shard"] = set.shard;
  j["wall_seconds"] = set.wall_seconds;
  j["command"] = set.command;
  j["columns"] = kColumns;
  Json pours = Json::array();
  for (const auto& p : set.pours) {
    Json q;
    q["index"] = p.spec.index;
    q["final_theta"] = p.spec.final_theta;
    q["tilt_seconds"] = p.spec.tilt_seconds;
    q["hold_seconds"] = p.spec.hold_seconds;
    q["fill_fraction"] = p.spec.fill_fraction;
    q["pivot"] = p.spec.pivot == fluid::TiltPivot::kLip ? "lip" : "center";
    q["knot_times"] = p.spec.knot_times;
    q["knot_thetas"] = p.spec.knot_thetas;
    q["seeded_volume_m3"] = p.seeded_volume;
    q["particles"] = p.particles;
    q["steps"] = p.steps;
    q["wall_seconds"] = p.wall_seconds;
    Json rows = Json::array();
    for (const auto& s : p.samples) {
      rows.push_back(Json::array({s.pour, s.time, s.dt, s.theta, s.vol, s.vol_before, Number(s.v_out), s.left,
                                  s.dh_table, Number(s.dh_dynamic), s.area}));
    }
    q["samples"] = std::move(rows);
    pours.push_back(std::move(q));
  }
  j["pours"] = std::move(pours);
  WriteFileAtomically(path, j.dump() + "\n");
}

SampleSet LoadSampleSet(const std::filesystem::path& path) {
  const std::string where = path.string();
  Json j;
  try {
    j = Json::parse(ReadFile(path));
  } catch (const Json::parse_error& e) {
    throw InputError(where + ": expected a JSON sample file (" + e.what() + ")");
  }
  auto need = [&](const Json& o, const char* key, const std::string& at) -> const Json& {
    if (!o.is_object() || !o.contains(key)) throw InputError(where + ": " + at + key + ": missing");
    return o.at(key);
  };
  auto number = [&](const Json& o, const char* key, const std::string& at) {
    const Json& v = need(o, key, at);
    if (!v.is_number()) throw InputError(where + ": " + at + key + ": expected a number, found " + v.dump());
    return v.get<double>();
  };
  auto text = [&](const Json& o, const char* key, const std::string& at) {
    const Json& v = need(o, key, at);
    if (!v.is_string()) throw InputError(where + ": " + at + key + ": expected a string, found " + v.dump());
    return v.get<std::string>();
  };
  if (text(j, "schema", "") != kSchema) {
    throw InputError(where + ": schema: expected " + std::string(kSchema) + ", found " + j["schema"].dump());
  }
  SampleSet s;
  const Json& container = need(j, "container", "");
  s.container.name = text(container, "name", "container.");
  s.container_hash = text(container, "hash", "container.");
  const Json& profile = need(container, "profile", "container.");
  if (!profile.is_array()) throw InputError(where + ": container.profile: expected a list of [r, z]");
  for (const Json& rz : profile) {
    if (!rz.is_array() || rz.size() != 2 || !rz[0].is_number() || !rz[1].is_number()) {
      throw InputError(where + ": container.profile: expected [r, z] pairs, found " + rz.dump());
    }
    s.container.profile.emplace_back(rz[0].get<double>(), rz[1].get<double>());
  }
  s.container.wall_thickness = number(container, "wall_thickness", "container.");
  s.container.base_thickness = number(container, "base_thickness", "container.");
  if (auto problem = geometry::CheckContainerSpec(s.container)) {
    throw InputError(where + ": container." + problem->field + ": " + problem->message);
  }
  const geometry::Container built(s.container);
  if (built.content_hash() != s.container_hash) {
    throw InputError(where + ": container.hash: expected the hash of the recorded geometry, found " +
                     s.container_hash);
  }
  const Json& liquid = need(j, "liquid", "");
  s.liquid.name = text(liquid, "name", "liquid.");
  s.liquid.density = number(liquid, "density", "liquid.");
  s.liquid.viscosity = number(liquid, "viscosity", "liquid.");
  s.dx = number(j, "dx_m", "");
  s.seed = static_cast<unsigned>(number(j, "seed", ""));
  s.runs = static_cast<int>(number(j, "runs", ""));
  s.shard = text(j, "shard", "");
  s.wall_seconds = number(j, "wall_seconds", "");
  s.command = text(j, "command", "");
  const Json& pours = need(j, "pours", "");
  if (!pours.is_array()) throw InputError(where + ": pours: expected a list");
  for (std::size_t i = 0; i < pours.size(); ++i) {
    const std::string at = "pours[" + std::to_string(i) + "].";
    const Json& q = pours[i];
    PourResult p;
    p.spec.index = static_cast<int>(number(q, "index", at));
    p.spec.final_theta = number(q, "final_theta", at);
    p.spec.tilt_seconds = number(q, "tilt_seconds", at);
    p.spec.hold_seconds = number(q, "hold_seconds", at);
    p.spec.fill_fraction = number(q, "fill_fraction", at);
    const std::string pivot = text(q, "pivot", at);
    if (pivot != "lip" && pivot != "center")
      throw InputError(where + ": " + at + "pivot: expected lip or center, found '" + pivot + "'");
    p.spec.pivot = pivot == "lip" ? fluid::TiltPivot::kLip : fluid::TiltPivot::kCenter;
    const Eigen::Vector3d turn = fluid::TiltPivotPoint(built, p.spec.pivot);
    p.spec.knot_times = need(q, "knot_times", at).get<std::vector<double>>();
    p.spec.knot_thetas = need(q, "knot_thetas", at).get<std::vector<double>>();
    p.seeded_volume = number(q, "seeded_volume_m3", at);
    p.particles = static_cast<int>(number(q, "particles", at));
    p.steps = static_cast<int>(number(q, "steps", at));
    p.wall_seconds = number(q, "wall_seconds", at);
    const Json& rows = need(q, "samples", at);
    if (!rows.is_array()) throw InputError(where + ": " + at + "samples: expected a list of rows");
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const Json& row = rows[r];
      if (!row.is_array() || row.size() != kColumns.size()) {
        throw InputError(where + ": " + at + "samples[" + std::to_string(r) + "]: expected " +
                         std::to_string(kColumns.size()) + " values (columns), found " + row.dump());
      }
      auto col = [&](std::size_t c) {
        if (row[c].is_null()) return std::numeric_limits<double>::quiet_NaN();
        if (!row[c].is_number()) {
          throw InputError(where + ": " + at + "samples[" + std::to_string(r) + "][" + std::to_string(c) +
                           "] (" + kColumns[c] + "): expected a number, found " + row[c].dump());
        }
        return row[c].get<double>();
      };
      model::PourSample m;
      m.pour = static_cast<int>(col(0));
      m.time = col(1);
      m.dt = col(2);
      m.theta = col(3);
      m.vol = col(4);
      m.vol_before = col(5);
      m.v_out = col(6);
      m.left = static_cast<int>(col(7));
      m.dh_table = col(8);
      m.dh_dynamic = col(9);
      m.area = col(10);
      m.pivot = {turn.x(), turn.z()};
      p.samples.push_back(m);
    }
    s.pours.push_back(std::move(p));
  }
  return s;
}

SampleSet MergeSampleSets(const std::vector<SampleSet>& shards, const std::vector<std::string>& names) {
  if (shards.empty()) throw InputError("identify merge: expected at least one sample file");
  SampleSet merged = shards.front();
  merged.pours.clear();
  merged.shard.clear();
  merged.wall_seconds = 0.0;
  std::set<int> seen;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const SampleSet& s = shards[i];
    const std::string& name = names.at(i);
    auto differ = [&](const std::string& what, const std::string& mine, const std::string& first) {
      if (mine != first) {
        throw InputError(name + ": " + what + ": expected " + first + " as in " + names.front() + ", found " +
                         mine);
      }
    };
    differ("container.hash", s.container_hash, merged.container_hash);
    differ("liquid",
           s.liquid.name + " " + FormatNumber(s.liquid.density) + " " + FormatNumber(s.liquid.viscosity),
           merged.liquid.name + " " + FormatNumber(merged.liquid.density) + " " +
               FormatNumber(merged.liquid.viscosity));
    differ("dx_m", FormatNumber(s.dx), FormatNumber(merged.dx));
    differ("seed", std::to_string(s.seed), std::to_string(merged.seed));
    differ("runs", std::to_string(s.runs), std::to_string(merged.runs));
    for (const auto& p : s.pours) {
      if (!seen.insert(p.spec.index).second) {
        throw InputError(name + ": pour " + std::to_string(p.spec.index) + " is also in another sample file");
      }
      merged.pours.push_back(p);
    }
    merged.wall_seconds += s.wall_seconds;
  }
  std::sort(merged.pours.begin(), merged.pours.end(),
            [](const PourResult& a, const PourResult& b) { return a.spec.index < b.spec.index; });
  return merged;
}

}  // namespace pourplan::identify
