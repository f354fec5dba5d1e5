#pragma once
// The simulator's and the validation's options as the CLI's subcommands take them (simulate,
// validate, demo, bench paper).

#include <string>

#include "pourplan/fluid/simulator.h"
#include "pourplan/scene/validation.h"

namespace pourplan::apps {

/// --transfer: "flip" or "apic"; InputError naming the option otherwise.
fluid::SimulatorOptions::Transfer ParseTransfer(const std::string& text);

/// --walls: "hold" (walls hold the liquid both ways, the default) or "separate" (walls push but
/// do not pull: SimulatorOptions::separating_walls); InputError naming the option otherwise.
bool ParseWalls(const std::string& text);
inline constexpr const char* kWallsHelp =
    "Walls: hold (the liquid both ways) or separate (push but do not pull; docs/fluid.md step 6)";

/// --wall-friction: a skin-friction coefficient in [0, 1] (SimulatorOptions::wall_friction);
/// InputError naming the option otherwise.
double CheckWallFriction(double value);
inline constexpr const char* kWallFrictionHelp =
    "Wall friction: the skin-friction coefficient c_f of the walls' stress (0: frictionless; docs/fluid.md)";

/// --cfl: the most cells a particle or wall moves in a step, in (0, 5]
/// (SimulatorOptions::cfl); InputError naming the option otherwise.
double CheckCfl(double value);
inline constexpr const char* kCflHelp =
    "Step: the most cells a particle or wall moves in one, in (0, 5]; 1 takes 2.5-4 times the steps "
    "(docs/fluid.md, the step)";

/// --cfl-outliers: the share of the fastest particles the step does not follow, in [0, 0.01]
/// (SimulatorOptions::cfl_outliers); InputError naming the option otherwise.
double CheckCflOutliers(double value);
inline constexpr const char* kCflOutliersHelp =
    "Step: the share of the fastest particles it does not follow, in [0, 0.01]; they move in sub-steps "
    "(0.001 sets a few flung drops aside: docs/fluid.md, the step)";

/// options.Validate(), with errors naming the command-line option (--dx, --settle-seconds,
/// --max-settle-seconds, --fps) instead of the library's field.
void ValidateValidationOptions(const scene::ValidationOptions& options);

/// The same for a --dx given alone (the rest at their defaults).
void ValidateDxOption(double dx);

}  // namespace pourplan::apps
