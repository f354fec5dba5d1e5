#include "pourplan/robot/robot_model.h"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>

#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/format.h"

namespace pourplan::robot {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The largest collision shape, and the farthest one from its link [m]: a robot arm's scale.
constexpr double kMaxShapeSize = 10.0;

// Collects urdfdom's console_bridge errors so they can go into one exception message
// instead of being printed to the terminal.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error_.empty()) first_error_ = text;
  }
  std::string first_error_;
};

// TinyXML and urdfdom recurse once per level of nesting: 100 000 nested elements overflowed
// the stack. A URDF nests links in a robot, and geometry a few levels below that.
constexpr int kMaxUrdfDepth = 64;
constexpr std::size_t kMaxUrdfBytes = std::size_t{64} << 20;

// Throws InputError at the first element nested deeper than kMaxUrdfDepth (a scan of the
// tags: comments, CDATA, declarations and quoted attribute values are skipped).
void CheckUrdfNesting(const std::string& xml, const std::string& source) {
  if (xml.size() > kMaxUrdfBytes) {
    throw InputError(source + ": expected a URDF of at most " + std::to_string(kMaxUrdfBytes >> 20) +
                     " MB, found " + std::to_string(xml.size()) + " bytes");
  }
  // TinyXML 2.6 trusts UTF-8 lead bytes: a stray or truncated multi-byte sequence made it read
  // past the end of its buffer (ASan, found by fuzz_urdf). The text must be UTF-8 without NUL.
  {
    int at_line = 1;
    for (std::size_t k = 0; k < xml.size();) {
      const auto b = static_cast<unsigned char>(xml[k]);
      if (b == '\n') ++at_line;
      const int len = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xe ? 3 : (b >> 3) == 0x1e ? 4 : 0;
      bool ok = b != 0 && len > 0 && k + static_cast<std::size_t>(len) <= xml.size();
      for (int c = 1; ok && c < len; ++c)
        ok = (static_cast<unsigned char>(xml[k + static_cast<std::size_t>(c)]) >> 6) == 0x2;
      if (!ok) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "0x%02x", b);
        throw InputError(source + ":" + std::to_string(at_line) + ": expected UTF-8 text, found byte " + buf +
                         (b == 0 ? std::string(" (NUL)") : std::string()));
      }
      k += static_cast<std::size_t>(len);
    }
  }
  int depth = 0, line = 1;
  const std::size_t n = xml.size();
  auto skip_to = [&](std::size_t from, const char* end) {
    const std::size_t at = xml.find(end, from);
    const std::size_t stop = at == std::string::npos ? n : at + std::strlen(end);
    line += static_cast<int>(std::count(xml.begin() + static_cast<std::ptrdiff_t>(from),
                                        xml.begin() + static_cast<std::ptrdiff_t>(stop), '\n'));
    return stop;
  };
  std::size_t i = 0;
  while (i < n) {
    const char ch = xml[i];
    if (ch == '\n') ++line;
    if (ch != '<') {
      ++i;
      continue;
    }
    if (xml.compare(i, 4, "<!--") == 0) {
      i = skip_to(i, "-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      i = skip_to(i, "]]>");
    } else if (i + 1 < n && (xml[i + 1] == '?' || xml[i + 1] == '!')) {
      i = skip_to(i, ">");
    } else if (i + 1 < n && xml[i + 1] == '/') {
      --depth;
      i = skip_to(i, ">");
    } else {
      if (++depth > kMaxUrdfDepth) {
        throw InputError(source + ":" + std::to_string(line) + ": expected elements nested at most " +
                         std::to_string(kMaxUrdfDepth) + " deep, found deeper");
      }
      // To the tag's end, past quoted values; "/>" closes it at once.
      char quote = 0;
      std::size_t j = i + 1;
      for (; j < n; ++j) {
        if (xml[j] == '\n') ++line;
        if (quote != 0) {
          if (xml[j] == quote) quote = 0;
        } else if (xml[j] == '"' || xml[j] == '\'') {
          quote = xml[j];
        } else if (xml[j] == '>') {
          break;
        }
      }
      // A tag still open at the end of the text: TinyXML 2.6 reads past the buffer's end on
      // some such inputs (an attribute value ending in '&', found by fuzz_urdf under ASan).
      if (j >= n) {
        throw InputError(source + ":" + std::to_string(line) +
                         ": malformed XML: expected '>' closing the tag" +
                         (quote != 0 ? std::string(" and its quoted value") : std::string()) +
                         ", found the end of the file");
      }
      if (xml[j - 1] == '/') --depth;
      i = j + 1;
    }
  }
}

