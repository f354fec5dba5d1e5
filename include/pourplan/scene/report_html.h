#pragma once
/// \file
/// A validated plan as one HTML page a person opens from disk: the headline numbers, and SVG
/// plots of the cup's tilt over time, the volume in the cup (predicted beside simulated), where
/// the stream lands on the target's opening, and the SQP's merit per iteration.

#include <string>

#include "pourplan/scene/plan_file.h"
#include "pourplan/scene/scene.h"
#include "pourplan/scene/validation.h"

namespace pourplan::scene {

/// The page's text (self-contained: inline SVG, no scripts, no downloads).
/// `planning_seconds` is shown as given (the plan's own time). `viewer_link`: the web viewer's
/// page relative to the report (empty: none), linked near the top, or `viewer_note` in its place.
std::string ValidationHtmlReport(const Scene& scene, const LoadedPlan& plan, const ValidationReport& report,
                                 double planning_seconds, const std::string& viewer_link = "",
                                 const std::string& viewer_note = "");

}  // namespace pourplan::scene
