#pragma once
// Reading YAML with errors that name the file, the line, the key, what was expected and what
// was found ("scene.yaml:12: source.fill.fraction: expected a number in (0, 1], found 1.5").

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

namespace pourplan::scene {

class YamlReader {
 public:
  /// Parses `path`. Throws InputError for a missing file, malformed YAML, a key that is not a
  /// text or a key given twice in one map (anywhere in the file).
  explicit YamlReader(std::filesystem::path path);

  const YAML::Node& root() const { return root_; }
  const std::filesystem::path& path() const { return path_; }

  /// Throws InputError "FILE:LINE: KEY: MESSAGE" with the line of `at`.
  [[noreturn]] void Fail(const YAML::Node& at, const std::string& key, const std::string& message) const;

  /// Requires `node` to be a map whose keys are all in `allowed`.
  void ExpectMap(const YAML::Node& node, const std::string& key,
                 std::initializer_list<const char*> allowed) const;
  /// The child `name` of map `node` (whose own key is `key`); fails when it is missing.
  YAML::Node Require(const YAML::Node& node, const std::string& key, const char* name) const;

  double Number(const YAML::Node& node, const std::string& key) const;
  int Integer(const YAML::Node& node, const std::string& key) const;
  /// A text value; an empty one ("") only when `allow_empty`.
  std::string String(const YAML::Node& node, const std::string& key, bool allow_empty = false) const;
  /// A list of numbers; of exactly `size` entries when size >= 0.
  std::vector<double> Numbers(const YAML::Node& node, const std::string& key, int size = -1) const;

  /// Resolves a path written in this file: relative paths are relative to the file's folder.
  std::filesystem::path ResolvePath(const std::string& written) const;

  static std::string Join(const std::string& parent, const std::string& child) {
    return parent.empty() ? child : parent + "." + child;
  }

 private:
  std::string Describe(const YAML::Node& node) const;
  void CheckKeys(const YAML::Node& node, const std::string& key) const;
  std::filesystem::path path_;
  YAML::Node root_;
};

}  // namespace pourplan::scene