// The joints must make a tree: no link its own parent, none the child of two joints, no loop.
// urdfdom reports these too, but builds the links' shared pointers first, and a loop of them
// is never freed (found by fuzz_urdf: a joint with parent and child the same link).
void CheckJointTree(const TiXmlDocument& doc, const std::string& source) {
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) return;                                          // urdfdom says what is missing
  std::map<std::string, std::pair<std::string, std::string>> parent_of;  // child -> (parent, joint)
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j != nullptr;
       j = j->NextSiblingElement("joint")) {
    const TiXmlElement* parent = j->FirstChildElement("parent");
    const TiXmlElement* child = j->FirstChildElement("child");
    const char* name = j->Attribute("name");
    const char* p = parent != nullptr ? parent->Attribute("link") : nullptr;
    const char* c = child != nullptr ? child->Attribute("link") : nullptr;
    if (name == nullptr || p == nullptr || c == nullptr) continue;  // urdfdom says what is missing
    const std::string where = source + ":" + std::to_string(j->Row()) + ": joint '" + name + "': ";
    if (std::string(p) == c)
      throw InputError(where + "expected a child link other than its parent, found '" + std::string(c) +
                       "' for both");
    const auto [at, fresh] = parent_of.emplace(c, std::make_pair(std::string(p), std::string(name)));
    if (!fresh)
      throw InputError(where + "expected link '" + std::string(c) +
                       "' to have one parent joint, found it the child of '" + at->second.second + "' too");
  }
  for (const auto& entry : parent_of) {
    // Up from each link: more steps than there are joints means a loop.
    std::string link = entry.first;
    for (std::size_t steps = 0; parent_of.count(link) != 0; ++steps) {
      if (steps > parent_of.size())
        throw InputError(source + ": joints: expected a tree of links, found a loop through link '" +
                         entry.first + "'");
      link = parent_of.at(link).first;
    }
  }
}

// Parses URDF text with urdfdom; malformed XML is reported with its line (TinyXML), and
// urdfdom's own complaint goes into the exception instead of onto the terminal.
urdf::ModelInterfaceSharedPtr ParseUrdf(const std::string& xml, const std::string& source) {
  CheckUrdfNesting(xml, source);
  {
    TiXmlDocument doc;
    doc.Parse(xml.c_str());
    if (doc.Error()) {
      throw InputError(source + ":" + std::to_string(doc.ErrorRow()) + ": malformed XML: " + doc.ErrorDesc());
    }
    CheckJointTree(doc, source);
  }
  // console_bridge's handler is process-wide; parse one file at a time.
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  CapturingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  console_bridge::restorePreviousOutputHandler();
  // urdfdom drops what it cannot read (a collision box of size "0.1 nan 0.1") with an error
  // on the console and returns the rest: an arm with a link that no obstacle can touch.
  if (!model || !handler.first_error_.empty()) {
    throw InputError(
        source + ": not a valid URDF: " +
        (handler.first_error_.empty() ? std::string("urdfdom rejected it") : handler.first_error_));
  }
  return model;
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return t;
}

// A cylinder with a sphere of its radius centred on each end cap is a capsule: merge them,
// so FCL sees one exact shape instead of three.
void MergeCapsules(std::vector<CollisionShape>& shapes) {
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::size_t c = 0; c < shapes.size() && !merged; ++c) {
      if (shapes[c].type != CollisionShape::Type::kCylinder) continue;
      const Eigen::Vector3d centre = shapes[c].origin.translation();
      const Eigen::Vector3d axis = shapes[c].origin.linear().col(2);
      const double half = 0.5 * shapes[c].length, r = shapes[c].radius;
      int ends[2] = {-1, -1};
      for (std::size_t s = 0; s < shapes.size(); ++s) {
        if (shapes[s].type != CollisionShape::Type::kSphere || std::abs(shapes[s].radius - r) > 1e-9)
          continue;
        for (int e = 0; e < 2; ++e) {
          const Eigen::Vector3d end = centre + (e == 0 ? -half : half) * axis;
          if ((shapes[s].origin.translation() - end).norm() < 1e-6) ends[e] = static_cast<int>(s);
        }
      }
      if (ends[0] < 0 || ends[1] < 0) continue;
      shapes[c].type = CollisionShape::Type::kCapsule;
      const int hi = std::max(ends[0], ends[1]), lo = std::min(ends[0], ends[1]);
      shapes.erase(shapes.begin() + hi);
      shapes.erase(shapes.begin() + lo);
      merged = true;
    }
  }
}

}  // namespace

