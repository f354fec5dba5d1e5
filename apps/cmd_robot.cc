// pourplan robot info | fk

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "pourplan/common/error.h"
#include "pourplan/robot/kinematics.h"
#include "pourplan/robot/robot_model.h"

namespace pourplan::apps {
namespace {

struct RobotArgs {
  std::string urdf;
  std::string base_link;
  std::string tip_link;
  std::string joints;
};

robot::RobotModel Load(const RobotArgs& a) {
  std::string base = a.base_link, tip = a.tip_link;
  if (base.empty() || tip.empty()) {
    const auto ends = robot::DefaultChainEnds(a.urdf);
    if (base.empty()) base = ends.first;
    if (tip.empty()) tip = ends.second;
  }
  return robot::RobotModel::FromUrdfFile(a.urdf, base, tip);
}

const char* ShapeName(robot::CollisionShape::Type t) {
  switch (t) {
    case robot::CollisionShape::Type::kSphere: return "sphere";
    case robot::CollisionShape::Type::kBox: return "box";
    case robot::CollisionShape::Type::kCylinder: return "cylinder";
    case robot::CollisionShape::Type::kCapsule: return "capsule";
  }
  return "?";
}

int RunInfo(const RobotArgs& a) {
  const robot::RobotModel m = Load(a);
  std::printf("robot '%s': %d degrees of freedom, chain %s -> %s\n", m.name().c_str(), m.num_dofs(),
              m.links()[static_cast<std::size_t>(m.base_link())].name.c_str(),
              m.links()[static_cast<std::size_t>(m.tip_link())].name.c_str());
  std::printf("%-4s %-22s %-10s %12s %12s %12s\n", "dof", "joint", "type", "lower", "upper", "velocity");
  for (int i = 0; i < m.num_dofs(); ++i) {
    const robot::Joint& j = m.joints()[static_cast<std::size_t>(m.dof_joints()[static_cast<std::size_t>(i)])];
    std::printf("%-4d %-22s %-10s %12.4f %12.4f %12.4f\n", i, j.name.c_str(), robot::ToString(j.type),
                j.lower, j.upper, j.velocity);
  }
  std::printf("links (%zu):\n", m.links().size());
  for (const auto& l : m.links()) {
    std::string shapes;
    for (const auto& s : l.shapes) shapes += std::string(shapes.empty() ? "" : ", ") + ShapeName(s.type);
    std::printf("  %-22s %s\n", l.name.c_str(), shapes.empty() ? "(no collision shapes)" : shapes.c_str());
  }
  return kExitOk;
}

Eigen::VectorXd ParseJoints(const std::string& text, const robot::RobotModel& m) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(v)) {
      throw InputError("--joints: expected comma-separated numbers [rad or m], found '" + item + "'");
    }
    values.push_back(v);
  }
  Eigen::VectorXd q = Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  m.CheckConfiguration(q, "--joints");
  return q;
}

int RunFk(const RobotArgs& a) {
  const robot::RobotModel m = Load(a);
  const Eigen::VectorXd q = ParseJoints(a.joints, m);
  robot::KinematicsData d;
  robot::ForwardKinematics(m, q, d);
  nlohmann::ordered_json links = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < m.links().size(); ++i) {
    const Eigen::Vector3d p = d.link_poses[i].translation();
    const Eigen::Quaterniond r(d.link_poses[i].linear());
    links[m.links()[i].name] = {{"position", {p.x(), p.y(), p.z()}},
                                {"quaternion", {r.w(), r.x(), r.y(), r.z()}}};
  }
  nlohmann::ordered_json out;
  out["links"] = links;
  std::printf("%s\n", out.dump().c_str());
  return kExitOk;
}

void AddCommon(CLI::App* sub, RobotArgs* a) {
  sub->add_option("urdf", a->urdf, "URDF file of the arm")->required();
  sub->add_option("--base-link", a->base_link, "First link of the chain [default: the URDF's root]");
  sub->add_option("--tip-link", a->tip_link, "Last link of the chain [default: the only leaf link]");
}

}  // namespace

void RegisterRobot(CLI::App& app, Action* action) {
  CLI::App* robot = app.add_subcommand("robot", "Inspect a URDF arm: joints, limits, forward kinematics");
  robot->require_subcommand(1);
  auto info_args = std::make_shared<RobotArgs>();
  CLI::App* info = robot->add_subcommand("info", "Print the chain, joint limits and collision shapes");
  AddCommon(info, info_args.get());
  info->callback([action, info_args] { *action = [info_args] { return RunInfo(*info_args); }; });
  auto fk_args = std::make_shared<RobotArgs>();
  CLI::App* fk = robot->add_subcommand("fk", "Print every link's pose in the base frame as JSON");
  AddCommon(fk, fk_args.get());
  fk->add_option("--joints", fk_args->joints, "Joint values q1,q2,... [rad or m], one per degree of freedom")
      ->required();
  fk->callback([action, fk_args] { *action = [fk_args] { return RunFk(*fk_args); }; });
}

}  // namespace pourplan::apps
