#pragma once
// The validation options as the CLI's subcommands take them (validate, demo, bench paper).

#include "pourplan/scene/validation.h"

namespace pourplan::apps {

/// options.Validate(), with errors naming the command-line option (--dx, --settle-seconds,
/// --max-settle-seconds, --fps) instead of the library's field.
void ValidateValidationOptions(const scene::ValidationOptions& options);

/// The same for a --dx given alone (the rest at their defaults).
void ValidateDxOption(double dx);

}  // namespace pourplan::apps
