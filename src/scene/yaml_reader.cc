#include "yaml_reader.h"

#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"

namespace pourplan::scene {

YamlReader::YamlReader(std::filesystem::path path) : path_(std::move(path)) {
  const std::string text = ReadFile(path_);
  try {
    root_ = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(path_.string() + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
  if (!root_.IsMap()) {
    throw InputError(path_.string() + ":1: expected a YAML map of keys at the top level, found " +
                     (root_.IsNull() ? std::string("an empty file") : Describe(root_)));
  }
  CheckKeys(root_, "");
}

// Every map's keys, all the way down: each a text, none given twice. yaml-cpp keeps both of
// two equal keys and node[key] reads the first, so a repeated `wall_thickness` was silently
// the first one; a key that is itself a list or a map (`? [a, b] : 1`) failed inside the
// reader as an internal error.
void YamlReader::CheckKeys(const YAML::Node& node, const std::string& key) const {
  if (node.IsSequence()) {
    // Only maps and lists inside can hold keys: the long lists of numbers (a model's tables)
    // cost no path strings.
    int i = 0;
    for (const auto& item : node) {
      if (item.IsMap() || item.IsSequence()) CheckKeys(item, key + "[" + std::to_string(i) + "]");
      ++i;
    }
    return;
  }
  if (!node.IsMap()) return;
  std::vector<std::pair<std::string, int>> seen;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar())
      Fail(kv.first, key.empty() ? std::string("a key") : key,
           "expected a text key, found " + Describe(kv.first));
    const std::string name = kv.first.Scalar();
    const int line = kv.first.Mark().line + 1;
    for (const auto& [other, at] : seen)
      if (other == name)
        Fail(kv.first, Join(key, name),
             "given twice (first on line " + std::to_string(at) + "), expected once");
    seen.emplace_back(name, line);
    CheckKeys(kv.second, Join(key, name));
  }
}

void YamlReader::Fail(const YAML::Node& at, const std::string& key, const std::string& message) const {
  const int line = at.IsDefined() ? at.Mark().line + 1 : 0;
  std::string where = path_.string();
  if (line > 0) where += ":" + std::to_string(line);
  throw InputError(where + ": " + key + ": " + message);
}

std::string YamlReader::Describe(const YAML::Node& node) const {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Scalar: return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a map";
    default: return "an undefined value";
  }
}

void YamlReader::ExpectMap(const YAML::Node& node, const std::string& key,
                           std::initializer_list<const char*> allowed) const {
  if (!node.IsMap()) Fail(node, key, "expected a map, found " + Describe(node));
  for (const auto& kv : node) {
    const std::string name = kv.first.as<std::string>();
    bool known = false;
    for (const char* a : allowed) known = known || name == a;
    if (!known) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      Fail(kv.first, Join(key, name), "unknown key, expected one of: " + list);
    }
  }
}

YAML::Node YamlReader::Require(const YAML::Node& node, const std::string& key, const char* name) const {
  const YAML::Node child = node[name];
  if (!child.IsDefined())
    Fail(node, Join(key, name),
         "missing key, expected it in " + (key.empty() ? std::string("the file") : "'" + key + "'"));
  return child;
}

double YamlReader::Number(const YAML::Node& node, const std::string& key) const {
  if (node.IsScalar()) {
    const std::string& s = node.Scalar();
    std::size_t used = 0;
    try {
      const double v = std::stod(s, &used);
      if (used == s.size() && std::isfinite(v)) return v;
    } catch (const std::exception&) {
    }
  }
  Fail(node, key, "expected a number, found " + Describe(node));
}

int YamlReader::Integer(const YAML::Node& node, const std::string& key) const {
  const double v = Number(node, key);
  if (v != std::floor(v) || std::abs(v) > 1e9)
    Fail(node, key, "expected a whole number, found " + Describe(node));
  return static_cast<int>(v);
}

std::string YamlReader::String(const YAML::Node& node, const std::string& key, bool allow_empty) const {
  if (!node.IsScalar() || (node.Scalar().empty() && !allow_empty))
    Fail(node, key, "expected a text value, found " + Describe(node));
  return node.Scalar();
}

std::vector<double> YamlReader::Numbers(const YAML::Node& node, const std::string& key, int size) const {
  if (!node.IsSequence()) {
    Fail(node, key,
         "expected a list of " + (size >= 0 ? std::to_string(size) + " " : std::string()) +
             "numbers, found " + Describe(node));
  }
  if (size >= 0 && static_cast<int>(node.size()) != size) {
    Fail(node, key,
         "expected a list of " + std::to_string(size) + " numbers, found " + std::to_string(node.size()));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < node.size(); ++i)
    out.push_back(Number(node[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

std::filesystem::path YamlReader::ResolvePath(const std::string& written) const {
  const std::filesystem::path p(written);
  if (p.is_absolute()) return p;
  return (path_.has_parent_path() ? path_.parent_path() : std::filesystem::path(".")) / p;
}

}  // namespace pourplan::scene
