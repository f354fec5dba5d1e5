#pragma once
/// \file
/// The motion of a tilt test: a container rotated about the world y axis through a pivot,
/// with a smoothstep theta(t) from 0 to a final tilt, and a simulation box that covers it.

#include <Eigen/Geometry>
#include <functional>
#include <string_view>

#include "pourplan/fluid/pose_trajectory.h"
#include "pourplan/geometry/container.h"

namespace pourplan::fluid {

enum class TiltPivot { kLip, kCenter };
/// "lip" or "center", as files and options spell it.
const char* ToString(TiltPivot pivot);
/// The inverse of ToString: "lip" or "center" into *pivot; false (and *pivot untouched) for
/// anything else.
bool ParseTiltPivot(std::string_view text, TiltPivot* pivot);

/// theta(t) [rad]: 0 at t = 0, `final_theta` from t = `seconds` on, zero rate at both ends.
double TiltAngleAt(double t, double final_theta, double seconds);

struct TiltMotion {
  PoseTrajectory trajectory;
  /// Covers the container over the motion, with 3 cells of margin, `stream_room` below it
  /// for the stream and (for a lip pivot) as much beyond the lip.
  Eigen::AlignedBox3d domain;
};

/// Room for the stream below the container's swept box [m] by default: enough to watch it
/// fall and land (10 cm).
inline constexpr double kDefaultStreamRoom = 0.10;

/// Samples the motion at 200 Hz. `dx` sets the domain's margin. Liquid that falls out of the
/// domain is counted as spilled: a smaller `stream_room` (identification, which measures the
/// liquid only where it leaves the cup) saves the steps a fast falling stream forces.
TiltMotion MakeTiltMotion(const geometry::Container& container, double final_theta, double seconds,
                          TiltPivot pivot, double dx, double stream_room = kDefaultStreamRoom);
/// The same for any tilt profile theta(t) [rad] over [0, seconds] (held after).
TiltMotion MakeTiltMotion(const geometry::Container& container,
                          const std::function<double(double)>& theta_of_t, double seconds, TiltPivot pivot,
                          double dx, double stream_room = kDefaultStreamRoom);
/// The pivot point of a tilt, in the container's frame.
Eigen::Vector3d TiltPivotPoint(const geometry::Container& container, TiltPivot pivot);

}  // namespace pourplan::fluid
