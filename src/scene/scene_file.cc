#include <cmath>
#include <sstream>

#include "pourplan/common/error.h"
#include "pourplan/common/format.h"
#include "pourplan/fluid/simulator.h"
#include "pourplan/robot/collision.h"
#include "pourplan/scene/container_file.h"
#include "pourplan/scene/scene.h"
#include "yaml_reader.h"

namespace pourplan::scene {
namespace fs = std::filesystem;
namespace {

Pose ReadPose(const YamlReader& in, const YAML::Node& node, const std::string& key) {
  in.ExpectMap(node, key, {"xyz", "rpy"});
  Pose pose;
  const auto xyz = in.Numbers(in.Require(node, key, "xyz"), key + ".xyz", 3);
  pose.xyz = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  if (node["rpy"]) {
    const auto rpy = in.Numbers(node["rpy"], key + ".rpy", 3);
    pose.rpy = Eigen::Vector3d(rpy[0], rpy[1], rpy[2]);
  }
  return pose;
}

double Positive(const YamlReader& in, const YAML::Node& node, const std::string& key, const char* unit) {
  const double v = in.Number(node, key);
  if (!(v > 0.0))
    in.Fail(node, key, std::string("expected a value > 0 ") + unit + ", found " + FormatNumber(v));
  return v;
}

fs::path ExistingFile(const YamlReader& in, const YAML::Node& node, const std::string& key) {
  const fs::path p = in.ResolvePath(in.String(node, key));
  std::error_code ec;
  if (!fs::is_regular_file(p, ec))
    in.Fail(node, key, "expected an existing file, found no file at '" + p.string() + "'");
  return p;
}

// A container reference: a path relative to the scene file, or a built-in name.
fs::path ContainerPath(const YamlReader& in, const YAML::Node& node, const std::string& key) {
  const std::string written = in.String(node, key);
  const fs::path p = in.ResolvePath(written);
  std::error_code ec;
  if (fs::is_regular_file(p, ec)) return p;
  const fs::path builtin = DataDir() / "containers" / (written + ".yaml");
  if (written.find('/') == std::string::npos && fs::is_regular_file(builtin, ec)) return builtin;
  in.Fail(node, key, "expected a container file or a built-in container name, found '" + written + "'");
}

geometry::Container LoadReferencedContainer(const fs::path& file) {
  return LoadContainerFile(file);  // its own errors name its own file and line
}

RobotSpec ReadRobot(const YamlReader& in, const YAML::Node& node) {
  in.ExpectMap(node, "robot", {"urdf", "base_link", "end_effector", "base_pose", "start_joints"});
  RobotSpec r;
  r.urdf = ExistingFile(in, in.Require(node, "robot", "urdf"), "robot.urdf");
  r.base_link = in.String(in.Require(node, "robot", "base_link"), "robot.base_link");
  r.end_effector_link = in.String(in.Require(node, "robot", "end_effector"), "robot.end_effector");
  if (node["base_pose"]) r.base_pose = ReadPose(in, node["base_pose"], "robot.base_pose");
  r.start_joints = in.Numbers(in.Require(node, "robot", "start_joints"), "robot.start_joints");
  if (r.start_joints.empty())
    in.Fail(node["start_joints"], "robot.start_joints", "expected one value per joint, found an empty list");
  try {
    r.model = robot::RobotModel::FromUrdfFile(r.urdf, r.base_link, r.end_effector_link);
  } catch (const InputError& e) {
    in.Fail(node, "robot", e.what());
  }
  try {
    r.model->CheckConfiguration(Eigen::Map<const Eigen::VectorXd>(
                                    r.start_joints.data(), static_cast<Eigen::Index>(r.start_joints.size())),
                                "robot.start_joints");
  } catch (const InputError& e) {
    const std::string m = e.what();
    in.Fail(node["start_joints"], "robot.start_joints", m.substr(m.find(": ") + 2));
  }
  return r;
}

SourceSpec ReadSource(const YamlReader& in, const YAML::Node& node) {
  in.ExpectMap(node, "source", {"container", "grasp", "fill"});
  SourceSpec s;
  s.container_file = ContainerPath(in, in.Require(node, "source", "container"), "source.container");
  s.container = LoadReferencedContainer(s.container_file);
  s.grasp = ReadPose(in, in.Require(node, "source", "grasp"), "source.grasp");
  const YAML::Node fill = in.Require(node, "source", "fill");
  in.ExpectMap(fill, "source.fill", {"fraction", "millilitres"});
  const double capacity = s.container->bounding_volume();
  if (fill["fraction"] && fill["millilitres"]) {
    in.Fail(fill, "source.fill", "expected one of 'fraction' or 'millilitres', found both");
  }
  if (fill["fraction"]) {
    const double f = in.Number(fill["fraction"], "source.fill.fraction");
    if (!(f > 0.0 && f <= 1.0))
      in.Fail(fill["fraction"], "source.fill.fraction",
              "expected a fraction in (0, 1], found " + FormatNumber(f));
    s.fill_volume_m3 = f * capacity;
  } else if (fill["millilitres"]) {
    const double ml = in.Number(fill["millilitres"], "source.fill.millilitres");
    if (!(ml > 0.0))
      in.Fail(fill["millilitres"], "source.fill.millilitres",
              "expected a volume > 0 ml, found " + FormatNumber(ml));
    if (ml * 1e-6 > capacity * (1 + 1e-12)) {
      in.Fail(fill["millilitres"], "source.fill.millilitres",
              "expected at most the container's volume " + FormatNumber(capacity * 1e6) + " ml, found " +
                  FormatNumber(ml) + " ml");
    }
    s.fill_volume_m3 = ml * 1e-6;
  } else {
    in.Fail(fill, "source.fill", "expected 'fraction' or 'millilitres', found neither");
  }
  return s;
}

TargetSpec ReadTarget(const YamlReader& in, const YAML::Node& node) {
  in.ExpectMap(node, "target", {"container", "pose"});
  TargetSpec t;
  t.container_file = ContainerPath(in, in.Require(node, "target", "container"), "target.container");
  t.container = LoadReferencedContainer(t.container_file);
  t.pose = ReadPose(in, in.Require(node, "target", "pose"), "target.pose");
  return t;
}

LiquidSpec ReadLiquid(const YamlReader& in, const YAML::Node& node) {
  in.ExpectMap(node, "liquid", {"density", "viscosity", "model"});
  LiquidSpec l;
  // The simulator's own ranges, checked here so that the error names the file and line.
  const YAML::Node rho = in.Require(node, "liquid", "density");
  l.density = Positive(in, rho, "liquid.density", "kg/m^3");
  if (!(l.density <= fluid::kMaxLiquidDensity))
    in.Fail(rho, "liquid.density",
            "expected a density in (0, " + FormatNumber(fluid::kMaxLiquidDensity) + "] kg/m^3, found " +
                FormatNumber(l.density));
  const YAML::Node mu = in.Require(node, "liquid", "viscosity");
  l.viscosity = Positive(in, mu, "liquid.viscosity", "Pa s");
  if (!(l.viscosity <= fluid::kMaxLiquidViscosity))
    in.Fail(mu, "liquid.viscosity",
            "expected a dynamic viscosity in (0, " + FormatNumber(fluid::kMaxLiquidViscosity) +
                "] Pa s, found " + FormatNumber(l.viscosity));
  if (node["model"]) l.model = ExistingFile(in, node["model"], "liquid.model");
  return l;
}

TableSpec ReadTable(const YamlReader& in, const YAML::Node& node) {
  in.ExpectMap(node, "table", {"height", "center", "size"});
  TableSpec t;
  t.height = in.Number(in.Require(node, "table", "height"), "table.height");
  if (node["center"]) {
    const auto c = in.Numbers(node["center"], "table.center", 2);
    t.center = Eigen::Vector2d(c[0], c[1]);
  }
  if (node["size"]) {
    const auto s = in.Numbers(node["size"], "table.size", 2);
    if (!(s[0] > 0 && s[1] > 0)) in.Fail(node["size"], "table.size", "expected two extents > 0 m");
    t.size = Eigen::Vector2d(s[0], s[1]);
  }
  return t;
}

Obstacle ReadObstacle(const YamlReader& in, const YAML::Node& node, const std::string& key) {
  in.ExpectMap(node, key, {"name", "type", "size", "radius", "length", "vertices", "pose"});
  Obstacle o;
  o.name = node["name"] ? in.String(node["name"], key + ".name") : key;
  const YAML::Node type = in.Require(node, key, "type");
  const std::string t = in.String(type, key + ".type");
  auto forbid = [&](const char* field) {
    if (node[field]) in.Fail(node[field], key + "." + field, "not used by a " + t + " obstacle");
  };
  if (t == "box") {
    o.type = ObstacleType::kBox;
    const auto s = in.Numbers(in.Require(node, key, "size"), key + ".size", 3);
    if (!(s[0] > 0 && s[1] > 0 && s[2] > 0))
      in.Fail(node["size"], key + ".size", "expected three extents > 0 m");
    o.size = Eigen::Vector3d(s[0], s[1], s[2]);
    forbid("radius");
    forbid("length");
  } else if (t == "cylinder" || t == "capsule") {
    o.type = t == "cylinder" ? ObstacleType::kCylinder : ObstacleType::kCapsule;
    o.radius = Positive(in, in.Require(node, key, "radius"), key + ".radius", "m");
    o.length = Positive(in, in.Require(node, key, "length"), key + ".length", "m");
    forbid("size");
  } else if (t == "sphere") {
    o.type = ObstacleType::kSphere;
    o.radius = Positive(in, in.Require(node, key, "radius"), key + ".radius", "m");
    forbid("size");
    forbid("length");
  } else if (t == "convex") {
    o.type = ObstacleType::kConvex;
    const YAML::Node vs = in.Require(node, key, "vertices");
    if (!vs.IsSequence()) in.Fail(vs, key + ".vertices", "expected a list of [x, y, z] points");
    for (std::size_t i = 0; i < vs.size(); ++i) {
      const auto v = in.Numbers(vs[i], key + ".vertices[" + std::to_string(i) + "]", 3);
      o.vertices.emplace_back(v[0], v[1], v[2]);
    }
    try {
      (void)robot::ShapeSpec::ConvexHull(o.vertices);
    } catch (const InputError& e) {
      const std::string m = e.what();
      in.Fail(vs, key + ".vertices", m.substr(m.find(": ") + 2));
    }
    forbid("size");
    forbid("radius");
    forbid("length");
  } else {
    in.Fail(type, key + ".type", "expected one of box, cylinder, sphere, capsule, convex, found '" + t + "'");
  }
  o.pose = ReadPose(in, in.Require(node, key, "pose"), key + ".pose");
  return o;
}

PlannerSpec ReadPlanner(const YamlReader& in, const YAML::Node& node) {
  in.ExpectMap(node, "planner",
               {"waypoints", "duration_s", "theta_final_deg", "collision_margin_m", "collision_penalty",
                "max_iterations", "goal", "pour", "seeds", "collision_substeps", "stream_clearance",
                "stream_weighting", "joint_weights", "smoothness_weight", "stream_weight", "goal_weight",
                "seed_policy", "hold_after_s"});
  PlannerSpec p;
  if (node["waypoints"]) {
    p.waypoints = in.Integer(node["waypoints"], "planner.waypoints");
    if (p.waypoints < 3)
      in.Fail(node["waypoints"], "planner.waypoints",
              "expected at least 3, found " + std::to_string(p.waypoints));
  }
  if (node["duration_s"]) p.duration_s = Positive(in, node["duration_s"], "planner.duration_s", "s");
  if (node["theta_final_deg"]) {
    p.theta_final_deg = in.Number(node["theta_final_deg"], "planner.theta_final_deg");
    if (!(p.theta_final_deg >= 0 && p.theta_final_deg <= 180)) {
      in.Fail(node["theta_final_deg"], "planner.theta_final_deg",
              "expected an angle in [0, 180] degrees, found " + FormatNumber(p.theta_final_deg));
    }
  }
  if (node["collision_margin_m"]) {
    p.collision_margin_m = in.Number(node["collision_margin_m"], "planner.collision_margin_m");
    if (p.collision_margin_m < 0)
      in.Fail(node["collision_margin_m"], "planner.collision_margin_m",
              "expected a margin >= 0 m, found " + FormatNumber(p.collision_margin_m));
  }
  if (node["collision_penalty"]) {
    const std::string s = in.String(node["collision_penalty"], "planner.collision_penalty");
    if (s == "l1") {
      p.collision_penalty = CollisionPenalty::kL1;
    } else if (s == "augmented_lagrangian") {
      p.collision_penalty = CollisionPenalty::kAugmentedLagrangian;
    } else {
      in.Fail(node["collision_penalty"], "planner.collision_penalty",
              "expected l1 or augmented_lagrangian, found '" + s + "'");
    }
  }
  if (node["max_iterations"]) {
    p.max_iterations = in.Integer(node["max_iterations"], "planner.max_iterations");
    if (p.max_iterations < 1 || p.max_iterations > 100000)
      in.Fail(node["max_iterations"], "planner.max_iterations",
              "expected an integer in [1, 100000], found " + std::to_string(p.max_iterations));
  }
  if (node["goal"]) {
    const std::string g = in.String(node["goal"], "planner.goal");
    if (g == "paper") {
      p.goal = PlannerGoal::kPaper;
    } else if (g == "amount") {
      p.goal = PlannerGoal::kAmount;
    } else {
      in.Fail(node["goal"], "planner.goal", "expected paper or amount, found '" + g + "'");
    }
  }
  if (node["pour"]) {
    const YAML::Node pour = node["pour"];
    in.ExpectMap(pour, "planner.pour", {"millilitres", "fraction"});
    if (pour["millilitres"] && pour["fraction"])
      in.Fail(pour, "planner.pour", "expected one of millilitres or fraction, found both");
    if (pour["millilitres"]) {
      p.pour_m3 = Positive(in, pour["millilitres"], "planner.pour.millilitres", "ml") * 1e-6;
    } else if (pour["fraction"]) {
      const double f = in.Number(pour["fraction"], "planner.pour.fraction");
      if (!(f > 0 && f < 1))
        in.Fail(pour["fraction"], "planner.pour.fraction",
                "expected a share of the fill in (0, 1), found " + FormatNumber(f));
      p.pour_m3 = -f;  // resolved against the fill by the caller (negative: a fraction)
    } else {
      in.Fail(pour, "planner.pour", "expected millilitres or fraction");
    }
  }
  if (p.goal == PlannerGoal::kAmount && !node["pour"])
    in.Fail(node, "planner.pour", "expected {millilitres: X} or {fraction: f} with goal: amount");
  if (p.goal != PlannerGoal::kAmount && node["pour"])
    in.Fail(node["pour"], "planner.pour", "expected only with goal: amount");
  auto integer_in = [&](const char* key, int lo, int hi, int* out) {
    if (!node[key]) return;
    const std::string full = std::string("planner.") + key;
    *out = in.Integer(node[key], full);
    if (*out < lo || *out > hi)
      in.Fail(node[key], full,
              "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], found " +
                  std::to_string(*out));
  };
  integer_in("seeds", 1, 6, &p.seeds);
  integer_in("collision_substeps", 0, 20, &p.collision_substeps);
  if (node["stream_clearance"]) {
    const YAML::Node b = node["stream_clearance"];
    bool value = false;
    if (!b.IsScalar() || !YAML::convert<bool>::decode(b, value))
      in.Fail(b, "planner.stream_clearance", "expected true or false");
    p.stream_clearance = value;
  }
  if (node["seed_policy"]) {
    const std::string w = in.String(node["seed_policy"], "planner.seed_policy");
    if (w != "first_good" && w != "best")
      in.Fail(node["seed_policy"], "planner.seed_policy", "expected first_good or best, found '" + w + "'");
    p.all_seeds = w == "best";
  }
  if (node["stream_weighting"]) {
    const std::string w = in.String(node["stream_weighting"], "planner.stream_weighting");
    if (w != "area" && w != "volume")
      in.Fail(node["stream_weighting"], "planner.stream_weighting",
              "expected area or volume, found '" + w + "'");
    p.weight_by_volume = w == "volume";
  }
  if (node["joint_weights"]) {
    p.joint_weights = in.Numbers(node["joint_weights"], "planner.joint_weights");
    for (double w : p.joint_weights)
      if (!(w >= 0) || !std::isfinite(w))
        in.Fail(node["joint_weights"], "planner.joint_weights",
                "expected weights >= 0, found " + FormatNumber(w));
  }
  auto weight = [&](const char* key, std::optional<double>* out) {
    if (!node[key]) return;
    const std::string full = std::string("planner.") + key;
    const double w = in.Number(node[key], full);
    if (!(w >= 0) || !std::isfinite(w) || w > 1e12)
      in.Fail(node[key], full, "expected a weight in [0, 1e12], found " + FormatNumber(w));
    *out = w;
  };
  if (node["hold_after_s"]) {
    const double h = in.Number(node["hold_after_s"], "planner.hold_after_s");
    if (!(h >= 0 && h <= 60))
      in.Fail(node["hold_after_s"], "planner.hold_after_s",
              "expected a time in [0, 60] s, found " + FormatNumber(h));
    p.hold_after_s = h;
  }
  weight("smoothness_weight", &p.smoothness_weight);
  weight("stream_weight", &p.stream_weight);
  weight("goal_weight", &p.goal_weight);
  return p;
}

ValidationSpec ReadValidation(const YamlReader& in, const YAML::Node& node) {
  in.ExpectMap(node, "validation", {"dx_m", "settle_s"});
  ValidationSpec v;
  if (node["dx_m"]) v.dx_m = Positive(in, node["dx_m"], "validation.dx_m", "m");
  if (node["settle_s"]) {
    v.settle_s = in.Number(node["settle_s"], "validation.settle_s");
    if (v.settle_s < 0)
      in.Fail(node["settle_s"], "validation.settle_s",
              "expected a time >= 0 s, found " + FormatNumber(v.settle_s));
  }
  return v;
}

}  // namespace

const char* ToString(ObstacleType type) {
  switch (type) {
    case ObstacleType::kBox: return "box";
    case ObstacleType::kCylinder: return "cylinder";
    case ObstacleType::kSphere: return "sphere";
    case ObstacleType::kCapsule: return "capsule";
    case ObstacleType::kConvex: return "convex";
  }
  return "unknown";
}

const char* ToString(CollisionPenalty penalty) {
  return penalty == CollisionPenalty::kL1 ? "l1" : "augmented_lagrangian";
}

Eigen::Isometry3d Pose::ToIsometry() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = xyz;
  return t;
}

