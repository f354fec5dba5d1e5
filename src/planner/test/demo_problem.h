#pragma once
// The planner's problem for the built-in demo scene, or a variant of it written to a
// temporary file (the scene module builds it: a test-only dependency of the planner's tests).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "pourplan/scene/plan_setup.h"
#include "pourplan/scene/scene.h"

namespace pourplan::planner::testing {

inline std::filesystem::path DemoScenePath() {
  return std::filesystem::path(POURPLAN_TEST_DATA_DIR) / "scenes" / "demo.yaml";
}

inline std::string DemoSceneText() {
  std::ifstream in(DemoScenePath());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The demo scene with `edit` applied to its text, written beside the demo (so its relative
/// paths hold) under a name unique to the calling test, and loaded.
inline scene::PlanSetup DemoSetup(const std::function<std::string(std::string)>& edit = {}) {
  std::string text = DemoSceneText();
  if (edit) text = edit(text);
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / (std::string("pourplan_planner_") + info->name() + ".yaml");
  // Absolute paths for the files the demo names relative to itself.
  const std::string data = std::filesystem::path(POURPLAN_TEST_DATA_DIR).string();
  for (const std::string rel : {"../robots/", "../containers/"}) {
    for (std::size_t at = text.find(rel); at != std::string::npos; at = text.find(rel, at))
      text.replace(at, rel.size(), data + "/" + rel.substr(3));
  }
  std::ofstream(path) << text;
  scene::PlanSetup setup = scene::BuildPlanSetup(scene::LoadSceneFile(path));
  std::filesystem::remove(path);
  return setup;
}

/// Replaces the first `from` in `text` with `to` (the test fails when there is none).
inline std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

}  // namespace pourplan::planner::testing
