#pragma once
/// \file
/// Pose files: the source container's frame in the world over time, as CSV (what
/// `pourplan simulate scene --poses` replays and what the planner will write). Schema
/// pourplan.poses/1, documented in docs/scene.md:
///
///   # optional comment lines
///   t,x,y,z,qw,qx,qy,qz
///   0.0,0.40,0.00,0.30,1,0,0,0
///   ...
///
/// t [s] strictly increasing; x, y, z [m]; a unit quaternion (qw first; normalised when
/// within 1e-3 of unit length, refused otherwise). At least two rows.

#include <Eigen/Geometry>
#include <filesystem>
#include <vector>

#include "pourplan/fluid/pose_trajectory.h"

namespace pourplan::scene {

struct PoseSamples {
  std::vector<double> times;             ///< [s]
  std::vector<Eigen::Isometry3d> poses;  ///< container frame in the world
  fluid::PoseTrajectory Trajectory() const { return fluid::PoseTrajectory(times, poses); }
};

/// The most poses a pose file may hold (a 10-minute motion at over 300 poses a second).
inline constexpr int kMaxPoses = 200000;

/// Reads a pose file. Throws InputError "FILE:LINE: COLUMN: expected ..., found ..." for a
/// missing or wrong header, a row of the wrong width, a value that is not a finite number,
/// times that do not increase, a quaternion far from unit length, fewer than two rows or more
/// than kMaxPoses.
PoseSamples LoadPoseFile(const std::filesystem::path& path);

/// Writes a pose file (atomically), with `comment` as a first "# ..." line when not empty.
void SavePoseFile(const std::filesystem::path& path, const PoseSamples& samples,
                  const std::string& comment = "");

}  // namespace pourplan::scene
