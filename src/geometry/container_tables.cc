#include "pourplan/geometry/container_tables.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "circular_segment.h"
#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/format.h"
#include "pourplan/common/hash.h"
#include "pourplan/common/math.h"
#include "watershed.h"

namespace pourplan::geometry {
namespace {

constexpr const char* kFormat = "pourplan-tables";
constexpr int kFormatVersion = 1;

int ThetaSamples(double step_deg) {
  return static_cast<int>(std::lround(180.0 / step_deg)) + 1;
}

}  // namespace

void TableOptions::Validate() const {
  if (!(theta_step_deg >= 0.1 && theta_step_deg <= 1.0)) {
    throw InputError("table options: theta_step_deg: expected a step in [0.1, 1] degrees, found " +
                     FormatNumber(theta_step_deg));
  }
  const double n = 180.0 / theta_step_deg;
  if (std::abs(n - std::round(n)) > 1e-9 * n) {
    throw InputError("table options: theta_step_deg: expected a step that divides 180, found " +
                     std::to_string(theta_step_deg));
  }
  if (volume_samples < 3 || volume_samples > 1001) {
    throw InputError("table options: volume_samples: expected 3 to 1001, found " +
                     std::to_string(volume_samples));
  }
  if (slice_cells < 16 || slice_cells > 2048) {
    throw InputError("table options: slice_cells: expected 16 to 2048, found " + std::to_string(slice_cells));
  }
  if (flood_levels < 64 || flood_levels > 65536) {
    throw InputError("table options: flood_levels: expected 64 to 65536, found " +
                     std::to_string(flood_levels));
  }
}

std::string TableBuildSummary::BriefReport() const {
  std::ostringstream ss;
  ss << "tables " << theta_samples << " tilts x " << volume_samples << " volumes, slice " << slice_nx << "x"
     << slice_nz << " cells, built in " << wall_seconds << " s";
  return ss.str();
}

std::string ContainerTables::HashFor(const Container& container, const TableOptions& options) {
  std::string canon = "pourplan-tables-v1;" + container.content_hash() + ";";
  AppendCanonical(canon, options.theta_step_deg);
  AppendCanonical(canon, options.volume_samples);
  AppendCanonical(canon, options.slice_cells);
  AppendCanonical(canon, options.flood_levels);
  return ToHex(Fnv1a64(canon));
}

ContainerTables ContainerTables::Build(const Container& container, const TableOptions& options,
                                       TableBuildSummary* summary) {
  options.Validate();
  const auto start = std::chrono::steady_clock::now();
  ContainerTables t;
  t.container_name_ = container.name();
  t.container_hash_ = container.content_hash();
  t.tables_hash_ = HashFor(container, options);
  t.options_ = options;
  t.height_ = container.height();
  t.lip_radius_ = container.lip_radius();
  t.bounding_volume_ = container.bounding_volume();
  t.n_theta_ = ThetaSamples(options.theta_step_deg);
  t.n_vol_ = options.volume_samples;
  t.theta_step_ = kPi / (t.n_theta_ - 1);
  t.volume_step_ = t.bounding_volume_ / (t.n_vol_ - 1);
  const std::size_t total = static_cast<std::size_t>(t.n_theta_) * t.n_vol_;
  t.capacity_.assign(t.n_theta_, 0.0);
  t.spill_.assign(t.n_theta_, 0.0);
  for (auto* v : {&t.level_, &t.dh_, &t.area_, &t.cx_, &t.cz_}) v->assign(total, 0.0);

  const SliceGrid grid = BuildSliceGrid(container, options.slice_cells);
  const double radius = t.lip_radius_, height = t.height_;
  tbb::parallel_for(0, t.n_theta_, [&](int i) {
    const double theta = i * t.theta_step_;
    const double st = std::sin(theta), ct = std::cos(theta);
    const LevelCurve curve = FloodAtTilt(grid, theta, options.flood_levels);
    t.capacity_[i] = std::min(curve.capacity, t.bounding_volume_);
    t.spill_[i] = curve.spill_level;
    for (int j = 0; j < t.n_vol_; ++j) {
      const double vol = j * t.volume_step_;
      const double level = curve.LevelForVolume(vol);
      const std::size_t k = t.Flat(i, j);
      t.level_[k] = level;
      // Where on the opening disk (coordinate u along its diameter towards the lowest rim
      // point) the free surface cuts it.
      double u_centroid = radius;
      if (vol > t.capacity_[i] + 1e-12 * t.bounding_volume_) {
        double u0;
        if (st > 1e-9) {
          u0 = (height * ct - level) / st;
        } else {
          u0 = level >= height * ct ? -2.0 * radius : 2.0 * radius;
        }
        const double area = SegmentArea(radius, u0);
        t.area_[k] = area;
        if (area > 0.0) u_centroid = u0 <= -radius ? 0.0 : SegmentMoment(radius, u0) / area;
        t.dh_[k] = std::max(0.0, level - curve.lip_level);
      }
      t.cx_[k] = u_centroid * ct + height * st;
      t.cz_[k] = -u_centroid * st + height * ct;
    }
  });
  if (summary != nullptr) {
    summary->wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    summary->theta_samples = t.n_theta_;
    summary->volume_samples = t.n_vol_;
    summary->slice_nx = grid.nx;
    summary->slice_nz = grid.nz;
  }
  return t;
}

TableSample ContainerTables::Lookup(double theta, double vol) const {
  if (std::isnan(theta) || std::isnan(vol)) {
    throw InputError("table lookup: expected numbers for theta and vol, found NaN");
  }
  const bool theta_in = theta >= 0.0 && theta <= kPi;
  const bool vol_in = vol >= 0.0 && vol <= bounding_volume_;
  const double tt = std::clamp(theta, 0.0, kPi) / theta_step_;
  const double uu = std::clamp(vol, 0.0, bounding_volume_) / volume_step_;
  const int i = std::min(static_cast<int>(tt), n_theta_ - 2);
  const int j = std::min(static_cast<int>(uu), n_vol_ - 2);
  const double ft = tt - i, fu = uu - j;
  const std::size_t k00 = Flat(i, j), k01 = k00 + 1, k10 = Flat(i + 1, j), k11 = k10 + 1;
  const double dt_scale = theta_in ? 1.0 / theta_step_ : 0.0;
  const double dv_scale = vol_in ? 1.0 / volume_step_ : 0.0;
  auto interp = [&](const std::vector<double>& f, double* value, double* d_theta, double* d_vol) {
    const double a = f[k00], b = f[k10], c = f[k01], d = f[k11];
    *value = (1 - ft) * ((1 - fu) * a + fu * c) + ft * ((1 - fu) * b + fu * d);
    *d_theta = ((1 - fu) * (b - a) + fu * (d - c)) * dt_scale;
    *d_vol = ((1 - ft) * (c - a) + ft * (d - b)) * dv_scale;
  };
  TableSample s;
  interp(level_, &s.level_m, &s.d_level_d_theta, &s.d_level_d_vol);
  interp(dh_, &s.dh_m, &s.d_dh_d_theta, &s.d_dh_d_vol);
  interp(area_, &s.area_m2, &s.d_area_d_theta, &s.d_area_d_vol);
  interp(cx_, &s.centroid_m.x(), &s.d_centroid_d_theta.x(), &s.d_centroid_d_vol.x());
  interp(cz_, &s.centroid_m.y(), &s.d_centroid_d_theta.y(), &s.d_centroid_d_vol.y());
  return s;
}

double ContainerTables::Capacity(double theta, double* d_capacity_d_theta) const {
  const double tt = std::clamp(theta, 0.0, kPi) / theta_step_;
  const int i = std::min(static_cast<int>(tt), n_theta_ - 2);
  const double f = tt - i;
  if (d_capacity_d_theta != nullptr) {
    *d_capacity_d_theta =
        theta >= 0.0 && theta <= kPi ? (capacity_[i + 1] - capacity_[i]) / theta_step_ : 0.0;
  }
  return (1 - f) * capacity_[i] + f * capacity_[i + 1];
}

double ContainerTables::LipLevel(double theta) const {
  return height_ * std::cos(theta) - lip_radius_ * std::sin(theta);
}

void ContainerTables::Save(const std::filesystem::path& path) const {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kFormatVersion;
  j["container"] = {{"name", container_name_},
                    {"content_hash", container_hash_},
                    {"height_m", height_},
                    {"lip_radius_m", lip_radius_},
                    {"bounding_volume_m3", bounding_volume_}};
  j["options"] = {{"theta_step_deg", options_.theta_step_deg},
                  {"volume_samples", options_.volume_samples},
                  {"slice_cells", options_.slice_cells},
                  {"flood_levels", options_.flood_levels}};
  j["tables_hash"] = tables_hash_;
  j["theta_samples"] = n_theta_;
  j["volume_samples"] = n_vol_;
  j["capacity_m3"] = capacity_;
  j["spill_level_m"] = spill_;
  j["level_m"] = level_;
  j["dh_m"] = dh_;
  j["area_m2"] = area_;
  j["centroid_x_m"] = cx_;
  j["centroid_z_m"] = cz_;
  WriteFileAtomically(path, j.dump() + "\n");
}

std::optional<ContainerTables> ContainerTables::Load(const std::filesystem::path& path,
                                                     const Container& container,
                                                     const TableOptions& options) {
  options.Validate();
  const std::string text = ReadFile(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path.string() + ": malformed JSON at byte " + std::to_string(e.byte) +
                     ": expected a table file written by 'pourplan tables build'");
  } catch (const nlohmann::json::exception& e) {  // a number beyond a double (1e400)
    throw InputError(path.string() + ": expected a table file written by 'pourplan tables build' (" +
                     e.what() + ")");
  }
  auto field = [&](const char* key) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(key)) {
      throw InputError(path.string() + ": field '" + key + "': expected it, found nothing");
    }
    return j.at(key);
  };
  if (field("format") != kFormat) {
    throw InputError(path.string() + ": field 'format': expected \"" + kFormat + "\", found " +
                     field("format").dump());
  }
  if (field("version") != kFormatVersion) {
    throw InputError(path.string() + ": field 'version': expected " + std::to_string(kFormatVersion) +
                     ", found " + field("version").dump());
  }
  if (field("tables_hash") != HashFor(container, options)) return std::nullopt;

  ContainerTables t;
  try {
    t.container_name_ = container.name();
    t.container_hash_ = container.content_hash();
    t.tables_hash_ = field("tables_hash").get<std::string>();
    t.options_ = options;
    t.height_ = container.height();
    t.lip_radius_ = container.lip_radius();
    t.bounding_volume_ = container.bounding_volume();
    t.n_theta_ = field("theta_samples").get<int>();
    t.n_vol_ = field("volume_samples").get<int>();
    t.capacity_ = field("capacity_m3").get<std::vector<double>>();
    t.spill_ = field("spill_level_m").get<std::vector<double>>();
    t.level_ = field("level_m").get<std::vector<double>>();
    t.dh_ = field("dh_m").get<std::vector<double>>();
    t.area_ = field("area_m2").get<std::vector<double>>();
    t.cx_ = field("centroid_x_m").get<std::vector<double>>();
    t.cz_ = field("centroid_z_m").get<std::vector<double>>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string() + ": wrong field type: " + e.what());
  }
  if (t.n_theta_ != ThetaSamples(options.theta_step_deg) || t.n_vol_ != options.volume_samples) {
    throw InputError(path.string() + ": field 'theta_samples'/'volume_samples': expected " +
                     std::to_string(ThetaSamples(options.theta_step_deg)) + "/" +
                     std::to_string(options.volume_samples) + ", found " + std::to_string(t.n_theta_) + "/" +
                     std::to_string(t.n_vol_));
  }
  const std::size_t total = static_cast<std::size_t>(t.n_theta_) * t.n_vol_;
  auto check = [&](const char* key, const std::vector<double>& v, std::size_t n) {
    if (v.size() != n) {
      throw InputError(path.string() + ": field '" + key + "': expected " + std::to_string(n) +
                       " values, found " + std::to_string(v.size()));
    }
  };
  check("capacity_m3", t.capacity_, t.n_theta_);
  check("spill_level_m", t.spill_, t.n_theta_);
  check("level_m", t.level_, total);
  check("dh_m", t.dh_, total);
  check("area_m2", t.area_, total);
  check("centroid_x_m", t.cx_, total);
  check("centroid_z_m", t.cz_, total);
  t.theta_step_ = kPi / (t.n_theta_ - 1);
  t.volume_step_ = t.bounding_volume_ / (t.n_vol_ - 1);
  return t;
}

}  // namespace pourplan::geometry
