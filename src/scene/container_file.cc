#include "pourplan/scene/container_file.h"

#include <algorithm>
#include <cstdlib>

#include "pourplan/common/error.h"
#include "yaml_reader.h"

#ifndef POURPLAN_DATA_DIR
#error "POURPLAN_DATA_DIR must be defined by the build"
#endif

namespace pourplan::scene {
namespace fs = std::filesystem;

geometry::Container LoadContainerFile(const fs::path& path) {
  const YamlReader in(path);
  const YAML::Node& root = in.root();
  in.ExpectMap(root, "", {"name", "profile", "wall_thickness", "base_thickness"});
  geometry::ContainerSpec spec;
  spec.name = in.String(in.Require(root, "", "name"), "name");
  const YAML::Node profile = in.Require(root, "", "profile");
  if (!profile.IsSequence()) in.Fail(profile, "profile", "expected a list of [r, z] points");
  for (std::size_t i = 0; i < profile.size(); ++i) {
    const auto rz = in.Numbers(profile[i], "profile[" + std::to_string(i) + "]", 2);
    spec.profile.emplace_back(rz[0], rz[1]);
  }
  const YAML::Node wall = in.Require(root, "", "wall_thickness");
  const YAML::Node base = in.Require(root, "", "base_thickness");
  spec.wall_thickness = in.Number(wall, "wall_thickness");
  spec.base_thickness = in.Number(base, "base_thickness");
  if (auto problem = geometry::CheckContainerSpec(spec)) {
    YAML::Node at = root;
    if (problem->profile_index >= 0) {
      at = profile[static_cast<std::size_t>(problem->profile_index)];
    } else if (problem->field == "profile") {
      at = profile;
    } else if (problem->field == "wall_thickness") {
      at = wall;
    } else if (problem->field == "base_thickness") {
      at = base;
    } else if (problem->field == "name") {
      at = root["name"];
    }
    in.Fail(at, problem->field, problem->message);
  }
  return geometry::Container(std::move(spec));
}

fs::path DataDir() {
  if (const char* env = std::getenv("POURPLAN_DATA_DIR"); env != nullptr && *env != '\0') return env;
  return POURPLAN_DATA_DIR;
}

std::vector<std::string> BuiltinContainers() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(DataDir() / "containers", ec)) {
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

fs::path ResolveContainerArgument(const std::string& argument) {
  std::error_code ec;
  if (fs::exists(argument, ec)) return argument;
  const bool plain_name =
      argument.find('/') == std::string::npos && fs::path(argument).extension().empty() && !argument.empty();
  if (plain_name) {
    const fs::path builtin = DataDir() / "containers" / (argument + ".yaml");
    if (fs::exists(builtin, ec)) return builtin;
  }
  std::string list;
  for (const auto& n : BuiltinContainers()) list += (list.empty() ? "" : ", ") + n;
  throw InputError(argument + ": file not found, expected a container file or a built-in name (" + list +
                   ")");
}

geometry::Container LoadContainerArgument(const std::string& argument) {
  return LoadContainerFile(ResolveContainerArgument(argument));
}

}  // namespace pourplan::scene
