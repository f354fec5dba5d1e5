#pragma once
// Textbook closed forms for a tilted right circular cylinder (radius R, height H), written
// out here independently of the library so the tests compare two derivations.

#include <algorithm>
#include <cmath>

#include "pourplan/common/math.h"

namespace pourplan::geometry::testing {

// Area of the disk part x >= x0 and its first moment about x = 0.
inline double DiskSegment(double r, double x0) {
  if (x0 >= r) return 0.0;
  if (x0 <= -r) return kPi * r * r;
  return r * r * std::acos(x0 / r) - x0 * std::sqrt(r * r - x0 * x0);
}
inline double DiskMoment(double r, double x0) {
  if (x0 >= r || x0 <= -r) return 0.0;
  return 2.0 / 3.0 * std::pow(r * r - x0 * x0, 1.5);
}

// Held volume of a cylinder tilted by theta < 90 deg when the surface passes through the lip.
inline double CylinderCapacity(double r, double h, double theta) {
  if (theta >= kPi / 2) return 0.0;
  const double tn = std::tan(theta);
  if (tn <= h / (2 * r)) return kPi * r * r * (h - r * tn);  // surface clear of the bottom
  const double x0 = r - h / tn;                              // surface meets the bottom
  return (h - r * tn) * DiskSegment(r, x0) + tn * DiskMoment(r, x0);
}

// Volume of the closed cylinder below the plane z = za + x tan(theta) (local frame), when the
// plane stays above the bottom disk (za - r tan(theta) >= 0) and may cut the top.
inline double CylinderVolumeBelowPlane(double r, double h, double theta, double za) {
  const double tn = std::tan(theta);
  const double u1 = (h - za) / tn;  // the plane rises above the top for x > u1
  return kPi * r * r * za - ((za - h) * DiskSegment(r, u1) + tn * DiskMoment(r, u1));
}

// Axis height za of the surface holding `vol` (bisection on the closed form).
inline double CylinderSurfaceAxisHeight(double r, double h, double theta, double vol) {
  double lo = r * std::tan(theta), hi = h + r * std::tan(theta);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (CylinderVolumeBelowPlane(r, h, theta, mid) < vol ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace pourplan::geometry::testing