const char* ToString(JointType type) {
  switch (type) {
    case JointType::kRevolute: return "revolute";
    case JointType::kContinuous: return "continuous";
    case JointType::kPrismatic: return "prismatic";
    case JointType::kFixed: return "fixed";
  }
  return "unknown";
}

RobotModel RobotModel::FromUrdfFile(const std::filesystem::path& urdf, const std::string& base_link,
                                    const std::string& tip_link) {
  return FromUrdfString(ReadFile(urdf), urdf.string(), base_link, tip_link);
}

RobotModel RobotModel::FromUrdfString(const std::string& xml, const std::string& source,
                                      const std::string& base_link, const std::string& tip_link) {
  const urdf::ModelInterfaceSharedPtr urdf_model = ParseUrdf(xml, source);
  auto base = urdf_model->getLink(base_link);
  auto tip = urdf_model->getLink(tip_link);
  auto list_links = [&] {
    std::vector<urdf::LinkSharedPtr> all;
    urdf_model->getLinks(all);
    std::vector<std::string> names;
    for (const auto& l : all) names.push_back(l->name);
    std::sort(names.begin(), names.end());
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
    return s;
  };
  if (!base)
    throw InputError(source + ": base link '" + base_link +
                     "': no such link, expected one of: " + list_links());
  if (!tip)
    throw InputError(source + ": tip link '" + tip_link +
                     "': no such link, expected one of: " + list_links());

  RobotModel m;
  m.name_ = urdf_model->getName();
  std::map<std::string, int> link_index;
  // Breadth-first over the subtree below the base: parents before children.
  std::deque<urdf::LinkConstSharedPtr> queue = {base};
  while (!queue.empty()) {
    auto l = queue.front();
    queue.pop_front();
    Link link;
    link.name = l->name;
    const int index = static_cast<int>(m.links_.size());
    link_index[l->name] = index;
    for (const auto& col : l->collision_array) {
      if (!col || !col->geometry) continue;
      CollisionShape s;
      s.origin = ToIsometry(col->origin);
      switch (col->geometry->type) {
        case urdf::Geometry::SPHERE:
          s.type = CollisionShape::Type::kSphere;
          s.radius = std::static_pointer_cast<urdf::Sphere>(col->geometry)->radius;
          break;
        case urdf::Geometry::BOX: {
          s.type = CollisionShape::Type::kBox;
          const auto& d = std::static_pointer_cast<urdf::Box>(col->geometry)->dim;
          s.size = Eigen::Vector3d(d.x, d.y, d.z);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          s.type = CollisionShape::Type::kCylinder;
          const auto c = std::static_pointer_cast<urdf::Cylinder>(col->geometry);
          s.radius = c->radius;
          s.length = c->length;
          break;
        }
        default:
          throw InputError(source + ": link '" + l->name +
                           "': mesh collision geometry is not supported, expected box, cylinder or sphere");
      }
      // urdfdom keeps sizes as written: a shape of no size or a NaN one would be no obstacle.
      const std::string where = source + ": link '" + l->name + "': collision ";
      auto positive = [&](double v, const char* what) {
        if (!(v > 0 && v <= kMaxShapeSize)) {
          throw InputError(where + what + ": expected a size in (0, " + FormatNumber(kMaxShapeSize) +
                           "] m, found " + FormatNumber(v));
        }
      };
      if (s.type == CollisionShape::Type::kSphere) positive(s.radius, "sphere radius");
      if (s.type == CollisionShape::Type::kBox)
        for (int d = 0; d < 3; ++d) positive(s.size[d], "box size");
      if (s.type == CollisionShape::Type::kCylinder) {
        positive(s.radius, "cylinder radius");
        positive(s.length, "cylinder length");
      }
      const double offset = s.origin.translation().cwiseAbs().maxCoeff();
      if (!(offset <= kMaxShapeSize) || !s.origin.linear().allFinite()) {
        throw InputError(where + "origin: expected a finite offset within " + FormatNumber(kMaxShapeSize) +
                         " m of the link along each axis, found " + FormatNumber(offset) + " m");
      }
      link.shapes.push_back(s);
    }
    MergeCapsules(link.shapes);
    if (l->parent_joint && l != base) {
      const auto& uj = *l->parent_joint;
      Joint j;
      j.name = uj.name;
      j.parent_link = link_index.at(uj.parent_link_name);
      j.child_link = index;
      j.origin = ToIsometry(uj.parent_to_joint_origin_transform);
      const Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
      switch (uj.type) {
        case urdf::Joint::REVOLUTE: j.type = JointType::kRevolute; break;
        case urdf::Joint::CONTINUOUS: j.type = JointType::kContinuous; break;
        case urdf::Joint::PRISMATIC: j.type = JointType::kPrismatic; break;
        case urdf::Joint::FIXED: j.type = JointType::kFixed; break;
        default:
          throw InputError(
              source + ": joint '" + uj.name +
              "': expected a revolute, continuous, prismatic or fixed joint, found a floating or planar one");
      }
      if (j.type != JointType::kFixed) {
        if (axis.norm() < 1e-12)
          throw InputError(source + ": joint '" + uj.name + "': expected a non-zero axis");
        j.axis = axis.normalized();
        if (j.type == JointType::kContinuous) {
          j.lower = -kInf;
          j.upper = kInf;
        } else {
          if (!uj.limits) {
            throw InputError(source + ": joint '" + uj.name +
                             "': expected a <limit lower upper velocity> element, found none");
          }
          j.lower = uj.limits->lower;
          j.upper = uj.limits->upper;
          if (!(j.lower <= j.upper)) {
            throw InputError(source + ": joint '" + uj.name + "': expected lower <= upper, found " +
                             FormatNumber(j.lower) + " > " + FormatNumber(j.upper));
          }
        }
        j.velocity = uj.limits ? uj.limits->velocity : 0.0;
        j.rest = std::clamp(0.0, j.lower, j.upper);
        if (uj.mimic) {
          j.mimic_dof = -2;  // resolved below, once the chain is known
          j.multiplier = uj.mimic->multiplier;
          j.offset = uj.mimic->offset;
        }
      }
      link.parent_joint = static_cast<int>(m.joints_.size());
      m.joints_.push_back(j);
    }
    m.links_.push_back(std::move(link));
    for (const auto& child : l->child_links) queue.push_back(child);
  }
  m.base_link_ = 0;
  if (!link_index.count(tip_link)) {
    throw InputError(source + ": tip link '" + tip_link + "': expected a link below the base link '" +
                     base_link + "', found it outside that subtree (broken chain)");
  }
  m.tip_link_ = link_index.at(tip_link);

  // The chain base -> tip gives the degrees of freedom, in that order.
  std::vector<int> chain;
  for (int l = m.tip_link_; m.links_[l].parent_joint >= 0;
       l = m.joints_[m.links_[l].parent_joint].parent_link) {
    chain.push_back(m.links_[l].parent_joint);
  }
  std::reverse(chain.begin(), chain.end());
  for (int ji : chain) {
    Joint& j = m.joints_[ji];
    if (j.type == JointType::kFixed || j.mimic_dof != -1) continue;
    if (!(j.velocity > 0.0)) {
      throw InputError(source + ": joint '" + j.name +
                       "': expected a velocity limit > 0 in <limit velocity=...>, found " +
                       FormatNumber(j.velocity));
    }
    j.dof = static_cast<int>(m.dof_joints_.size());
    m.dof_joints_.push_back(ji);
  }
  // Mimic joints follow their source: a chain dof, or the source's rest value.
  for (Joint& j : m.joints_) {
    if (j.mimic_dof != -2) continue;
    const auto& uj = *urdf_model->getJoint(j.name);
    const auto it = std::find_if(m.joints_.begin(), m.joints_.end(),
                                 [&](const Joint& o) { return o.name == uj.mimic->joint_name; });
    if (it == m.joints_.end()) {
      throw InputError(source + ": joint '" + j.name + "': mimics '" + uj.mimic->joint_name +
                       "', expected a joint below the base link, found none");
    }
    if (const auto followed = urdf_model->getJoint(uj.mimic->joint_name); followed && followed->mimic) {
      throw InputError(
          source + ": joint '" + j.name + "': mimics '" + uj.mimic->joint_name +
          "', expected a joint that moves on its own, found " +
          (it->name == j.name ? std::string("the joint itself") : std::string("another mimic joint")));
    }
    j.mimic_dof = it->dof;
    if (it->dof < 0) j.rest = std::clamp(j.multiplier * it->rest + j.offset, j.lower, j.upper);
  }
  m.ancestors_.resize(m.links_.size());
  for (std::size_t l = 0; l < m.links_.size(); ++l) {
    for (int k = static_cast<int>(l); m.links_[k].parent_joint >= 0;
         k = m.joints_[m.links_[k].parent_joint].parent_link) {
      m.ancestors_[l].push_back(m.links_[k].parent_joint);
    }
    std::reverse(m.ancestors_[l].begin(), m.ancestors_[l].end());
  }
  return m;
}

