#include "pourplan/scene/container_file.h"

#include <gtest/gtest.h>

#include "pourplan/common/error.h"
#include "temp_files.h"

namespace pourplan::scene {
namespace {

class ContainerFileTest : public testing::TempDirTest {
 protected:
  // Loads `text` as a container file and returns the error message, or "" when it loads.
  std::string ErrorOf(const std::string& text) {
    const auto p = Write("cup.yaml", text);
    try {
      (void)LoadContainerFile(p);
      return "";
    } catch (const InputError& e) {
      std::string m = e.what();
      const std::string prefix = p.string();
      if (m.rfind(prefix, 0) == 0) m = "cup.yaml" + m.substr(prefix.size());
      return m;
    }
  }
};

constexpr const char* kGood =
    "name: cup\nprofile:\n  - [0.04, 0.0]\n  - [0.04, 0.12]\nwall_thickness: 0.003\nbase_thickness: 0.004\n";

TEST_F(ContainerFileTest, LoadsAGoodFile) {
  EXPECT_EQ(ErrorOf(kGood), "");
  const auto c = LoadContainerFile(Write("good.yaml", kGood));
  EXPECT_EQ(c.name(), "cup");
  EXPECT_DOUBLE_EQ(c.height(), 0.12);
}

TEST_F(ContainerFileTest, EveryBuiltinContainerLoads) {
  const auto names = BuiltinContainers();
  ASSERT_GE(names.size(), 4u);
  for (const char* n : {"cylinder", "oval", "bottle", "bowl"}) {
    const auto c = LoadContainerFile(ResolveContainerArgument(n));
    EXPECT_EQ(c.name(), n);
    EXPECT_GT(c.bounding_volume(), 0.0);
  }
}

TEST_F(ContainerFileTest, EachBadInputHasOneClearMessage) {
  EXPECT_EQ(ErrorOf("name: cup\nprofile: [\n"), "cup.yaml:3: malformed YAML: end of sequence flow not found");
  EXPECT_EQ(ErrorOf("name: cup\nprofile:\n  - [0.04, 0.0]\n  - [0.04, 0.12]\nwall_thickness: 0.003\n"),
            "cup.yaml:1: base_thickness: missing key, expected it in the file");
  EXPECT_EQ(ErrorOf("name: cup\nprofile:\n  - [0.04, 0.0]\n  - [0.04, 0.12]\nwall_thickness: thin\n"
                    "base_thickness: 0.004\n"),
            "cup.yaml:5: wall_thickness: expected a number, found 'thin'");
  EXPECT_EQ(ErrorOf("name: cup\nprofile:\n  - [0.04, 0.0]\n  - [0.05, 0.10]\n  - [0.05, 0.08]\n"
                    "wall_thickness: 0.003\nbase_thickness: 0.004\n"),
            "cup.yaml:5: profile[2]: expected z strictly increasing (greater than 0.1), found z = 0.08");
  EXPECT_EQ(ErrorOf("name: cup\nprofile:\n  - [0.04, 0.0]\n  - [0.04, 0.12]\nwall_thickness: -0.003\n"
                    "base_thickness: 0.004\n"),
            "cup.yaml:5: wall_thickness: expected a thickness > 0 m, found -0.003");
  EXPECT_EQ(ErrorOf("name: cup\nprofile:\n  - [0.04, 0.0]\n  - [0.0, 0.12]\nwall_thickness: 0.003\n"
                    "base_thickness: 0.004\n"),
            "cup.yaml:4: profile[1]: expected a lip radius > 0, found r = 0");
  EXPECT_EQ(
      ErrorOf(std::string(kGood) + "colour: red\n"),
      "cup.yaml:7: colour: unknown key, expected one of: name, profile, wall_thickness, base_thickness");
  EXPECT_EQ(ErrorOf("name: cup\nprofile:\n  - [0.04]\n  - [0.04, 0.12]\nwall_thickness: 0.003\n"
                    "base_thickness: 0.004\n"),
            "cup.yaml:3: profile[0]: expected a list of 2 numbers, found 1");
  EXPECT_EQ(ErrorOf(""), "cup.yaml:1: expected a YAML map of keys at the top level, found an empty file");
  // Sizes outside a cup-to-bucket scale (1e300 broke the watershed; 1e-9 built empty tables).
  EXPECT_EQ(ErrorOf("name: cup\nprofile:\n  - [0.04, 0.0]\n  - [1e300, 0.12]\nwall_thickness: 0.003\n"
                    "base_thickness: 0.004\n"),
            "cup.yaml:4: profile[1]: expected a radius in [0.002, 2] m, found r = 1e+300");
  EXPECT_EQ(ErrorOf("name: cup\nprofile:\n  - [0.04, 0.0]\n  - [1e-9, 0.12]\nwall_thickness: 0.003\n"
                    "base_thickness: 0.004\n"),
            "cup.yaml:4: profile[1]: expected a radius in [0.002, 2] m, found r = 1e-09");
  EXPECT_EQ(ErrorOf("name: cup\nprofile:\n  - [0.04, 0.0]\n  - [0.04, 0.0001]\nwall_thickness: 0.003\n"
                    "base_thickness: 0.004\n"),
            "cup.yaml:4: profile[1]: expected the lip at least 0.002 m above the bottom, found z = 0.0001");
  EXPECT_EQ(ErrorOf("name: cup\nprofile:\n  - [0.04, 0.0]\n  - [0.04, 0.12]\nwall_thickness: 1e9\n"
                    "base_thickness: 0.004\n"),
            "cup.yaml:5: wall_thickness: expected a thickness of at most 0.1 m, found 1e+09");
  // A key given twice (the first used to win silently) and a key that is a list.
  EXPECT_EQ(ErrorOf(std::string(kGood) + "wall_thickness: 0.5\n"),
            "cup.yaml:7: wall_thickness: given twice (first on line 5), expected once");
  EXPECT_EQ(ErrorOf(std::string(kGood) + "? [a, b]\n: 1\n"),
            "cup.yaml:7: a key: expected a text key, found a list");
}

TEST_F(ContainerFileTest, MissingFileAndUnknownBuiltin) {
  try {
    (void)LoadContainerFile(dir_ / "nope.yaml");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), (dir_ / "nope.yaml").string() + ": file not found");
  }
  try {
    (void)ResolveContainerArgument("teapot");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "teapot: file not found, expected a container file or a built-in name (bottle, bowl, "
              "cylinder, oval)");
  }
}

}  // namespace
}  // namespace pourplan::scene
