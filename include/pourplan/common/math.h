#pragma once
/// \file
/// Small numeric helpers shared by all modules.

#include <numbers>

namespace pourplan {

inline constexpr double kPi = std::numbers::pi;
/// Standard gravity [m/s^2]; world gravity is (0, 0, -kGravity) (DESIGN.md).
inline constexpr double kGravity = 9.81;

constexpr double DegToRad(double deg) {
  return deg * kPi / 180.0;
}
constexpr double RadToDeg(double rad) {
  return rad * 180.0 / kPi;
}

}  // namespace pourplan
