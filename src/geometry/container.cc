#include "pourplan/geometry/container.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <utility>

#include "pourplan/common/error.h"
#include "pourplan/common/format.h"
#include "pourplan/common/hash.h"
#include "pourplan/common/math.h"

namespace pourplan::geometry {
namespace {

Eigen::Vector2d OutwardNormal(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = (b - a).normalized();
  return {d.y(), -d.x()};
}

// Where the offset line of segment (a, b), pushed out by t, crosses height z.
double OffsetRadiusAtHeight(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double t, double z) {
  const Eigen::Vector2d n = OutwardNormal(a, b);
  const Eigen::Vector2d p = a + t * n;
  const Eigen::Vector2d d = b - a;
  return p.x() + (z - p.y()) / d.y() * d.x();
}

}  // namespace

std::optional<SpecProblem> CheckContainerSpec(const ContainerSpec& spec) {
  if (spec.name.empty()) return SpecProblem{"name", -1, "expected a non-empty name, found ''"};
  // The name becomes part of output file names (NAME.tables.json, NAME_area.svg): letters,
  // digits and a few marks only, so that it can neither leave the output folder (`../x`) nor
  // carry bytes a file system or terminal would mangle.
  {
    const std::string& n = spec.name;
    auto plain = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; };
    bool ok = n.size() <= static_cast<std::size_t>(kMaxContainerNameLength) && plain(n.front());
    for (char c : n) ok = ok && (plain(c) || c == '_' || c == '-' || c == '.' || c == '+');
    if (!ok) {
      std::string shown;
      for (char c : n.substr(0, 80)) {
        const auto u = static_cast<unsigned char>(c);
        if (u >= 0x20 && u < 0x7f) {
          shown += c;
        } else {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\x%02x", u);
          shown += buf;
        }
      }
      return SpecProblem{
          "name", -1,
          "expected letters, digits, '_', '-', '.' or '+', starting with a letter or digit, at most " +
              std::to_string(kMaxContainerNameLength) + " characters, found '" + shown +
              (n.size() > 80 ? "...'" : "'")};
    }
  }
  const auto& p = spec.profile;
  if (p.size() < 2 || p.size() > static_cast<std::size_t>(kMaxProfilePoints)) {
    return SpecProblem{"profile", -1,
                       "expected 2 to " + std::to_string(kMaxProfilePoints) + " [r, z] points, found " +
                           std::to_string(p.size())};
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::string field = "profile[" + std::to_string(i) + "]";
    const int idx = static_cast<int>(i);
    if (!std::isfinite(p[i].x()) || !std::isfinite(p[i].y())) {
      return SpecProblem{field, idx, "expected finite numbers, found a NaN or infinity"};
    }
    if (i == 0 && p[i].y() != 0.0) {
      return SpecProblem{field, idx,
                         "expected the bottom edge at z = 0, found z = " + FormatNumber(p[i].y())};
    }
    if (i > 0 && !(p[i].y() > p[i - 1].y())) {
      return SpecProblem{field, idx,
                         "expected z strictly increasing (greater than " + FormatNumber(p[i - 1].y()) +
                             "), found z = " + FormatNumber(p[i].y())};
    }
    if (!(p[i].x() > 0.0)) {
      const std::string what = i + 1 == p.size() ? "lip radius" : "radius";
      return SpecProblem{field, idx, "expected a " + what + " > 0, found r = " + FormatNumber(p[i].x())};
    }
    // Cups to buckets: the watershed's slices and the simulator's cells assume this scale (a
    // radius of 1e300 m broke an invariant of the watershed, one of 1e-9 m made empty tables).
    if (p[i].x() < kMinContainerSize || p[i].x() > kMaxContainerSize) {
      return SpecProblem{field, idx,
                         "expected a radius in [" + FormatNumber(kMinContainerSize) + ", " +
                             FormatNumber(kMaxContainerSize) + "] m, found r = " + FormatNumber(p[i].x())};
    }
    if (p[i].y() > kMaxContainerSize) {
      return SpecProblem{field, idx,
                         "expected a height of at most " + FormatNumber(kMaxContainerSize) +
                             " m, found z = " + FormatNumber(p[i].y())};
    }
  }
  if (p.back().y() < kMinContainerSize) {
    return SpecProblem{"profile[" + std::to_string(p.size() - 1) + "]", static_cast<int>(p.size() - 1),
                       "expected the lip at least " + FormatNumber(kMinContainerSize) +
                           " m above the bottom, found z = " + FormatNumber(p.back().y())};
  }
  for (const auto& [field, value] : {std::pair<const char*, double>{"wall_thickness", spec.wall_thickness},
                                     std::pair<const char*, double>{"base_thickness", spec.base_thickness}}) {
    if (!std::isfinite(value) || !(value > 0.0))
      return SpecProblem{field, -1, "expected a thickness > 0 m, found " + FormatNumber(value)};
    if (value > kMaxWallThickness) {
      return SpecProblem{field, -1,
                         "expected a thickness of at most " + FormatNumber(kMaxWallThickness) + " m, found " +
                             FormatNumber(value)};
    }
  }
  return std::nullopt;
}

