#pragma once
/// \file
/// Particle frames for the web viewer: a fixed subset of a simulation's particles at a few
/// frames per second, positions quantized to 16 bits per axis over a box and a class byte
/// (where the particle is), in one little-endian binary file. Format "pourplan.frames/1",
/// documented in docs/viewer.md; `pourplan validate --out` writes it, `pourplan view` packs
/// it for the browser, and the viewer reads only it.

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace pourplan::scene {

inline constexpr const char* kParticleFramesFormat = "pourplan.frames/1";
/// The file's first 8 bytes.
inline constexpr std::string_view kParticleFramesMagic = "PPFRAMES";
/// The file name `validate --out DIR` gives it.
inline constexpr const char* kParticleFramesFileName = "particles.frames";
/// Largest quantized coordinate: x = min + q / kQuantizationSteps * (max - min).
inline constexpr int kQuantizationSteps = 65535;

/// Where a particle is, as the validation report counts it.
enum class ParticleClass : std::uint8_t { kSource = 0, kTarget = 1, kSpilled = 2, kAirborne = 3 };
inline constexpr int kParticleClassCount = 4;
const char* ToString(ParticleClass c);

/// Frames of `particle_count` particles (simulation particles 0, stride, 2 stride, ...).
struct ParticleFrames {
  Eigen::AlignedBox3d box;               ///< quantization box [m] (the simulated domain)
  int particles_total = 0;               ///< particles in the simulation
  int stride = 1;                        ///< frame particle k is simulation particle k * stride
  int particle_count = 0;                ///< P, the same in every frame
  double dx_m = 0.0;                     ///< the simulation's cell size (for the drawn particle size)
  std::vector<double> times_s;           ///< one per frame, increasing [s]
  std::vector<std::uint16_t> quantized;  ///< frame-major, P x (x, y, z) per frame
  std::vector<std::uint8_t> classes;     ///< frame-major, P per frame (ParticleClass values)

  int frame_count() const { return static_cast<int>(times_s.size()); }
  /// Appends a frame; `positions` and `classes` hold P entries each (positions outside the box
  /// are clamped to it).
  void AddFrame(double t, const std::vector<Eigen::Vector3d>& positions,
                const std::vector<ParticleClass>& classes);
  /// Particle k's position in frame f [m] (dequantized).
  Eigen::Vector3d Position(int frame, int k) const;
};

/// The file's bytes.
std::string EncodeParticleFrames(const ParticleFrames& frames);
/// Reads bytes written by EncodeParticleFrames. Throws InputError "WHERE: ..." for another
/// format, a truncated or inconsistent file (sizes, times not increasing, an unknown class).
ParticleFrames DecodeParticleFrames(std::string_view bytes, const std::string& where);

/// Writes the file atomically (WriteFileAtomically) and reads it back with errors naming it.
void WriteParticleFrames(const std::filesystem::path& path, const ParticleFrames& frames);
ParticleFrames LoadParticleFrames(const std::filesystem::path& path);

}  // namespace pourplan::scene
