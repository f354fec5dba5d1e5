#include "pourplan/scene/pose_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "pourplan/common/error.h"
#include "pourplan/fluid/simulator.h"
#include "pourplan/scene/container_file.h"
#include "pourplan/scene/fluid_world.h"
#include "pourplan/scene/scene_world.h"

namespace pourplan::scene {
namespace {
namespace fs = std::filesystem;

fs::path Temp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("pourplan_pose_" + name);
  std::ofstream(p) << text;
  return p;
}

std::string ErrorOf(const fs::path& p) {
  try {
    LoadPoseFile(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(PoseFileTest, RoundTripsAndInterpolates) {
  PoseSamples s;
  for (int i = 0; i <= 4; ++i) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.translate(Eigen::Vector3d(0.1 * i, 0.2, 0.3));
    p.rotate(Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d::UnitY()));
    s.times.push_back(0.25 * i);
    s.poses.push_back(p);
  }
  const fs::path path = fs::temp_directory_path() / "pourplan_pose_roundtrip.csv";
  SavePoseFile(path, s, "made by a test");
  const PoseSamples back = LoadPoseFile(path);
  ASSERT_EQ(back.times.size(), s.times.size());
  for (std::size_t i = 0; i < s.times.size(); ++i) {
    EXPECT_NEAR(back.times[i], s.times[i], 1e-9);
    EXPECT_TRUE(back.poses[i].isApprox(s.poses[i], 1e-8));
  }
  const fluid::PoseTrajectory t = back.Trajectory();
  EXPECT_NEAR(t.Pose(0.125).translation().x(), 0.05, 1e-9);
  fs::remove(path);
}

TEST(PoseFileTest, BadFilesNameTheLineAndColumn) {
  const std::string h = "t,x,y,z,qw,qx,qy,qz\n";
  const fs::path wrong_header = Temp("h.csv", "time,x,y,z\n0,0,0,0\n");
  EXPECT_EQ(ErrorOf(wrong_header),
            wrong_header.string() + ":1: header: expected 't,x,y,z,qw,qx,qy,qz', found 'time,x,y,z'");
  const fs::path word = Temp("w.csv", "# poses\n" + h + "0,0,0,0,1,0,0,0\n0.1,0,zero,0,1,0,0,0\n");
  EXPECT_EQ(ErrorOf(word), word.string() + ":4: y: expected a finite number, found 'zero'");
  const fs::path narrow = Temp("n.csv", h + "0,0,0,0,1,0,0\n");
  EXPECT_EQ(ErrorOf(narrow), narrow.string() + ":2: expected 8 values (t,x,y,z,qw,qx,qy,qz), found 7");
  const fs::path back = Temp("b.csv", h + "0,0,0,0,1,0,0,0\n0,0,0,0,1,0,0,0\n");
  EXPECT_EQ(ErrorOf(back), back.string() + ":3: t: expected a time after 0 s, found 0");
  const fs::path quat = Temp("q.csv", h + "0,0,0,0,1,0,0,0\n1,0,0,0,0.5,0,0,0\n");
  EXPECT_EQ(ErrorOf(quat),
            quat.string() + ":3: qw,qx,qy,qz: expected a unit quaternion, found one of length 0.5");
  const fs::path one = Temp("o.csv", h + "0,0,0,0,1,0,0,0\n");
  EXPECT_EQ(ErrorOf(one), one.string() + ": expected at least 2 poses, found 1");
  const fs::path empty = Temp("e.csv", "");
  EXPECT_EQ(ErrorOf(empty),
            empty.string() + ": expected the header 't,x,y,z,qw,qx,qy,qz', found an empty file");
  EXPECT_EQ(ErrorOf("/nonexistent/poses.csv"), "/nonexistent/poses.csv: file not found");
  std::string rows = h;
  for (int i = 0; i <= kMaxPoses; ++i) rows += std::to_string(i) + ",0,0,0,1,0,0,0\n";
  const fs::path many = Temp("m.csv", rows);
  EXPECT_EQ(ErrorOf(many), many.string() + ":" + std::to_string(kMaxPoses + 2) + ": expected at most " +
                               std::to_string(kMaxPoses) + " poses, found more");
}

TEST(FluidWorldTest, DemoSceneGivesEveryObstacleAndADomainOverTheMotion) {
  const Scene s = LoadSceneFile(DataDir() / "scenes" / "demo.yaml");
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(s.robot.start_joints.data(), 7);
  const Eigen::Isometry3d start = SourceContainerPose(s, q);
  // The demo's grasp holds the cup upright at the start pose.
  EXPECT_GT(start.rotation().col(2).z(), 0.999);
  Eigen::Isometry3d end = start;
  end.translation() = Eigen::Vector3d(0.5, 0.2, 0.3);
  const fluid::PoseTrajectory motion({0.0, 1.0}, {start, end});
  const FluidWorld w = BuildFluidWorld(s, motion, 0.005);
  ASSERT_EQ(w.obstacles.size(), 1 + s.obstacles.size());
  EXPECT_EQ(w.obstacles[0]->name(), "table");
  EXPECT_EQ(w.obstacles[1]->name(), s.obstacles[0].name);
  // The domain holds the cup at both ends and the whole target, and starts on the table.
  for (const Eigen::Isometry3d& p : {start, end}) {
    EXPECT_TRUE(w.domain.contains(p * Eigen::Vector3d(0, 0, 0.05)));
  }
  EXPECT_TRUE(w.domain.contains(s.target.pose.ToIsometry() * Eigen::Vector3d(0, 0, 0.01)));
  EXPECT_NEAR(w.domain.min().z(), s.table->height - 0.01, 1e-12);
  // The table and the block are solid where the scene says.
  const auto& block = s.obstacles[0];
  EXPECT_LT(w.obstacles[1]->Distance(block.pose.ToIsometry().translation(), 0.0), 0.0);
  EXPECT_LT(w.obstacles[0]->Distance(Eigen::Vector3d(0.4, 0.0, -0.01), 0.0), 0.0);
  EXPECT_GT(w.obstacles[0]->Distance(Eigen::Vector3d(0.4, 0.0, 0.01), 0.0), 0.0);
  // And the simulator takes it.
  fluid::SimulatorOptions o;
  o.dx = 0.01;
  fluid::Simulator sim(o, w.domain, w.source, w.target, w.obstacles);
  EXPECT_GT(sim.FillSource(s.source.fill_volume_m3), 0.0);
  EXPECT_EQ(sim.Count().in_source, sim.Count().total);
}

}  // namespace
}  // namespace pourplan::scene
