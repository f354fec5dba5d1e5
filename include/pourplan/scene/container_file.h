#pragma once
/// \file
/// Container files (YAML): `name`, `profile` (list of [r, z] inner-wall points in metres, from
/// the bottom edge at z = 0 up to the lip), `wall_thickness`, `base_thickness` [m]. These
/// keys are a contract (docs/scene.md).

#include <filesystem>
#include <string>
#include <vector>

#include "pourplan/geometry/container.h"

namespace pourplan::scene {

/// Reads and validates a container file. Throws InputError "FILE:LINE: KEY: expected ...,
/// found ..." for a missing file, malformed YAML, a missing, mistyped or unknown key, or a
/// profile or thickness that is not a valid container.
geometry::Container LoadContainerFile(const std::filesystem::path& path);

/// The folder of built-in data: $POURPLAN_DATA_DIR when set, else the one compiled in.
std::filesystem::path DataDir();

/// Names of the built-in containers (data/containers/NAME.yaml), sorted.
std::vector<std::string> BuiltinContainers();

/// Resolves a container argument: an existing file path, or the name of a built-in container.
/// Throws InputError when it is neither.
std::filesystem::path ResolveContainerArgument(const std::string& argument);

/// LoadContainerFile(ResolveContainerArgument(argument)): a file path or a built-in name.
geometry::Container LoadContainerArgument(const std::string& argument);

}  // namespace pourplan::scene
