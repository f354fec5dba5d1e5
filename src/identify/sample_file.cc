#include "pourplan/identify/sample_file.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/format.h"
#include "pourplan/common/math.h"
#include "pourplan/fluid/simulator.h"

namespace pourplan::identify {
namespace {

using Json = nlohmann::ordered_json;
constexpr const char* kSchema = "pourplan.samples/1";
// One row per step; NaN (no dynamic head) is written as null.
const std::vector<std::string> kColumns = {"pour",  "time", "dt",       "theta",      "vol", "vol_before",
                                           "v_out", "left", "dh_table", "dh_dynamic", "area"};
constexpr std::size_t kDynamicHeadColumn = 9;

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
  j["draw"] = set.draw;
  auto pours = [](const std::vector<PourResult>& list) {
    Json out = Json::array();
    for (const auto& p : list) {
      Json q;
      q["index"] = p.spec.index;
      q["kind"] = ToString(p.spec.kind);
      q["peak_theta"] = p.spec.peak_theta;
      q["tilt_seconds"] = p.spec.tilt_seconds;
      q["hold_seconds"] = p.spec.hold_seconds;
      q["fill_fraction"] = p.spec.fill_fraction;
      q["pivot"] = fluid::ToString(p.spec.pivot);
      q["knot_times"] = p.spec.knot_times;
      q["knot_thetas"] = p.spec.knot_thetas;
      if (p.spec.jitter_seed != 1) q["jitter_seed"] = p.spec.jitter_seed;
      q["seeded_volume_m3"] = p.seeded_volume;
      q["particles"] = p.particles;
      q["steps"] = p.steps;
      q["wall_seconds"] = p.wall_seconds;
      Json rows = Json::array();
      for (const auto& s : p.samples) {
        rows.push_back(Json::array({s.pour, s.time, s.dt, s.theta, s.vol, s.vol_before, Number(s.v_out),
                                    s.left, s.dh_table, Number(s.dh_dynamic), s.area}));
      }
      q["samples"] = std::move(rows);
      out.push_back(std::move(q));
    }
    return out;
  };
  j["pours"] = pours(set.pours);
  j["stop_test_pours"] = pours(set.stop_test);
  WriteFileAtomically(path, j.dump() + "\n");
}

std::pair<int, int> ParseShard(const std::string& text, const std::string& what) {
  // Digits only, each part at most 6 of them: no overflow before the bound is checked.
  const std::size_t slash = text.find('/');
  auto part = [&](const std::string& digits) {
    if (digits.empty() || digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos)
      return -1;
    return std::stoi(digits);
  };
  const int i = slash == std::string::npos ? -1 : part(text.substr(0, slash));
  const int n = slash == std::string::npos ? -1 : part(text.substr(slash + 1));
  if (i < 1 || n < 1 || i > n || n > kMaxRuns) {
    throw InputError(what + ": expected i/n with 1 <= i <= n <= " + std::to_string(kMaxRuns) +
                     " (e.g. 3/8), found '" + text + "'");
  }
  return {i, n};
}

SampleSet LoadSampleSet(const std::filesystem::path& path) {
  const std::string where = path.string();
  Json j;
  try {
    j = Json::parse(ReadFile(path));
  } catch (const Json::exception& e) {
    // parse_error, and out_of_range for a number beyond a double (1e400).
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
  // What identify itself would accept, so a merge never fits nonsense into a model.
  auto bad = [&](const std::string& field, const std::string& expected, double found) {
    throw InputError(where + ": " + field + ": expected " + expected + ", found " + FormatNumber(found));
  };
  auto whole = [](double v, double lo, double hi) { return v >= lo && v <= hi && v == std::floor(v); };
  if (!(s.liquid.density > 0 && s.liquid.density <= fluid::kMaxLiquidDensity))
    bad("liquid.density", "a density in (0, " + FormatNumber(fluid::kMaxLiquidDensity) + "] kg/m^3",
        s.liquid.density);
  if (!(s.liquid.viscosity >= 0 && s.liquid.viscosity <= fluid::kMaxLiquidViscosity))
    bad("liquid.viscosity",
        "a dynamic viscosity in [0, " + FormatNumber(fluid::kMaxLiquidViscosity) + "] Pa s",
        s.liquid.viscosity);
  s.dx = number(j, "dx_m", "");
  if (!(s.dx > 0) || !std::isfinite(s.dx)) bad("dx_m", "a cell size > 0 m", s.dx);
  const double seed = number(j, "seed", ""), runs = number(j, "runs", "");
  if (!whole(seed, 0, 4294967295.0)) bad("seed", "a whole number in [0, 4294967295]", seed);
  if (!whole(runs, 1, kMaxRuns))
    bad("runs", "a whole number of pours in [1, " + std::to_string(kMaxRuns) + "]", runs);
  s.seed = static_cast<unsigned>(seed);
  s.runs = static_cast<int>(runs);
  s.shard = text(j, "shard", "");
  if (!s.shard.empty()) {
    const int n = ParseShard(s.shard, where + ": shard").second;
    if (n > s.runs) bad("shard", "at most as many shards as runs (" + std::to_string(s.runs) + ")", n);
  }
  s.wall_seconds = number(j, "wall_seconds", "");
  s.command = text(j, "command", "");
  const double draw = j.contains("draw") ? number(j, "draw", "") : 1.0;
  if (!whole(draw, 1, kPourDrawVersion))
    bad("draw", "a pour draw 1 to " + std::to_string(kPourDrawVersion), draw);
  s.draw = static_cast<int>(draw);
  // One list of pours: the training pours ("pours", indices within the run) or the stop test
  // ("stop_test_pours", indices within it; absent in files made before it).
  auto read_pours = [&](const char* list, int count, std::vector<PourResult>* into) {
    if (!j.contains(list) && std::string(list) == "stop_test_pours") return;
    const Json& pours = need(j, list, "");
    if (!pours.is_array()) throw InputError(where + ": " + list + ": expected a list");
    for (std::size_t i = 0; i < pours.size(); ++i) {
      const std::string at = std::string(list) + "[" + std::to_string(i) + "].";
      const Json& q = pours[i];
      PourResult p;
      const double index = number(q, "index", at);
      if (!whole(index, 0, count - 1))
        bad(at + "index",
            std::string(std::string(list) == "pours" ? "a pour of the run" : "a pour of the stop test") +
                ", 0 to " + std::to_string(count - 1),
            index);
      p.spec.index = static_cast<int>(index);
      const std::string kind = q.contains("kind") ? text(q, "kind", at) : "tilt";
      if (kind != "tilt" && kind != "stop")
        throw InputError(where + ": " + at + "kind: expected tilt or stop, found '" + kind + "'");
      p.spec.kind = kind == "stop" ? PourKind::kStop : PourKind::kTilt;
      // Files before stop pours call the largest tilt final_theta.
      const char* peak_key =
          q.contains("peak_theta") || !q.contains("final_theta") ? "peak_theta" : "final_theta";
      p.spec.peak_theta = number(q, peak_key, at);
      p.spec.tilt_seconds = number(q, "tilt_seconds", at);
      p.spec.hold_seconds = number(q, "hold_seconds", at);
      p.spec.fill_fraction = number(q, "fill_fraction", at);
      if (!(p.spec.peak_theta > 0 && p.spec.peak_theta <= kPi))
        bad(at + peak_key, "a tilt in (0, pi] rad", p.spec.peak_theta);
      if (!(p.spec.tilt_seconds > 0 && p.spec.tilt_seconds <= 600))
        bad(at + "tilt_seconds", "a duration in (0, 600] s", p.spec.tilt_seconds);
      if (!(p.spec.hold_seconds >= 0 && p.spec.hold_seconds <= 600))
        bad(at + "hold_seconds", "a duration in [0, 600] s", p.spec.hold_seconds);
      if (!(p.spec.fill_fraction > 0 && p.spec.fill_fraction <= 1))
        bad(at + "fill_fraction", "a share of the container in (0, 1]", p.spec.fill_fraction);
      const std::string pivot = text(q, "pivot", at);
      if (!fluid::ParseTiltPivot(pivot, &p.spec.pivot))
        throw InputError(where + ": " + at + "pivot: expected lip or center, found '" + pivot + "'");
      const Eigen::Vector3d turn = fluid::TiltPivotPoint(built, p.spec.pivot);
      auto numbers = [&](const char* key) {
        const Json& v = need(q, key, at);
        std::vector<double> out;
        if (v.is_array())
          for (const Json& x : v)
            if (x.is_number() && std::isfinite(x.get<double>())) out.push_back(x.get<double>());
        if (!v.is_array() || out.size() != v.size() || out.size() < 2) {
          throw InputError(where + ": " + at + key +
                           ": expected a list of at least 2 finite numbers, found " + v.dump().substr(0, 80));
        }
        return out;
      };
      p.spec.knot_times = numbers("knot_times");
      p.spec.knot_thetas = numbers("knot_thetas");
      if (p.spec.knot_thetas.size() != p.spec.knot_times.size()) {
        throw InputError(where + ": " + at + "knot_thetas: expected " +
                         std::to_string(p.spec.knot_times.size()) + " values, one per knot time, found " +
                         std::to_string(p.spec.knot_thetas.size()));
      }
      for (std::size_t k = 1; k < p.spec.knot_times.size(); ++k)
        if (!(p.spec.knot_times[k] > p.spec.knot_times[k - 1]))
          bad(at + "knot_times[" + std::to_string(k) + "]", "a time after the one before",
              p.spec.knot_times[k]);
      for (std::size_t k = 0; k < p.spec.knot_thetas.size(); ++k)
        if (!(p.spec.knot_thetas[k] >= -1e-9 && p.spec.knot_thetas[k] <= kPi + 1e-9))
          bad(at + "knot_thetas[" + std::to_string(k) + "]", "a tilt in [0, pi] rad", p.spec.knot_thetas[k]);
      if (q.contains("jitter_seed")) {  // absent: 1
        const double jitter = number(q, "jitter_seed", at);
        if (!whole(jitter, 1, 4294967295.0))
          bad(at + "jitter_seed", "a whole number in [1, 4294967295]", jitter);
        p.spec.jitter_seed = static_cast<unsigned>(jitter);
      }
      p.seeded_volume = number(q, "seeded_volume_m3", at);
      const double particles = number(q, "particles", at), steps = number(q, "steps", at);
      if (!whole(particles, 0, 1e9)) bad(at + "particles", "a whole number in [0, 1e9]", particles);
      if (!whole(steps, 0, 1e9)) bad(at + "steps", "a whole number in [0, 1e9]", steps);
      p.particles = static_cast<int>(particles);
      p.steps = static_cast<int>(steps);
      p.wall_seconds = number(q, "wall_seconds", at);
      const Json& rows = need(q, "samples", at);
      if (!rows.is_array()) throw InputError(where + ": " + at + "samples: expected a list of rows");
      for (std::size_t r = 0; r < rows.size(); ++r) {
        const Json& row = rows[r];
        if (!row.is_array() || row.size() != kColumns.size()) {
          throw InputError(where + ": " + at + "samples[" + std::to_string(r) + "]: expected " +
                           std::to_string(kColumns.size()) + " values (columns), found " + row.dump());
        }
        auto cell = [&](std::size_t c) {
          return where + ": " + at + "samples[" + std::to_string(r) + "][" + std::to_string(c) + "] (" +
                 kColumns[c] + ")";
        };
        auto col = [&](std::size_t c) {
          // Only the dynamic head may be missing (null: no free surface was fitted at the lip).
          if (row[c].is_null() && c == kDynamicHeadColumn) return std::numeric_limits<double>::quiet_NaN();
          if (!row[c].is_number() || !std::isfinite(row[c].get<double>())) {
            throw InputError(cell(c) + ": expected a finite number" +
                             (c == kDynamicHeadColumn ? std::string(" or null") : std::string()) +
                             ", found " + row[c].dump());
          }
          const double v = row[c].get<double>();
          const bool whole_number = c == 0 || c == 7;  // pour, left: whole numbers >= 0
          if ((whole_number && (v < 0 || v != std::floor(v) || v > 1e9)) || (c == 2 && !(v > 0)) ||
              ((c == 4 || c == 5 || c == 10) && v < 0)) {
            throw InputError(cell(c) + ": expected " +
                             (whole_number ? std::string("a whole number >= 0")
                              : c == 2     ? "a time step > 0 s"
                                           : "a value >= 0") +
                             ", found " + row[c].dump());
          }
          return v;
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
      into->push_back(std::move(p));
    }
  };
  read_pours("pours", s.runs, &s.pours);
  read_pours("stop_test_pours", kStopTestPours, &s.stop_test);
  return s;
}

SampleSet MergeSampleSets(const std::vector<SampleSet>& shards, const std::vector<std::string>& names) {
  if (shards.empty()) throw InputError("identify merge: expected at least one sample file");
  SampleSet merged = shards.front();
  merged.pours.clear();
  merged.stop_test.clear();
  merged.shard.clear();
  merged.wall_seconds = 0.0;
  std::set<int> seen, seen_test;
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
    differ("draw", std::to_string(s.draw), std::to_string(merged.draw));
    for (const auto& p : s.pours) {
      if (!seen.insert(p.spec.index).second) {
        throw InputError(name + ": pour " + std::to_string(p.spec.index) + " is also in another sample file");
      }
      merged.pours.push_back(p);
    }
    for (const auto& p : s.stop_test) {
      if (!seen_test.insert(p.spec.index).second) {
        throw InputError(name + ": stop-test pour " + std::to_string(p.spec.index) +
                         " is also in another sample file");
      }
      merged.stop_test.push_back(p);
    }
    merged.wall_seconds += s.wall_seconds;
  }
  auto by_index = [](const PourResult& a, const PourResult& b) { return a.spec.index < b.spec.index; };
  std::sort(merged.pours.begin(), merged.pours.end(), by_index);
  std::sort(merged.stop_test.begin(), merged.stop_test.end(), by_index);
  return merged;
}

}  // namespace pourplan::identify
