#include <gtest/gtest.h>

#include <cmath>

#include "pourplan/common/error.h"
#include "pourplan/scene/container_file.h"
#include "pourplan/scene/scene.h"
#include "temp_files.h"

namespace pourplan::scene {
namespace {

// A three-joint arm for the scenes below.
const std::string kArm = R"(<robot name="arm">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="tool"/><origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
</robot>)";

// A minimal valid scene; tests replace one line at a time.
const std::string kScene =
    "version: 1\n"                                                           // 1
    "robot:\n"                                                               // 2
    "  urdf: arm.urdf\n"                                                     // 3
    "  base_link: base\n"                                                    // 4
    "  end_effector: tool\n"                                                 // 5
    "  start_joints: [0, 0.5, 0]\n"                                          // 6
    "source:\n"                                                              // 7
    "  container: cylinder\n"                                                // 8
    "  grasp: {xyz: [0, 0, 0.05], rpy: [0, 0, 0]}\n"                         // 9
    "  fill: {millilitres: 300}\n"                                           // 10
    "target:\n"                                                              // 11
    "  container: bowl\n"                                                    // 12
    "  pose: {xyz: [0.5, 0.2, 0]}\n"                                         // 13
    "liquid: {density: 1000, viscosity: 0.001}\n"                            // 14
    "obstacles:\n"                                                           // 15
    "  - {type: box, size: [0.1, 0.2, 0.3], pose: {xyz: [0.3, 0, 0.15]}}\n"  // 16
    "  - {type: sphere, radius: 0.05, pose: {xyz: [0.3, 0.3, 0.3]}}\n";      // 17

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

class SceneFileTest : public testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    Write("arm.urdf", kArm);
  }
  std::string ErrorOf(const std::string& text) {
    const auto p = Write("scene.yaml", text);
    try {
      (void)LoadSceneFile(p);
      return "";
    } catch (const InputError& e) {
      std::string m = e.what();
      const std::string prefix = p.string();
      if (m.rfind(prefix, 0) == 0) m = "scene.yaml" + m.substr(prefix.size());
      return m;
    }
  }
};

TEST_F(SceneFileTest, LoadsAMinimalSceneWithDefaults) {
  const Scene s = LoadSceneFile(Write("scene.yaml", kScene));
  EXPECT_EQ(s.name, "scene");
  EXPECT_EQ(s.robot.start_joints.size(), 3u);
  EXPECT_NEAR(s.source.fill_volume_m3, 300e-6, 1e-15);
  EXPECT_EQ(s.source.container->name(), "cylinder");
  EXPECT_EQ(s.target.container->name(), "bowl");
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.obstacles[0].type, ObstacleType::kBox);
  EXPECT_EQ(s.obstacles[0].name, "obstacles[0]");
  EXPECT_DOUBLE_EQ(s.obstacles[1].radius, 0.05);
  const Scene c =
      LoadSceneFile(Write("convex.yaml", kScene + "  - {type: convex, vertices: [[0, 0, 0], [0.1, 0, 0], "
                                                  "[0, 0.1, 0], [0, 0, 0.1]], pose: {xyz: [0.4, 0, 0]}}\n"));
  ASSERT_EQ(c.obstacles.size(), 3u);
  EXPECT_EQ(c.obstacles[2].type, ObstacleType::kConvex);
  EXPECT_EQ(c.obstacles[2].vertices.size(), 4u);
  EXPECT_EQ(s.planner.waypoints, 100);
  EXPECT_FALSE(s.table.has_value());
}

TEST_F(SceneFileTest, TheBuiltinDemoSceneLoads) {
  const Scene s = LoadSceneFile(DataDir() / "scenes" / "demo.yaml");
  EXPECT_EQ(s.name, "demo");
  EXPECT_EQ(s.robot.start_joints.size(), 7u);
  EXPECT_TRUE(s.table.has_value());
  EXPECT_NEAR(s.source.fill_volume_m3, 300e-6, 1e-15);
}

TEST_F(SceneFileTest, PoseUsesUrdfRollPitchYaw) {
  Pose p;
  p.rpy = Eigen::Vector3d(0, 0, M_PI / 2);
  p.xyz = Eigen::Vector3d(1, 2, 3);
  const Eigen::Vector3d v = p.ToIsometry() * Eigen::Vector3d(1, 0, 0);
  EXPECT_NEAR((v - Eigen::Vector3d(1, 3, 3)).norm(), 0.0, 1e-12);
}

