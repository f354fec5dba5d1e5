#pragma once
/// \file
/// Tilt files: a container's tilt over time, as CSV (what `pourplan model check` simulates
/// and predicts; docs/identify.md):
///
///   # optional comment lines
///   t,theta_deg
///   0.0,0
///   0.8,95
///   ...
///
/// t [s] strictly increasing, at most 600 s from the first row; theta_deg in [0, 180], the
/// first row 0 (the cup is filled upright and at rest). At least two rows, at most kMaxTiltRows.

#include <filesystem>
#include <vector>

namespace pourplan::scene {

struct TiltSamples {
  std::vector<double> times;   ///< [s], from the file's first row on
  std::vector<double> thetas;  ///< [rad]
};

inline constexpr int kMaxTiltRows = 200000;

/// Reads a tilt file. Throws InputError "FILE:LINE: COLUMN: expected ..., found ...".
TiltSamples LoadTiltFile(const std::filesystem::path& path);

}  // namespace pourplan::scene
