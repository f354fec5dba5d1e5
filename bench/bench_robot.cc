// Robot kinematics and collision distances for a 100-waypoint trajectory on the demo scene.
// Targets (issue: Robot model): the full distance sweep in <= 5 ms on one core.
// Run: make bench  (writes bench/results/robot.json)

#include <benchmark/benchmark.h>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "pourplan/robot/collision.h"
#include "pourplan/robot/kinematics.h"
#include "pourplan/scene/container_file.h"
#include "pourplan/scene/scene_world.h"

namespace {
using namespace pourplan;

const scene::Scene& Demo() {
  static const scene::Scene s = scene::LoadSceneFile(scene::DataDir() / "scenes" / "demo.yaml");
  return s;
}

// 100 waypoints from the start pose towards a tilted pour pose.
std::vector<Eigen::VectorXd> Waypoints() {
  const auto& s = Demo();
  const Eigen::VectorXd a = Eigen::Map<const Eigen::VectorXd>(s.robot.start_joints.data(), 7);
  Eigen::VectorXd b = a;
  b[0] += 0.5;
  b[6] += 1.5;
  b[5] -= 0.3;
  std::vector<Eigen::VectorXd> w;
  for (int i = 0; i < 100; ++i) w.push_back(a + (b - a) * (i / 99.0));
  return w;
}

void BM_FkAndJacobians100(benchmark::State& state) {
  const auto& s = Demo();
  const auto& m = *s.robot.model;
  const auto w = Waypoints();
  const int ee = m.LinkIndex(s.robot.end_effector_link);
  robot::KinematicsData d;
  for (auto _ : state) {
    for (const auto& q : w) {
      robot::ForwardKinematics(m, q, d);
      for (int l = 0; l < static_cast<int>(m.links().size()); ++l) {
        benchmark::DoNotOptimize(robot::PointJacobian(m, d, l, d.link_poses[l].translation()));
      }
      benchmark::DoNotOptimize(robot::ComputeContainerTilt(m, d, ee, s.source.grasp.ToIsometry()));
    }
  }
  state.counters["waypoints"] = 100;
}
BENCHMARK(BM_FkAndJacobians100)->Unit(benchmark::kMicrosecond);

// The same chain's tip pose and tip Jacobian: ours against KDL's solvers, side by side.
void BM_TipFkJacobian100_Pourplan(benchmark::State& state) {
  const auto& m = *Demo().robot.model;
  const auto w = Waypoints();
  robot::KinematicsData d;
  for (auto _ : state) {
    for (const auto& q : w) {
      robot::ForwardKinematics(m, q, d);
      benchmark::DoNotOptimize(
          robot::PointJacobian(m, d, m.tip_link(), d.link_poses[m.tip_link()].translation()));
    }
  }
}
BENCHMARK(BM_TipFkJacobian100_Pourplan)->Unit(benchmark::kMicrosecond);

void BM_TipFkJacobian100_Kdl(benchmark::State& state) {
  const auto& m = *Demo().robot.model;
  KDL::Chain chain;
  for (int k : m.AncestorJoints(m.tip_link())) {
    const auto& j = m.joints()[static_cast<std::size_t>(k)];
    const auto& o = j.origin;
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None),
                                  KDL::Frame(KDL::Rotation(o(0, 0), o(0, 1), o(0, 2), o(1, 0), o(1, 1),
                                                           o(1, 2), o(2, 0), o(2, 1), o(2, 2)),
                                             KDL::Vector(o(0, 3), o(1, 3), o(2, 3)))));
    if (j.type != robot::JointType::kFixed) {
      chain.addSegment(KDL::Segment(KDL::Joint(
          KDL::Vector::Zero(), KDL::Vector(j.axis.x(), j.axis.y(), j.axis.z()), KDL::Joint::RotAxis)));
    }
  }
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  const auto w = Waypoints();
  KDL::JntArray q(7);
  KDL::Frame f;
  KDL::Jacobian jj(7);
  for (auto _ : state) {
    for (const auto& wq : w) {
      for (unsigned i = 0; i < 7; ++i) q(i) = wq[i];
      fk.JntToCart(q, f);
      jac.JntToJac(q, jj);
      benchmark::DoNotOptimize(jj.data);
    }
  }
}
BENCHMARK(BM_TipFkJacobian100_Kdl)->Unit(benchmark::kMicrosecond);

// Every robot body (8 links' capsules and the held cup) against every obstacle (table, block,
// target bowl), 100 waypoints, with the planner's cutoff.
void BM_DistanceSweep100(benchmark::State& state) {
  const auto& s = Demo();
  const auto& m = *s.robot.model;
  const robot::RobotCollision bodies = scene::BuildRobotCollision(s);
  const robot::CollisionWorld world = scene::BuildCollisionWorld(s);
  const auto w = Waypoints();
  robot::KinematicsData d;
  robot::DistanceOptions o;
  o.cutoff = static_cast<double>(state.range(0)) / 100.0;
  std::size_t pairs = 0;
  for (auto _ : state) {
    pairs = 0;
    for (const auto& q : w) {
      robot::ForwardKinematics(m, q, d, scene::RobotBasePose(s));
      const auto r = robot::ComputeDistances(bodies, d, world, o);
      pairs += r.size();
      for (const auto& c : r) benchmark::DoNotOptimize(robot::DistanceGradient(m, bodies, d, c));
    }
  }
  state.counters["pairs_reported"] = static_cast<double>(pairs);
  state.counters["pairs_total"] = 100.0 * bodies.size() * world.size();
}
BENCHMARK(BM_DistanceSweep100)->Arg(5)->Arg(10)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
