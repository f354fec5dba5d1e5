#include "pourplan/scene/validation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pourplan/common/error.h"
#include "pourplan/scene/container_file.h"
#include "pourplan/scene/scene_world.h"
#include "temp_files.h"

namespace pourplan::scene {
namespace {

// A plan for the demo scene that lifts the cup and tilts it with wrist joints (no planner
// needed): N waypoints from the start, joints 5 and 6 swinging smoothly.
LoadedPlan WristPlan(const Scene& s, int n = 21, double duration = 4.0) {
  LoadedPlan p;
  p.joint_names = s.robot.model->DofNames();
  const Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(s.robot.start_joints.data(), 7);
  for (int i = 0; i < n; ++i) {
    const double f = static_cast<double>(i) / (n - 1);
    Eigen::VectorXd q = q0;
    q[1] += 0.3 * std::sin(M_PI * f);
    q[4] += 0.8 * f * f * (3 - 2 * f);
    q[5] -= 0.6 * f * f * (3 - 2 * f);
    p.times_s.push_back(duration * f);
    p.positions_rad.push_back(q);
  }
  p.fill_m3 = s.source.fill_volume_m3;
  return p;
}

TEST(ValidationTest, PlanMotionIsForwardKinematicsAndItsTwistIsThePosesDerivative) {
  const Scene s = LoadSceneFile(DataDir() / "scenes" / "demo.yaml");
  const LoadedPlan plan = WristPlan(s);
  const fluid::PoseTrajectory motion = PlanMotion(s, plan);
  EXPECT_DOUBLE_EQ(motion.start_time(), 0.0);
  EXPECT_NEAR(motion.end_time(), 4.0, 1e-12);
  EXPECT_FALSE(motion.IsConstant());
  // At the waypoints the pose is the waypoint's forward kinematics.
  for (int i : {0, 7, 20}) {
    const Eigen::Isometry3d fk = SourceContainerPose(s, plan.positions_rad[static_cast<std::size_t>(i)]);
    const Eigen::Isometry3d m = motion.Pose(plan.times_s[static_cast<std::size_t>(i)]);
    EXPECT_LT((fk.matrix() - m.matrix()).cwiseAbs().maxCoeff(), 1e-9) << i;
  }
  // Between them, the twist is the derivative of the pose (central differences).
  for (double t : {0.37, 1.5, 2.9, 3.7}) {
    Eigen::Vector3d v, w;
    motion.Twist(t, &v, &w);
    const double h = 1e-5;
    const Eigen::Isometry3d a = motion.Pose(t - h), b = motion.Pose(t + h);
    const Eigen::Vector3d v_fd = (b.translation() - a.translation()) / (2 * h);
    const Eigen::AngleAxisd d(b.linear() * a.linear().transpose());
    const Eigen::Vector3d w_fd = d.axis() * d.angle() / (2 * h);
    EXPECT_LT((v - v_fd).norm(), 1e-5 * (1 + v.norm())) << t;
    EXPECT_LT((w - w_fd).norm(), 1e-5 * (1 + w.norm())) << t;
    // A point on the cup moves with v + w x r.
    const Eigen::Vector3d x = motion.Pose(t) * Eigen::Vector3d(0.03, 0.0, 0.1);
    const Eigen::Vector3d x_fd = ((b * Eigen::Vector3d(0.03, 0.0, 0.1)) - (a * Eigen::Vector3d(0.03, 0.0, 0.1))) / (2 * h);
    EXPECT_LT((motion.PointVelocity(t, x) - x_fd).norm(), 1e-5) << t;
  }
  // Held after the end: at rest.
  Eigen::Vector3d v, w;
  motion.Twist(5.0, &v, &w);
  EXPECT_EQ(v.norm() + w.norm(), 0.0);
}

TEST(ValidationTest, APlanForAnotherSceneIsRefusedNamingWhatDiffers) {
  const Scene s = LoadSceneFile(DataDir() / "scenes" / "demo.yaml");
  LoadedPlan plan = WristPlan(s);
  EXPECT_NO_THROW(CheckPlanMatchesScene(s, plan, "plan.json"));
  plan.scene_check = SceneCheckJson(s);
  EXPECT_NO_THROW(CheckPlanMatchesScene(s, plan, "plan.json"));
  auto message = [&](const LoadedPlan& p) {
    try {
      CheckPlanMatchesScene(s, p, "plan.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  {
    LoadedPlan p = plan;
    p.joint_names[2] = "elbow";
    EXPECT_NE(message(p).find("plan.json: joint_names: expected the scene's joints"), std::string::npos) << message(p);
  }
  {
    LoadedPlan p = plan;
    p.positions_rad[0][3] += 0.1;
    EXPECT_NE(message(p).find("plan.json: positions_rad[0]: expected the scene's start_joints"), std::string::npos)
        << message(p);
  }
  {
    Scene moved = s;
    moved.target.pose.xyz.x() += 0.05;
    LoadedPlan p = plan;
    p.scene_check = SceneCheckJson(moved);
    EXPECT_NE(message(p).find("plan.json: scene_check.target: the plan was made for a scene whose target differs"),
              std::string::npos)
        << message(p);
  }
  {
    Scene other = s;
    other.obstacles[0].size.z() += 0.1;
    LoadedPlan p = plan;
    p.scene_check = SceneCheckJson(other);
    EXPECT_NE(message(p).find("scene_check.obstacles"), std::string::npos) << message(p);
  }
  {
    LoadedPlan p = plan;
    p.fill_m3 *= 0.5;
    EXPECT_NE(message(p).find("plan.json: fill_m3: expected the scene's fill 300 ml"), std::string::npos)
        << message(p);
  }
}

TEST(ValidationTest, OptionsOutOfRangeNameTheField) {
  auto message = [](const ValidationOptions& o) {
    try {
      o.Validate();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  ValidationOptions o;
  EXPECT_EQ(message(o), "no error");
  o.dx_m = std::nan("");
  EXPECT_EQ(message(o), "validation: dx_m: expected a cell size in [0.001, 0.05] m, found nan");
  o = {};
  o.settle_s = std::numeric_limits<double>::infinity();
  EXPECT_EQ(message(o).rfind("validation: settle_s: expected a time in [0, 30] s", 0), 0u) << message(o);
  o = {};
  o.max_settle_s = 1.0;
  EXPECT_EQ(message(o).rfind("validation: max_settle_s: expected a time in [settle_s, 60] s", 0), 0u) << message(o);
}

// The whole replay on a coarse grid: the cup is lifted and tilted by its wrist (no target
// under it), so where the liquid goes is known: out of the cup onto the table.
TEST(ValidationTest, AReplayAccountsForEveryParticleAndComparesVolumes) {
  const Scene s = LoadSceneFile(DataDir() / "scenes" / "demo.yaml");
  LoadedPlan plan = WristPlan(s, 11, 2.0);
  plan.predicted_times_s = plan.times_s;
  for (std::size_t i = 0; i < plan.times_s.size(); ++i) plan.predicted_volume_m3.push_back(s.source.fill_volume_m3);
  ValidationOptions o;
  o.dx_m = 0.012;
  o.settle_s = 0.2;
  o.max_settle_s = 0.4;
  int calls = 0;
  const ValidationReport r = ValidatePlan(s, plan, o, [&](const fluid::StepReport&, double) {
    ++calls;
    return true;
  });
  EXPECT_GT(calls, 10);
  EXPECT_GT(r.particles_total, 100);
  EXPECT_NEAR(r.fraction_in_target + r.fraction_in_source + r.fraction_spilled + r.fraction_in_flight, 1.0, 1e-12);
  double spilled = 0;
  for (const auto& site : r.spilled) spilled += site.fraction;
  EXPECT_NEAR(spilled, r.fraction_spilled, 1e-12);
  EXPECT_GE(r.quality(), 0.0);
  EXPECT_LE(r.quality(), 1.0);
  EXPECT_GE(r.simulated_seconds, 2.2 - 1e-9);
  EXPECT_LE(r.simulated_seconds, 2.4 + 1e-9);
  ASSERT_GT(r.series.size(), 50u);
  EXPECT_NEAR(r.series.front().simulated_in_source, 1.0, 1e-12);
  // The prediction (nothing poured) is compared over its horizon and absent past it.
  EXPECT_FALSE(std::isnan(r.series.front().predicted_in_source));
  EXPECT_TRUE(std::isnan(r.series.back().predicted_in_source));
  double worst = 0;
  for (const auto& x : r.series)
    if (!std::isnan(x.predicted_in_source)) worst = std::max(worst, std::abs(x.simulated_in_source - x.predicted_in_source));
  EXPECT_DOUBLE_EQ(r.max_volume_error, worst);
  const auto j = ValidationToJson(r, "scene.yaml", "plan.json");
  EXPECT_EQ(j["format"], kValidationFormat);
  EXPECT_EQ(j["series"]["times_s"].size(), r.series.size());
  EXPECT_DOUBLE_EQ(j["quality"].get<double>(), r.quality());
}

}  // namespace
}  // namespace pourplan::scene
