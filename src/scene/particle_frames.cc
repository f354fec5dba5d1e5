#include "pourplan/scene/particle_frames.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/format.h"

namespace pourplan::scene {
namespace {

using Json = nlohmann::ordered_json;

std::size_t FrameBytes(int particles) {
  const std::size_t raw = 7 * static_cast<std::size_t>(particles);  // 3 uint16 + 1 class byte
  return (raw + 3) / 4 * 4;
}

void PutU32(std::string& out, std::uint32_t v) {
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xff));
}

std::uint32_t GetU32(std::string_view s, std::size_t at) {
  std::uint32_t v = 0;
  for (int b = 0; b < 4; ++b)
    v |= static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + b])) << (8 * b);
  return v;
}

}  // namespace

const char* ToString(ParticleClass c) {
  switch (c) {
    case ParticleClass::kSource: return "source";
    case ParticleClass::kTarget: return "target";
    case ParticleClass::kSpilled: return "spilled";
    case ParticleClass::kAirborne: return "airborne";
  }
  return "?";
}

void ParticleFrames::AddFrame(double t, const std::vector<Eigen::Vector3d>& positions,
                              const std::vector<ParticleClass>& cls) {
  POURPLAN_DEMAND(static_cast<int>(positions.size()) == particle_count &&
                  static_cast<int>(cls.size()) == particle_count);
  POURPLAN_DEMAND(times_s.empty() || t > times_s.back());
  times_s.push_back(t);
  const Eigen::Vector3d lo = box.min(), extent = (box.max() - box.min()).cwiseMax(1e-12);
  for (const Eigen::Vector3d& p : positions)
    for (int a = 0; a < 3; ++a) {
      const double f = std::clamp((p[a] - lo[a]) / extent[a], 0.0, 1.0);
      quantized.push_back(static_cast<std::uint16_t>(std::lround(f * kQuantizationSteps)));
    }
  for (ParticleClass c : cls) classes.push_back(static_cast<std::uint8_t>(c));
}

Eigen::Vector3d ParticleFrames::Position(int frame, int k) const {
  const std::size_t at = 3 * (static_cast<std::size_t>(frame) * static_cast<std::size_t>(particle_count) +
                              static_cast<std::size_t>(k));
  Eigen::Vector3d p;
  for (int a = 0; a < 3; ++a)
    p[a] = box.min()[a] + quantized[at + static_cast<std::size_t>(a)] /
                              static_cast<double>(kQuantizationSteps) * (box.max()[a] - box.min()[a]);
  return p;
}

std::string EncodeParticleFrames(const ParticleFrames& f) {
  Json h;
  h["format"] = kParticleFramesFormat;
  h["frame_count"] = f.frame_count();
  h["particle_count"] = f.particle_count;
  h["particles_total"] = f.particles_total;
  h["stride"] = f.stride;
  h["dx_m"] = f.dx_m;
  h["box_min_m"] = {f.box.min().x(), f.box.min().y(), f.box.min().z()};
  h["box_max_m"] = {f.box.max().x(), f.box.max().y(), f.box.max().z()};
  h["quantization_steps"] = kQuantizationSteps;
  Json names = Json::array();
  for (int c = 0; c < kParticleClassCount; ++c) names.push_back(ToString(static_cast<ParticleClass>(c)));
  h["classes"] = names;
  h["times_s"] = f.times_s;
  std::string header = h.dump();
  while ((kParticleFramesMagic.size() + 4 + header.size()) % 4 != 0) header.push_back(' ');

  std::string out(kParticleFramesMagic);
  PutU32(out, static_cast<std::uint32_t>(header.size()));
  out += header;
  const std::size_t per_frame = FrameBytes(f.particle_count);
  const std::size_t p = static_cast<std::size_t>(f.particle_count);
  out.reserve(out.size() + per_frame * f.times_s.size());
  for (std::size_t fr = 0; fr < f.times_s.size(); ++fr) {
    const std::size_t start = out.size();
    for (std::size_t i = 0; i < 3 * p; ++i) {
      const std::uint16_t q = f.quantized[3 * p * fr + i];
      out.push_back(static_cast<char>(q & 0xff));
      out.push_back(static_cast<char>(q >> 8));
    }
    for (std::size_t i = 0; i < p; ++i) out.push_back(static_cast<char>(f.classes[p * fr + i]));
    out.resize(start + per_frame, '\0');
  }
  return out;
}

