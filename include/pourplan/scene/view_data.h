#pragma once
/// \file
/// What the web viewer draws, as one JSON object ("format": "pourplan.view/1", docs/viewer.md):
/// every body of the scene as primitive shapes (the arm's collision shapes, the containers as
/// surfaces of revolution of their solid section, the obstacles and the table) with its world
/// pose, sampled along the plan's continuous motion for the bodies that move; the plan's
/// predicted series and stream arcs; the SQP's cost per iteration; and, given a validation
/// report, its series and shares. `pourplan view` writes it beside the viewer's bundle.

#include <nlohmann/json.hpp>
#include <string>

#include "pourplan/scene/plan_file.h"
#include "pourplan/scene/scene.h"

namespace pourplan::scene {

inline constexpr const char* kViewFormat = "pourplan.view/1";

struct ViewOptions {
  double sample_hz = 30.0;  ///< moving bodies' poses per second of the motion, in [1, 240]
  /// Throws InputError naming the field.
  void Validate() const;
};

/// The viewer's data for `plan` (checked against `scene` by the caller). `plan_json` is the
/// plan file's object (for its stream arcs and iterations), `report` a validation report's
/// object or null. Throws InputError "WHERE: KEY: ..." for a plan or report key of the wrong
/// shape (`plan_where`, `report_where` name them).
nlohmann::ordered_json BuildViewData(const Scene& scene, const nlohmann::ordered_json& plan_json,
                                     const LoadedPlan& plan, const std::string& plan_where,
                                     const nlohmann::ordered_json& report, const std::string& report_where,
                                     const ViewOptions& options = {});

}  // namespace pourplan::scene