TEST_F(SceneFileTest, EachBadInputHasOneClearMessage) {
  EXPECT_EQ(ErrorOf(Replace(kScene, "millilitres: 300", "millilitres: 900")),
            "scene.yaml:10: source.fill.millilitres: expected at most the container's volume "
            "603.186 ml, found 900 ml");
  EXPECT_EQ(ErrorOf(Replace(kScene, "millilitres: 300", "fraction: 1.5")),
            "scene.yaml:10: source.fill.fraction: expected a fraction in (0, 1], found 1.5");
  EXPECT_EQ(ErrorOf(Replace(kScene, "version: 1\n", "version: 1\ncolour: blue\n")),
            "scene.yaml:2: colour: unknown key, expected one of: version, name, robot, source, target, "
            "liquid, table, obstacles, planner, validation");
  EXPECT_EQ(ErrorOf(Replace(kScene, "version: 1", "version: 7")),
            "scene.yaml:1: version: expected 1, found 7");
  EXPECT_EQ(ErrorOf(Replace(kScene, "  end_effector: tool\n", "")),
            "scene.yaml:3: robot.end_effector: missing key, expected it in 'robot'");
  EXPECT_EQ(ErrorOf(Replace(kScene, "urdf: arm.urdf", "urdf: missing.urdf")),
            "scene.yaml:3: robot.urdf: expected an existing file, found no file at '" +
                (dir_ / "missing.urdf").string() + "'");
  EXPECT_EQ(ErrorOf(Replace(kScene, "container: bowl", "container: teapot")),
            "scene.yaml:12: target.container: expected a container file or a built-in container name, "
            "found 'teapot'");
  EXPECT_EQ(ErrorOf(Replace(kScene, "type: sphere", "type: cone")),
            "scene.yaml:17: obstacles[1].type: expected one of box, cylinder, sphere, capsule, convex, found "
            "'cone'");
  EXPECT_EQ(
      ErrorOf(kScene + "  - {type: convex, vertices: [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], "
                       "pose: {xyz: [0, 0, 0]}}\n"),
      "scene.yaml:18: obstacles[2].vertices: expected points spanning a volume, found them all in one plane");
  EXPECT_EQ(ErrorOf(Replace(kScene, "size: [0.1, 0.2, 0.3]", "size: [0.1, 0.2]")),
            "scene.yaml:16: obstacles[0].size: expected a list of 3 numbers, found 2");
  EXPECT_EQ(ErrorOf(Replace(kScene, "density: 1000", "density: -5")),
            "scene.yaml:14: liquid.density: expected a value > 0 kg/m^3, found -5");
  // The simulator's ranges, located in the scene rather than reported by the simulator.
  EXPECT_EQ(ErrorOf(Replace(kScene, "density: 1000", "density: 1e9")),
            "scene.yaml:14: liquid.density: expected a density in (0, 100000] kg/m^3, found 1e+09");
  EXPECT_EQ(ErrorOf(Replace(kScene, "viscosity: 0.001", "viscosity: 1e5")),
            "scene.yaml:14: liquid.viscosity: expected a dynamic viscosity in (0, 10000] Pa s, found 100000");
  EXPECT_EQ(ErrorOf(Replace(kScene, "xyz: [0.5, 0.2, 0]", "xyz: [0.5, zero, 0]")),
            "scene.yaml:13: target.pose.xyz[1]: expected a number, found 'zero'");
  EXPECT_EQ(ErrorOf(Replace(kScene, "  grasp: {xyz: [0, 0, 0.05], rpy: [0, 0, 0]}\n", "")),
            "scene.yaml:8: source.grasp: missing key, expected it in 'source'");
  EXPECT_EQ(ErrorOf(Replace(kScene, "end_effector: tool", "end_effector: hand")),
            "scene.yaml:3: robot: " + (dir_ / "arm.urdf").string() +
                ": tip link 'hand': no such link, expected one of: base, l1, l2, tool");
  EXPECT_EQ(ErrorOf(Replace(kScene, "start_joints: [0, 0.5, 0]", "start_joints: [0, 0.5]")),
            "scene.yaml:6: robot.start_joints: expected 3 joint values for robot 'arm', found 2");
  EXPECT_EQ(ErrorOf(Replace(kScene, "start_joints: [0, 0.5, 0]", "start_joints: [0, 1.5, 0]")),
            "scene.yaml:6: robot.start_joints: joint 'j2' expected within [-1, 1], found 1.5");
  EXPECT_EQ(ErrorOf(kScene + "planner: {waypoints: 2}\n"),
            "scene.yaml:18: planner.waypoints: expected at least 3, found 2");
}

}  // namespace
}  // namespace pourplan::scene