Scene LoadSceneFile(const fs::path& path) {
  const YamlReader in(path);
  const YAML::Node& root = in.root();
  in.ExpectMap(root, "",
               {"version", "name", "robot", "source", "target", "liquid", "table", "obstacles", "planner",
                "validation"});
  Scene s;
  s.file = path;
  const YAML::Node version = in.Require(root, "", "version");
  s.version = in.Integer(version, "version");
  if (s.version != kSceneSchemaVersion) {
    in.Fail(version, "version",
            "expected " + std::to_string(kSceneSchemaVersion) + ", found " + std::to_string(s.version));
  }
  s.name = root["name"] ? in.String(root["name"], "name") : path.stem().string();
  s.robot = ReadRobot(in, in.Require(root, "", "robot"));
  s.source = ReadSource(in, in.Require(root, "", "source"));
  s.target = ReadTarget(in, in.Require(root, "", "target"));
  s.liquid = ReadLiquid(in, in.Require(root, "", "liquid"));
  if (root["table"]) s.table = ReadTable(in, root["table"]);
  if (root["obstacles"]) {
    const YAML::Node list = root["obstacles"];
    if (!list.IsSequence()) in.Fail(list, "obstacles", "expected a list of obstacles");
    for (std::size_t i = 0; i < list.size(); ++i) {
      s.obstacles.push_back(ReadObstacle(in, list[i], "obstacles[" + std::to_string(i) + "]"));
    }
  }
  if (root["planner"]) {
    const YAML::Node node = root["planner"];
    s.planner = ReadPlanner(in, node);
    auto& p = s.planner;
    if (p.pour_m3 < 0) p.pour_m3 = -p.pour_m3 * s.source.fill_volume_m3;
    if (p.goal == PlannerGoal::kAmount && !(p.pour_m3 < s.source.fill_volume_m3)) {
      in.Fail(node["pour"], "planner.pour",
              "expected less than the fill (" + FormatNumber(s.source.fill_volume_m3 * 1e6) + " ml), found " +
                  FormatNumber(p.pour_m3 * 1e6) + " ml");
    }
    if (!p.joint_weights.empty() && p.joint_weights.size() != s.robot.start_joints.size()) {
      in.Fail(node["joint_weights"], "planner.joint_weights",
              "expected one weight per joint (" + std::to_string(s.robot.start_joints.size()) + "), found " +
                  std::to_string(p.joint_weights.size()));
    }
  }
  if (root["validation"]) s.validation = ReadValidation(in, root["validation"]);
  return s;
}

}  // namespace pourplan::scene
