#include "pourplan/identify/run_pour.h"

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <limits>

namespace pourplan::identify {

double DynamicHead(const std::vector<Eigen::Vector3d>& positions, const std::vector<char>& in_b,
                   const Eigen::Isometry3d& pose, const geometry::Container& container, double dx) {
  const Eigen::Isometry3d inv = pose.inverse();
  const Eigen::Vector3d lip = pose * Eigen::Vector3d(container.lip_radius(), 0, container.height());
  constexpr int kBins = 8;
  // Per bin, the highest particle: (its distance inside the lip, its height).
  std::vector<std::pair<double, double>> top(kBins, {0.0, -std::numeric_limits<double>::infinity()});
  for (std::size_t p = 0; p < positions.size(); ++p) {
    if (!in_b[p]) continue;
    if (std::abs((inv * positions[p]).y()) > 1.5 * dx) continue;
    const double inside = lip.x() - positions[p].x();
    const int bin = static_cast<int>(std::floor(inside / dx));
    if (bin < 0 || bin >= kBins) continue;
    auto& t = top[static_cast<std::size_t>(bin)];
    if (positions[p].z() > t.second) t = {inside, positions[p].z()};
  }
  std::vector<std::pair<double, double>> points;
  for (const auto& t : top) {
    if (std::isfinite(t.second)) points.push_back(t);
  }
  if (points.size() < 4) return std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd a(static_cast<Eigen::Index>(points.size()), 4);
  Eigen::VectorXd z(static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double u = points[i].first / dx;  // scaled for conditioning
    a.row(static_cast<Eigen::Index>(i)) << 1, u, u * u, u * u * u;
    z(static_cast<Eigen::Index>(i)) = points[i].second;
  }
  const Eigen::Vector4d c = a.colPivHouseholderQr().solve(z);
  return c(0) - lip.z();  // the cubic at distance 0: the lip
}

// Identification measures the liquid in B and where it crosses B's boundary; the stream
// below the lip is falling freely and cannot act back on the cup's liquid. So the domain
// keeps only 3 cm of it (not the 10 cm of `simulate tilt`): a stream falling 10 cm reaches
// 2.3 m/s and sets the time step (CFL), one falling 3 cm about 1.5 m/s.
constexpr double kStreamRoom = 0.03;

PourResult SimulatePour(const geometry::Container& container, const geometry::ContainerTables& tables,
                        const Liquid& liquid, const PourSpec& spec, double dx, double sample_seconds,
                        const std::function<bool()>& cancelled, const std::function<void(double)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  const TiltProfile profile = spec.Profile();
  const fluid::TiltMotion motion = fluid::MakeTiltMotion(
      container, [&](double t) { return profile(t); }, spec.tilt_seconds, spec.pivot, dx, kStreamRoom);
  const Eigen::Vector3d pivot = fluid::TiltPivotPoint(container, spec.pivot);
  fluid::SimulatorOptions o;
  o.dx = dx;
  o.density = liquid.density;
  o.viscosity = liquid.viscosity;
  o.seed = spec.jitter_seed;
  auto cup = std::make_shared<fluid::ContainerSolid>("source", container, motion.trajectory);
  fluid::Simulator sim(o, motion.domain, cup, nullptr, {});
  PourResult result;
  result.spec = spec;
  result.seeded_volume = sim.FillSource(spec.fill_fraction * container.bounding_volume());
  result.particles = sim.Count().total;
  double vol = result.seeded_volume;
  // A tilt pour is recorded for its motion and hold; a stop pour from there on until no
  // liquid has left for kQuietSeconds (or kMaxSettleSeconds have passed), so that its
  // samples hold the whole stream's stop.
  double end = spec.total_seconds();
  const double latest_end = spec.RecordsUntilStopped() ? end + kMaxSettleSeconds : end;
  double last_outflow = 0.0;
  std::vector<char> in_b;
  // One sample per frame of `sample_seconds`: the simulator's own steps are short (the CFL
  // limit) and few particles leave in each, so v_out is the mean over the frame's leavers.
  double frame_start = sim.time(), speed_sum = 0.0;
  int left = 0;
  while (true) {
    if (sim.time() >= end - 1e-9) {
      // Extended a frame at a time while the stream still runs.
      if (!spec.RecordsUntilStopped() || sim.time() - last_outflow >= kQuietSeconds - 1e-9 ||
          sim.time() >= latest_end - 1e-9)
        break;
      end = std::min(latest_end, sim.time() + sample_seconds);
    }
    if (cancelled && cancelled()) {
      result.interrupted = true;
      break;
    }
    const double frame_end = std::min(end, frame_start + sample_seconds);
    const fluid::StepReport r = sim.Step(frame_end - sim.time());
    if (!r.failure.empty()) {
      result.failure = r.failure;
      break;
    }
    ++result.steps;
    left += r.left_source;
    if (r.left_source > 0) last_outflow = r.time;
    speed_sum += r.v_out * r.left_source;
    result.final_counts = r.counts;
    if (progress) progress(std::min(1.0, sim.time() / spec.total_seconds()));
    if (sim.time() < frame_end - 1e-9) continue;
    model::PourSample s;
    s.pour = spec.index;
    s.time = r.time;
    s.dt = r.time - frame_start;
    s.theta = profile(r.time);
    s.vol_before = vol;
    s.vol = r.volume_in_source;
    s.left = left;
    s.v_out = left > 0 ? speed_sum / left : 0.0;
    const geometry::TableSample t = tables.Lookup(s.theta, std::min(vol, tables.bounding_volume()));
    s.dh_table = t.dh_m;
    s.area = t.area_m2;
    s.pivot = {pivot.x(), pivot.z()};
    const auto& x = sim.positions();
    in_b.resize(x.size());
    const Eigen::Isometry3d pose = cup->StateAt(r.time).pose;
    const Eigen::Isometry3d inv = pose.inverse();
    for (std::size_t p = 0; p < x.size(); ++p) in_b[p] = container.InsideBoundingVolume(inv * x[p]);
    s.dh_dynamic = DynamicHead(x, in_b, pose, container, dx);
    result.samples.push_back(s);
    vol = s.vol;
    frame_start = r.time;
    left = 0;
    speed_sum = 0.0;
  }
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace pourplan::identify
