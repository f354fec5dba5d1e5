#pragma once
// Containers used across the geometry tests (kept in code so the tests do not depend on files).

#include "pourplan/geometry/container.h"

namespace pourplan::geometry::testing {

inline constexpr double kCylR = 0.04;
inline constexpr double kCylH = 0.12;

inline Container Cylinder() {
  return Container(ContainerSpec{"cylinder", {{kCylR, 0.0}, {kCylR, kCylH}}, 0.003, 0.004});
}

// Body r 0.04 up to z 0.10, shoulder narrowing to a neck of r 0.012 at z 0.13, lip at 0.17.
inline Container Bottle() {
  return Container(
      ContainerSpec{"bottle", {{0.04, 0.0}, {0.04, 0.10}, {0.012, 0.13}, {0.012, 0.17}}, 0.003, 0.004});
}

}  // namespace pourplan::geometry::testing