int RobotModel::LinkIndex(const std::string& name) const {
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) return static_cast<int>(i);
  }
  std::string s;
  for (const auto& l : links_) s += (s.empty() ? "" : ", ") + l.name;
  throw InputError("link '" + name + "': no such link in robot '" + name_ + "', expected one of: " + s);
}

bool RobotModel::Adjacent(int a, int b) const {
  auto parent = [&](int l) {
    return links_[l].parent_joint < 0 ? -1 : joints_[links_[l].parent_joint].parent_link;
  };
  return a == b || parent(a) == b || parent(b) == a;
}

Eigen::VectorXd RobotModel::LowerLimits() const {
  Eigen::VectorXd v(num_dofs());
  for (int i = 0; i < num_dofs(); ++i) v[i] = joints_[dof_joints_[i]].lower;
  return v;
}
Eigen::VectorXd RobotModel::UpperLimits() const {
  Eigen::VectorXd v(num_dofs());
  for (int i = 0; i < num_dofs(); ++i) v[i] = joints_[dof_joints_[i]].upper;
  return v;
}
Eigen::VectorXd RobotModel::VelocityLimits() const {
  Eigen::VectorXd v(num_dofs());
  for (int i = 0; i < num_dofs(); ++i) v[i] = joints_[dof_joints_[i]].velocity;
  return v;
}
std::vector<std::string> RobotModel::DofNames() const {
  std::vector<std::string> names;
  for (int ji : dof_joints_) names.push_back(joints_[ji].name);
  return names;
}

