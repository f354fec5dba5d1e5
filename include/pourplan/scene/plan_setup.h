#pragma once
/// \file
/// From a scene to the planner's problem: the arm and its collision bodies with the held cup,
/// the world (table, obstacles, the target's hull), the source's tables, the reduced model
/// (the scene's liquid.model, or else the shipped model in data/models/ made from the same
/// container and liquid), the target's opening and the scene's planner options.

#include <filesystem>
#include <optional>
#include <utility>

#include "pourplan/planner/planner.h"
#include "pourplan/planner/problem.h"
#include "pourplan/scene/model_file.h"
#include "pourplan/scene/scene.h"

namespace pourplan::scene {

/// The identified model in data/models/ made from `container` (same content hash) and a
/// liquid of the same density and viscosity; none when there is no such file.
std::optional<std::pair<std::filesystem::path, ModelFile>> FindShippedModel(
    const geometry::Container& container, const model::Liquid& liquid);

struct PlanSetup {
  planner::PlanProblem problem;
  planner::PlannerOptions planner;
  std::filesystem::path model_file;  ///< the model used
  double setup_seconds = 0.0;        ///< tables and model loading
};

/// Throws InputError naming the scene's key when no model fits (liquid.model names one made
/// for another container, or there is none for this container and liquid), or an option is
/// out of range.
PlanSetup BuildPlanSetup(const Scene& scene);

}  // namespace pourplan::scene
