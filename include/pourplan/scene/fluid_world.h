#pragma once
/// \file
/// From a scene to the full simulator's solids: the source container following a pose
/// trajectory, the fixed target container, the table and every obstacle, and a domain box
/// that covers the motion and the target.

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "pourplan/fluid/pose_trajectory.h"
#include "pourplan/fluid/solids.h"
#include "pourplan/scene/scene.h"

namespace pourplan::scene {

struct FluidWorld {
  /// Covers the source over its whole motion and the target, with a margin of
  /// max(3 dx, 2 cm) around them, down to 2 cells below the table top when there is a table
  /// (10 cm below the lowest of them otherwise). Liquid leaving it counts as spilled.
  Eigen::AlignedBox3d domain;
  std::shared_ptr<const fluid::ContainerSolid> source, target;
  /// The table (a 4 cm slab below its top, over its size) and the scene's obstacles.
  std::vector<std::shared_ptr<const fluid::Solid>> obstacles;
};

/// `source_motion`: the source container's frame in the world over time. Throws InputError
/// for a convex obstacle whose hull is degenerate (the scene loader already refuses those).
/// The robot's own links are not solids for the liquid (the held cup pours away from the arm).
FluidWorld BuildFluidWorld(const Scene& scene, const fluid::PoseTrajectory& source_motion, double dx);

}  // namespace pourplan::scene