void RobotModel::CheckConfiguration(const Eigen::VectorXd& q, const std::string& what,
                                    double tolerance) const {
  if (q.size() != num_dofs()) {
    throw InputError(what + ": expected " + std::to_string(num_dofs()) + " joint values for robot '" + name_ +
                     "', found " + std::to_string(q.size()));
  }
  for (int i = 0; i < num_dofs(); ++i) {
    const Joint& j = joints_[dof_joints_[i]];
    if (!std::isfinite(q[i]))
      throw InputError(what + "[" + std::to_string(i) + "]: expected a finite joint value");
    if (q[i] < j.lower - tolerance || q[i] > j.upper + tolerance) {
      throw InputError(what + "[" + std::to_string(i) + "]: joint '" + j.name + "' expected within [" +
                       FormatNumber(j.lower) + ", " + FormatNumber(j.upper) + "], found " +
                       FormatNumber(q[i]));
    }
  }
}

std::pair<std::string, std::string> DefaultChainEnds(const std::filesystem::path& urdf) {
  const urdf::ModelInterfaceSharedPtr model = ParseUrdf(ReadFile(urdf), urdf.string());
  std::vector<urdf::LinkSharedPtr> links;
  model->getLinks(links);
  std::vector<std::string> leaves;
  for (const auto& l : links) {
    if (l->child_links.empty()) leaves.push_back(l->name);
  }
  std::sort(leaves.begin(), leaves.end());
  if (leaves.size() != 1) {
    std::string s;
    for (const auto& n : leaves) s += (s.empty() ? "" : ", ") + n;
    throw InputError(urdf.string() + ": --tip-link: expected a choice, the arm has several leaf links: " + s);
  }
  return {model->getRoot()->name, leaves.front()};
}

}  // namespace pourplan::robot