ParticleFrames DecodeParticleFrames(std::string_view bytes, const std::string& where) {
  auto fail = [&](const std::string& what) -> void { throw InputError(where + ": " + what); };
  const std::size_t magic = kParticleFramesMagic.size();
  if (bytes.size() < magic + 4 || bytes.substr(0, magic) != kParticleFramesMagic)
    fail(std::string("expected a particle frames file (") + kParticleFramesFormat + ", starting with '" +
         std::string(kParticleFramesMagic) + "')");
  const std::size_t header_size = GetU32(bytes, magic);
  if (header_size > bytes.size() - magic - 4)
    fail("header: expected " + std::to_string(header_size) + " bytes, found " +
         std::to_string(bytes.size() - magic - 4) + " (the file is cut short)");
  const Json h = Json::parse(bytes.substr(magic + 4, header_size), nullptr, false);
  if (!h.is_object() || !h.contains("format") || h["format"] != kParticleFramesFormat)
    fail(std::string("header: expected \"format\": \"") + kParticleFramesFormat + "\"");
  auto integer = [&](const char* key, long long lo, long long hi) {
    if (!h.contains(key) || !h[key].is_number_integer() || h[key].get<long long>() < lo ||
        h[key].get<long long>() > hi)
      fail(std::string("header: ") + key + ": expected an integer in [" + std::to_string(lo) + ", " +
           std::to_string(hi) + "]");
    return static_cast<int>(h[key].get<long long>());
  };
  auto vec3 = [&](const char* key) {
    Eigen::Vector3d v;
    if (!h.contains(key) || !h[key].is_array() || h[key].size() != 3)
      fail(std::string("header: ") + key + ": expected [x, y, z]");
    for (int a = 0; a < 3; ++a) {
      const Json& x = h[key][static_cast<std::size_t>(a)];
      if (!x.is_number() || !std::isfinite(x.get<double>()))
        fail(std::string("header: ") + key + ": expected finite numbers");
      v[a] = x.get<double>();
    }
    return v;
  };
  ParticleFrames f;
  const int frames = integer("frame_count", 0, 1000000);
  f.particle_count = integer("particle_count", 0, 10000000);
  f.particles_total = integer("particles_total", f.particle_count, 1000000000);
  f.stride = integer("stride", 1, 1000000000);
  if (integer("quantization_steps", 1, 1 << 30) != kQuantizationSteps)
    fail("header: quantization_steps: expected " + std::to_string(kQuantizationSteps));
  if (h.contains("dx_m") && h["dx_m"].is_number()) f.dx_m = h["dx_m"].get<double>();
  f.box = Eigen::AlignedBox3d(vec3("box_min_m"), vec3("box_max_m"));
  if (!(f.box.max().array() >= f.box.min().array()).all()) fail("header: box_max_m: expected >= box_min_m");
  if (!h.contains("times_s") || !h["times_s"].is_array() || static_cast<int>(h["times_s"].size()) != frames)
    fail("header: times_s: expected one time per frame (" + std::to_string(frames) + ")");
  for (const Json& t : h["times_s"]) {
    if (!t.is_number() || !std::isfinite(t.get<double>()) ||
        (!f.times_s.empty() && t.get<double>() <= f.times_s.back()))
      fail("header: times_s: expected finite, increasing times");
    f.times_s.push_back(t.get<double>());
  }
  const std::size_t per_frame = FrameBytes(f.particle_count);
  const std::size_t body = bytes.size() - magic - 4 - header_size;
  if (body != per_frame * static_cast<std::size_t>(frames))
    fail("expected " + std::to_string(frames) + " frames of " + std::to_string(per_frame) + " bytes, found " +
         std::to_string(body) + " bytes after the header");
  const std::size_t p = static_cast<std::size_t>(f.particle_count);
  f.quantized.resize(3 * p * static_cast<std::size_t>(frames));
  f.classes.resize(p * static_cast<std::size_t>(frames));
  std::size_t at = magic + 4 + header_size;
  for (std::size_t fr = 0; fr < static_cast<std::size_t>(frames); ++fr, at += per_frame) {
    for (std::size_t i = 0; i < 3 * p; ++i)
      f.quantized[3 * p * fr + i] =
          static_cast<std::uint16_t>(static_cast<unsigned char>(bytes[at + 2 * i]) |
                                     static_cast<unsigned char>(bytes[at + 2 * i + 1]) << 8);
    for (std::size_t i = 0; i < p; ++i) {
      const auto c = static_cast<unsigned char>(bytes[at + 6 * p + i]);
      if (c >= kParticleClassCount)
        fail("frame " + std::to_string(fr) + ": particle " + std::to_string(i) + ": expected a class below " +
             std::to_string(kParticleClassCount) + ", found " + std::to_string(c));
      f.classes[p * fr + i] = c;
    }
  }
  return f;
}

void WriteParticleFrames(const std::filesystem::path& path, const ParticleFrames& frames) {
  WriteFileAtomically(path, EncodeParticleFrames(frames));
}

ParticleFrames LoadParticleFrames(const std::filesystem::path& path) {
  return DecodeParticleFrames(ReadFile(path), path.string());
}

}  // namespace pourplan::scene
