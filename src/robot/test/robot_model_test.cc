#include "pourplan/robot/robot_model.h"

#include <gtest/gtest.h>

#include "arms.h"
#include "pourplan/common/error.h"

namespace pourplan::robot {
namespace {

using testing::Clam;
using testing::Panda;

TEST(RobotModelTest, PandaLikeChainLimitsAndCapsules) {
  const RobotModel& m = Panda();
  ASSERT_EQ(m.num_dofs(), 7);
  EXPECT_EQ(m.DofNames().front(), "panda_joint1");
  EXPECT_EQ(m.DofNames().back(), "panda_joint7");
  EXPECT_DOUBLE_EQ(m.LowerLimits()[3], -3.0718);
  EXPECT_DOUBLE_EQ(m.UpperLimits()[5], 3.7525);
  EXPECT_DOUBLE_EQ(m.VelocityLimits()[6], 2.61);
  EXPECT_EQ(m.links().size(), 9u);
  // Each cylinder with a sphere on each end became one capsule; link5 has two.
  const auto& link5 = m.links()[static_cast<std::size_t>(m.LinkIndex("panda_link5"))];
  ASSERT_EQ(link5.shapes.size(), 2u);
  for (const auto& s : link5.shapes) EXPECT_EQ(s.type, CollisionShape::Type::kCapsule);
  EXPECT_EQ(m.links()[static_cast<std::size_t>(m.LinkIndex("panda_link1"))].shapes.size(), 1u);
}

TEST(RobotModelTest, ClamLikeChain) {
  const RobotModel& m = Clam();
  ASSERT_EQ(m.num_dofs(), 7);
  EXPECT_EQ(m.DofNames()[0], "shoulder_pan");
  for (int i = 0; i < 7; ++i) EXPECT_DOUBLE_EQ(m.VelocityLimits()[i], 1.0);
  EXPECT_EQ(m.tip_link(), m.LinkIndex("gripper_tool"));
  const auto ends = DefaultChainEnds(testing::RobotsDir() + "clam_like.urdf");
  EXPECT_EQ(ends.first, "base_link");
  EXPECT_EQ(ends.second, "gripper_tool");
}

TEST(RobotModelTest, MimicAndOffChainJoints) {
  const std::string xml = R"(<robot name="g">
    <link name="base"/><link name="a"/><link name="tip"/><link name="f1"/><link name="f2"/>
    <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
    <joint name="j2" type="prismatic"><parent link="a"/><child link="tip"/><axis xyz="1 0 0"/>
      <limit lower="0" upper="0.1" velocity="0.5" effort="1"/></joint>
    <joint name="finger1" type="prismatic"><parent link="tip"/><child link="f1"/><axis xyz="0 1 0"/>
      <limit lower="0.01" upper="0.04" velocity="0.1" effort="1"/></joint>
    <joint name="finger2" type="prismatic"><parent link="tip"/><child link="f2"/><axis xyz="0 -1 0"/>
      <limit lower="0" upper="0.04" velocity="0.1" effort="1"/><mimic joint="j1" multiplier="0.5"/></joint>
  </robot>)";
  const RobotModel m = RobotModel::FromUrdfString(xml, "g.urdf", "base", "tip");
  EXPECT_EQ(m.num_dofs(), 2);
  const auto& joints = m.joints();
  const auto f1 =
      std::find_if(joints.begin(), joints.end(), [](const Joint& j) { return j.name == "finger1"; });
  const auto f2 =
      std::find_if(joints.begin(), joints.end(), [](const Joint& j) { return j.name == "finger2"; });
  EXPECT_EQ(f1->dof, -1);
  EXPECT_DOUBLE_EQ(f1->rest, 0.01);  // 0 clamped into its limits
  EXPECT_EQ(f2->mimic_dof, 0);
  EXPECT_DOUBLE_EQ(f2->multiplier, 0.5);
}

std::string ErrorOf(const std::string& xml, const std::string& base = "base",
                    const std::string& tip = "tip") {
  try {
    (void)RobotModel::FromUrdfString(xml, "arm.urdf", base, tip);
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

const std::string kArm = R"(<robot name="arm">
  <link name="base"/>
  <link name="tip"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="side"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="tip"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="2" effort="1"/></joint>
  <joint name="j2" type="fixed"><parent link="base"/><child link="side"/></joint>
</robot>)";

std::string Edit(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(RobotModelTest, EachBadUrdfHasOneClearMessage) {
  EXPECT_EQ(ErrorOf(kArm), "");
  EXPECT_EQ(ErrorOf(Edit(kArm, "<link name=\"side\"/>", "<link name=\"side\">")),
            "arm.urdf:8: malformed XML: Error reading end tag.");
  EXPECT_EQ(ErrorOf(kArm, "base", "hand"),
            "arm.urdf: tip link 'hand': no such link, expected one of: base, side, tip");
  EXPECT_EQ(ErrorOf(kArm, "tip", "side"),
            "arm.urdf: tip link 'side': expected a link below the base link 'tip', found it outside that "
            "subtree (broken chain)");
  EXPECT_EQ(ErrorOf(Edit(kArm, "<limit lower=\"-1\" upper=\"1\" velocity=\"2\" effort=\"1\"/>", "")),
            "arm.urdf: not a valid URDF: Joint [j1] is of type REVOLUTE but it does not specify limits");
  EXPECT_EQ(ErrorOf(Edit(kArm, "velocity=\"2\"", "velocity=\"0\"")),
            "arm.urdf: joint 'j1': expected a velocity limit > 0 in <limit velocity=...>, found 0");
  EXPECT_EQ(
      ErrorOf(Edit(kArm, "<box size=\"0.1 0.1 0.1\"/>", "<mesh filename=\"tip.stl\"/>")),
      "arm.urdf: link 'tip': mesh collision geometry is not supported, expected box, cylinder or sphere");
  EXPECT_EQ(
      ErrorOf("<robot name=\"x\"><link name=\"a\"/><joint name=\"j\" type=\"fixed\"><parent link=\"a\"/>"
              "<child link=\"nowhere\"/></joint></robot>",
              "a", "a")
          .rfind("arm.urdf: not a valid URDF: ", 0),
      0u);
  // Shapes of no size, NaN sizes and far-off origins are refused, not dropped or kept.
  EXPECT_EQ(ErrorOf(Edit(kArm, "<box size=\"0.1 0.1 0.1\"/>", "<sphere radius=\"0\"/>")),
            "arm.urdf: link 'tip': collision sphere radius: expected a size in (0, 10] m, found 0");
  EXPECT_EQ(ErrorOf(Edit(kArm, "<box size=\"0.1 0.1 0.1\"/>", "<box size=\"0.1 nan 0.1\"/>")),
            "arm.urdf: not a valid URDF: Unable to parse component [nan] to a double (while parsing a vector "
            "value)");
  EXPECT_EQ(ErrorOf(Edit(kArm, "<box size=\"0.1 0.1 0.1\"/>", "<box size=\"-0.1 0.1 0.1\"/>")),
            "arm.urdf: link 'tip': collision box size: expected a size in (0, 10] m, found -0.1");
  EXPECT_EQ(ErrorOf(Edit(kArm, "<collision><geometry>", "<collision><origin xyz=\"1e300 0 0\"/><geometry>")),
            "arm.urdf: link 'tip': collision origin: expected a finite offset within 10 m of the link along "
            "each axis, "
            "found 1e+300 m");
  // A joint that mimics itself (or another mimic) has no motion of its own to follow.
  EXPECT_EQ(
      ErrorOf(Edit(kArm, "effort=\"1\"/></joint>", "effort=\"1\"/><mimic joint=\"j1\"/></joint>")),
      "arm.urdf: joint 'j1': mimics 'j1', expected a joint that moves on its own, found the joint itself");
  // The joints must make a tree. urdfdom also refuses these, but leaks the links it linked
  // into a loop (found by fuzz_urdf): they are refused before it sees them.
  EXPECT_EQ(ErrorOf(Edit(kArm, "<child link=\"side\"/>", "<child link=\"base\"/>")),
            "arm.urdf:7: joint 'j2': expected a child link other than its parent, found 'base' for both");
  EXPECT_EQ(
      ErrorOf(Edit(kArm, "<child link=\"side\"/>", "<child link=\"tip\"/>")),
      "arm.urdf:7: joint 'j2': expected link 'tip' to have one parent joint, found it the child of 'j1' "
      "too");
  EXPECT_EQ(
      ErrorOf(Edit(kArm, "<joint name=\"j2\" type=\"fixed\"><parent link=\"base\"/><child link=\"side\"/>",
                   "<joint name=\"j2\" type=\"fixed\"><parent link=\"tip\"/><child link=\"base\"/>")),
      "arm.urdf: joints: expected a tree of links, found a loop through link 'base'");
  // A tag left open at the end: TinyXML read past the buffer (ASan, found by fuzz_urdf).
  EXPECT_EQ(ErrorOf("<?xml avq><phve lengthradiuS=\"&&&&&ision&"),
            "arm.urdf:1: malformed XML: expected '>' closing the tag and its quoted value, found the end of "
            "the file");
  // Bytes that are not UTF-8: TinyXML read past its buffer on them (ASan, found by fuzz_urdf).
  EXPECT_EQ(ErrorOf(Edit(kArm, "<link name=\"side\"/>", "<link name=\"side\xab\"/>")),
            "arm.urdf:4: expected UTF-8 text, found byte 0xab");
  EXPECT_EQ(ErrorOf(Edit(kArm, "<link name=\"side\"/>", "<link name=\"s\xc3\xa9\"/>")).find("UTF-8"),
            std::string::npos);
  // 100 000 nested elements overflowed TinyXML's stack; the nesting is bounded first.
  std::string deep = "<?xml version=\"1.0\"?>\n<!-- <a> in a comment -->\n<robot name=\"x\">\n";
  for (int i = 0; i < 100000; ++i) deep += "<a b=\"<c>\">";
  EXPECT_EQ(ErrorOf(deep), "arm.urdf:4: expected elements nested at most 64 deep, found deeper");
}

TEST(RobotModelTest, ConfigurationChecks) {
  const RobotModel& m = Panda();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[3] = -1.0;
  q[5] = 1.0;
  m.CheckConfiguration(q, "q");
  q[3] = 0.5;
  try {
    m.CheckConfiguration(q, "robot.start_joints");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "robot.start_joints[3]: joint 'panda_joint4' expected within [-3.0718, -0.0698], found 0.5");
  }
  EXPECT_THROW(m.CheckConfiguration(Eigen::VectorXd::Zero(6), "q"), InputError);
}

}  // namespace
}  // namespace pourplan::robot
