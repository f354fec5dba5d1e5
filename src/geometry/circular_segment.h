#pragma once
// Area and centroid of the part of a disk of radius R on one side of a chord.

#include <algorithm>
#include <cmath>

#include "pourplan/common/math.h"

namespace pourplan::geometry {

/// Area [m^2] of {u >= u0} within a disk of radius R centred at u = 0.
inline double SegmentArea(double radius, double u0) {
  if (u0 >= radius) return 0.0;
  if (u0 <= -radius) return kPi * radius * radius;
  return radius * radius * std::acos(u0 / radius) - u0 * std::sqrt(radius * radius - u0 * u0);
}

/// First moment about u = 0 of {u >= u0} within the disk [m^3]: (2/3)(R^2 - u0^2)^(3/2).
inline double SegmentMoment(double radius, double u0) {
  if (u0 >= radius || u0 <= -radius) return 0.0;
  const double s = radius * radius - u0 * u0;
  return 2.0 / 3.0 * s * std::sqrt(s);
}

/// Integral of the chord length 2 sqrt(R^2 - u^2) from 0 to x, for any x (clamped at +-R).
inline double ChordIntegral(double radius, double x) {
  if (radius <= 0.0) return 0.0;
  const double c = std::clamp(x, -radius, radius);
  return c * std::sqrt(std::max(0.0, radius * radius - c * c)) + radius * radius * std::asin(c / radius);
}

}  // namespace pourplan::geometry