Container::Container(ContainerSpec spec) : spec_(std::move(spec)) {
  if (auto problem = CheckContainerSpec(spec_)) {
    throw InputError("container '" + spec_.name + "': " + problem->field + ": " + problem->message);
  }
  const auto& p = spec_.profile;
  const std::size_t n = p.size() - 1;  // index of the lip point
  const double t = spec_.wall_thickness;
  const double b = spec_.base_thickness;

  // Outer wall: the profile's segments offset by t, joined at their intersections (miter).
  std::vector<Eigen::Vector2d> outer;
  outer.emplace_back(OffsetRadiusAtHeight(p[0], p[1], t, 0.0), 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    const Eigen::Vector2d n0 = OutwardNormal(p[i - 1], p[i]);
    const Eigen::Vector2d n1 = OutwardNormal(p[i], p[i + 1]);
    outer.push_back(p[i] + t * (n0 + n1) / (1.0 + n0.dot(n1)));
  }
  outer.emplace_back(OffsetRadiusAtHeight(p[n - 1], p[n], t, p[n].y()), p[n].y());

  section_.clear();
  section_.emplace_back(0.0, -b);
  section_.emplace_back(outer.front().x(), -b);
  for (const auto& q : outer) section_.push_back(q);
  for (std::size_t i = n + 1; i-- > 0;) section_.push_back(p[i]);
  section_.emplace_back(0.0, 0.0);
  edges_.clear();
  for (std::size_t i = 0; i + 1 < section_.size(); ++i) {
    const Eigen::Vector2d e = section_[i + 1] - section_[i];
    const double length2 = e.squaredNorm();
    edges_.push_back({section_[i], e, length2 > 0.0 ? 1.0 / length2 : 0.0});
  }

  max_inner_radius_ = 0.0;
  for (const auto& q : p) max_inner_radius_ = std::max(max_inner_radius_, q.x());
  max_outer_radius_ = 0.0;
  for (const auto& q : section_) max_outer_radius_ = std::max(max_outer_radius_, q.x());

  // |B| as a sum of frusta.
  bounding_volume_ = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r0 = p[i].x(), r1 = p[i + 1].x(), h = p[i + 1].y() - p[i].y();
    bounding_volume_ += kPi * h * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0;
  }

  std::string canon = "pourplan-container-v1;";
  for (const auto& q : p) {
    AppendCanonical(canon, q.x());
    AppendCanonical(canon, q.y());
  }
  AppendCanonical(canon, t);
  AppendCanonical(canon, b);
  content_hash_ = ToHex(Fnv1a64(canon));
}

double Container::RadiusAt(double z) const {
  const auto& p = spec_.profile;
  if (z <= p.front().y()) return p.front().x();
  if (z >= p.back().y()) return p.back().x();
  const auto it =
      std::upper_bound(p.begin(), p.end(), z, [](double v, const Eigen::Vector2d& q) { return v < q.y(); });
  const auto& hi = *it;
  const auto& lo = *(it - 1);
  const double f = (z - lo.y()) / (hi.y() - lo.y());
  return lo.x() + f * (hi.x() - lo.x());
}

bool Container::InsideBoundingVolume(const Eigen::Vector3d& p) const {
  if (p.z() < 0.0 || p.z() > height()) return false;
  const double r = RadiusAt(p.z());
  return p.x() * p.x() + p.y() * p.y() <= r * r;
}

double Container::SignedDistance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const {
  // Hot: the simulator asks for it at every grid node near the moving cup, every step. So
  // squared distances (one square root at the end) and precomputed edges.
  const double rho = std::sqrt(p.x() * p.x() + p.y() * p.y());
  const Eigen::Vector2d q(rho, p.z());
  // Crossing test for the sign, over every edge (the axis edge included).
  bool inside = false;
  const std::size_t m = section_.size();
  for (std::size_t i = 0; i < m; ++i) {
    const Eigen::Vector2d& a = section_[i];
    const Eigen::Vector2d& c = section_[i + 1 == m ? 0 : i + 1];
    if ((a.y() > q.y()) != (c.y() > q.y())) {
      const double x_cross = a.x() + (q.y() - a.y()) / (c.y() - a.y()) * (c.x() - a.x());
      if (q.x() < x_cross) inside = !inside;
    }
  }
  // Unsigned distance to every edge but the axis one (interior to the solid of revolution).
  double best2 = std::numeric_limits<double>::infinity();
  std::size_t best_edge = 0;
  Eigen::Vector2d best_diff(0.0, 0.0);
  for (std::size_t i = 0; i < edges_.size(); ++i) {
    const Edge& edge = edges_[i];
    const double s = std::clamp((q - edge.start).dot(edge.direction) * edge.inverse_squared_length, 0.0, 1.0);
    const Eigen::Vector2d diff = q - (edge.start + s * edge.direction);
    const double d2 = diff.squaredNorm();
    if (d2 < best2) {
      best2 = d2;
      best_edge = i;
      best_diff = diff;
    }
  }
  const double best = std::sqrt(best2);
  const double sign = inside ? -1.0 : 1.0;
  if (gradient != nullptr) {
    const Eigen::Vector2d& e = edges_[best_edge].direction;
    const Eigen::Vector2d dir =
        best > 1e-15 ? Eigen::Vector2d(best_diff / best) : Eigen::Vector2d(e.y(), -e.x()).normalized();
    const Eigen::Vector2d g = sign * dir;
    if (rho > 1e-12) {
      *gradient = Eigen::Vector3d(g.x() * p.x() / rho, g.x() * p.y() / rho, g.y());
    } else {
      *gradient = Eigen::Vector3d(0.0, 0.0, g.y() >= 0 ? 1.0 : -1.0);
    }
  }
  return sign * best;
}

}  // namespace pourplan::geometry
