#include "pourplan/scene/validation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>

#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/format.h"
#include "pourplan/common/math.h"
#include "pourplan/fluid/output.h"
#include "pourplan/planner/trajectory.h"
#include "pourplan/robot/kinematics.h"
#include "pourplan/scene/fluid_world.h"
#include "pourplan/scene/particle_frames.h"
#include "pourplan/scene/scene_world.h"

namespace pourplan::scene {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void BadOption(const char* field, const std::string& expected, double found) {
  throw InputError(std::string("validation: ") + field + ": expected " + expected + ", found " +
                   FormatNumber(found));
}

std::string JointList(const std::vector<std::string>& names) {
  std::string s = "[";
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s + "]";
}

// The plan's predicted share of the fill in the cup at t (linear between its samples), NaN
// past its last sample.
double PredictedShare(const LoadedPlan& plan, double fill, double t) {
  const auto& ts = plan.predicted_times_s;
  const auto& vs = plan.predicted_volume_m3;
  if (ts.empty() || !(fill > 0) || t > ts.back() + 1e-9) return kNaN;
  if (t <= ts.front()) return vs.front() / fill;
  const auto it = std::upper_bound(ts.begin(), ts.end(), t);
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(it - ts.begin()), ts.size() - 1);
  const double f = (t - ts[k - 1]) / (ts[k] - ts[k - 1]);
  return ((1 - f) * vs[k - 1] + f * vs[k]) / fill;
}

// Where each particle is: 0 source, 1 target, 2 left the domain, 3 airborne, 4 + s resting
// on (or next to) solid s of `solids`.
struct Classifier {
  const fluid::Simulator& sim;
  const FluidWorld& world;
  std::vector<std::shared_ptr<const fluid::Solid>> solids;  // table and obstacles, target, source
  std::vector<std::string> names;
  double near, slow;

  Classifier(const fluid::Simulator& s, const FluidWorld& w, double dx) : sim(s), world(w) {
    for (const auto& o : w.obstacles) {
      solids.push_back(o);
      names.push_back(o->name());
    }
    solids.push_back(w.target);
    names.push_back("target (outside)");
    solids.push_back(w.source);
    names.push_back("source (outside)");
    near = 3 * dx;
    slow = 0.05;  // [m/s]: slower than this outside the containers is liquid at rest
  }

  int Classify(std::size_t i, double t) const {
    const Eigen::Vector3d& x = sim.positions()[i];
    if (!sim.domain().contains(x)) return 2;
    if (world.source->InsideBoundingVolume(x, t)) return 0;
    if (world.target->InsideBoundingVolume(x, t)) return 1;
    int nearest = -1;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s < solids.size(); ++s) {
      const double d = solids[s]->Distance(x, t);
      if (d < best) {
        best = d;
        nearest = static_cast<int>(s);
      }
    }
    const bool resting = best < near || sim.velocities()[i].norm() < slow;
    return resting && nearest >= 0 ? 4 + nearest : 3;
  }
};

}  // namespace

const char* ToString(ValidationStop stop) {
  switch (stop) {
    case ValidationStop::kSettled: return "settled";
    case ValidationStop::kSettleLimit: return "settle_limit";
    case ValidationStop::kInterrupted: return "interrupted";
    case ValidationStop::kFailed: return "failed";
  }
  return "?";
}

void ValidationOptions::Validate() const {
  if (!(dx_m >= 0.001 && dx_m <= 0.05)) BadOption("dx_m", "a cell size in [0.001, 0.05] m", dx_m);
  if (!(settle_s >= 0 && settle_s <= 30)) BadOption("settle_s", "a time in [0, 30] s", settle_s);
  if (!(max_settle_s >= settle_s && max_settle_s <= 60))
    BadOption("max_settle_s", "a time in [settle_s, 60] s", max_settle_s);
  if (!(flight_tolerance >= 0 && flight_tolerance <= 0.1))
    BadOption("flight_tolerance", "a share in [0, 0.1]", flight_tolerance);
  if (!(record_interval_s >= 0.001 && record_interval_s <= 1))
    BadOption("record_interval_s", "an interval in [0.001, 1] s", record_interval_s);
  if (!(fps > 0 && fps <= 1000)) BadOption("fps", "a frame rate in (0, 1000]", fps);
  if (!(view_fps > 0 && view_fps <= 100)) BadOption("view_fps", "a frame rate in (0, 100]", view_fps);
  if (!(view_particles >= 1 && view_particles <= 1000000))
    BadOption("view_particles", "a particle count in [1, 1000000]", view_particles);
  if (!(wall_friction >= 0 && wall_friction <= 1))
    BadOption("wall_friction", "a skin-friction coefficient in [0, 1]", wall_friction);
  if (!(cfl > 0 && cfl <= 5)) BadOption("cfl", "a number of cells in (0, 5]", cfl);
  if (!(cfl_outliers >= 0 && cfl_outliers <= fluid::kMaxCflOutliers))
    BadOption("cfl_outliers", "a share in [0, " + FormatNumber(fluid::kMaxCflOutliers) + "]", cfl_outliers);
}

void CheckPlanMatchesScene(const Scene& scene, const LoadedPlan& plan, const std::string& plan_file) {
  const robot::RobotModel& arm = *scene.robot.model;
  const std::vector<std::string> names = arm.DofNames();
  auto other = [&](const std::string& key, const std::string& what) {
    throw InputError(plan_file + ": " + key + ": " + what + " (a plan made for another scene than " +
                     scene.file.string() + "?)");
  };
  if (plan.joint_names != names)
    other("joint_names",
          "expected the scene's joints " + JointList(names) + ", found " + JointList(plan.joint_names));
  const Eigen::VectorXd& q0 = plan.positions_rad.front();
  for (std::size_t k = 0; k < scene.robot.start_joints.size(); ++k) {
    if (std::abs(q0[static_cast<Eigen::Index>(k)] - scene.robot.start_joints[k]) > 1e-6)
      other("positions_rad[0]", "expected the scene's start_joints (joint " + names[k] + " at " +
                                    FormatNumber(scene.robot.start_joints[k]) + " rad), found " +
                                    FormatNumber(q0[static_cast<Eigen::Index>(k)]) + " rad");
  }
  if (!plan.scene_check.is_null()) {
    const Json mine = SceneCheckJson(scene);
    for (auto it = mine.begin(); it != mine.end(); ++it) {
      if (!plan.scene_check.contains(it.key()) || plan.scene_check[it.key()] != it.value())
        other("scene_check." + it.key(),
              "the plan was made for a scene whose " + it.key() + " differs from this one's");
    }
  }
  if (plan.fill_m3 > 0 &&
      std::abs(plan.fill_m3 - scene.source.fill_volume_m3) > 1e-9 * (1 + plan.fill_m3) + 1e-12)
    other("fill_m3", "expected the scene's fill " + FormatNumber(scene.source.fill_volume_m3 * 1e6) +
                         " ml, found " + FormatNumber(plan.fill_m3 * 1e6) + " ml");
}

fluid::PoseTrajectory PlanMotion(const Scene& scene, const LoadedPlan& plan) {
  // Copies: the motion outlives neither the scene nor the plan.
  auto arm = std::make_shared<const robot::RobotModel>(*scene.robot.model);
  const int ee = arm->LinkIndex(scene.robot.end_effector_link);
  const Eigen::Isometry3d grasp = scene.source.grasp.ToIsometry(), base = RobotBasePose(scene);
  const double dt = plan.times_s[1] - plan.times_s[0];
  auto traj = std::make_shared<planner::JointTrajectory>(plan.positions_rad, dt, arm->LowerLimits(),
                                                         arm->UpperLimits());
  // The cup's pose and twist from forward kinematics at any time the simulator asks.
  return fluid::PoseTrajectory::Continuous(
      0.0, traj->duration(),
      [arm, ee, grasp, base, traj](double t, Eigen::Isometry3d* pose, Eigen::Vector3d* linear,
                                   Eigen::Vector3d* angular) {
        robot::KinematicsData kin;
        robot::ForwardKinematics(*arm, traj->At(t), kin, base);
        *pose = kin.link_poses[static_cast<std::size_t>(ee)] * grasp;
        const Eigen::VectorXd qd = traj->VelocityAt(t);
        *linear = robot::PointJacobian(*arm, kin, ee, pose->translation()) * qd;
        *angular = robot::AngularJacobian(*arm, kin, ee) * qd;
      });
}

ValidationReport ValidatePlan(const Scene& scene, const LoadedPlan& plan, const ValidationOptions& options,
                              const ValidationProgress& progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  options.Validate();
  const fluid::PoseTrajectory motion = PlanMotion(scene, plan);
  // The fill is level in the container's frame: the cup must start upright.
  const double tilt0 = std::acos(std::clamp(motion.Pose(0.0).rotation().col(2).z(), -1.0, 1.0));
  if (tilt0 > DegToRad(2.0))
    throw InputError("the plan's first pose: expected the cup upright (within 2 deg), found it tilted " +
                     FormatNumber(RadToDeg(tilt0)) + " deg");

  fluid::SimulatorOptions sim_options;
  sim_options.dx = options.dx_m;
  sim_options.density = scene.liquid.density;
  sim_options.viscosity = scene.liquid.viscosity;
  sim_options.transfer = options.transfer;
  sim_options.separating_walls = options.separating_walls;
  sim_options.wall_friction = options.wall_friction;
  sim_options.cfl = options.cfl;
  sim_options.cfl_outliers = options.cfl_outliers;
  sim_options.Validate();
  const FluidWorld world = BuildFluidWorld(scene, motion, options.dx_m);
  // A dx too fine for the scene's box is found only here: the error names where dx came from.
  std::unique_ptr<fluid::Simulator> made;
  try {
    made = std::make_unique<fluid::Simulator>(sim_options, world.domain, world.source, world.target,
                                              world.obstacles);
  } catch (const InputError& e) {
    fluid::RethrowNamingDx(e, options.dx_origin.empty() ? std::string("validation dx") : options.dx_origin,
                           options.dx_m);
  }
  fluid::Simulator& sim = *made;

  ValidationReport r;
  r.dx_m = options.dx_m;
  r.transfer = options.transfer == fluid::SimulatorOptions::Transfer::kApic ? "apic" : "flip";
  r.walls = options.separating_walls ? "separate" : "hold";
  r.wall_friction = options.wall_friction;
  r.cfl = options.cfl;
  r.cfl_outliers = options.cfl_outliers;
  r.fill_m3 = scene.source.fill_volume_m3;
  r.seeded_volume_m3 = sim.FillSource(scene.source.fill_volume_m3);
  r.motion_seconds = motion.end_time();
  r.domain = sim.domain();
  r.predicted_in_target = plan.predicted_share_in_target;
  const double fill_for_prediction = plan.fill_m3 > 0 ? plan.fill_m3 : r.fill_m3;
  const std::size_t n = sim.positions().size();
  r.particles_total = static_cast<int>(n);
  r.landing_stride = std::max<int>(1, static_cast<int>(n / 4000));

  const Classifier classify(sim, world, options.dx_m);
  std::vector<char> was_in_target(n, 0);
  double outflow_speed_sum = 0.0;  // since the last sample: sum of v_out x left_source
  int outflow_count = 0;
  auto airborne_share = [&](double t) {
    int airborne = 0;
    for (std::size_t i = 0; i < n; ++i) airborne += classify.Classify(i, t) == 3;
    return n ? static_cast<double>(airborne) / static_cast<double>(n) : 0.0;
  };
  auto record = [&](const fluid::ParticleCounts& c) {
    const double t = sim.time();
    const double total = std::max(1, c.total);
    ValidationSample s;
    s.t = t;
    s.simulated_in_source = c.in_source / total;
    s.in_target = c.in_target / total;
    s.predicted_in_source = PredictedShare(plan, fill_for_prediction, t);
    s.airborne = airborne_share(t);
    const Eigen::Vector3d axis = world.source->StateAt(t).pose.linear().col(2);
    s.theta_rad = std::acos(std::clamp(axis.z(), -1.0, 1.0));
    s.v_out = outflow_count > 0 ? outflow_speed_sum / outflow_count : 0.0;
    outflow_speed_sum = 0.0;
    outflow_count = 0;
    r.series.push_back(s);
    const Eigen::Isometry3d target_inverse = world.target->StateAt(t).inverse;
    for (std::size_t i = 0; i < n; i += static_cast<std::size_t>(r.landing_stride)) {
      if (was_in_target[i]) continue;
      if (world.target->InsideBoundingVolume(sim.positions()[i], t)) {
        was_in_target[i] = 1;
        r.landing_xy.push_back((target_inverse * sim.positions()[i]).head<2>());
      }
    }
  };

  int frame = 0;
  auto write_frame = [&] {
    if (options.frames_dir.empty()) return;
    char name[32];
    std::snprintf(name, sizeof(name), "particles_%05d.vtk", frame++);
    fluid::WriteParticlesVtk(sim, options.frames_dir / name);
  };
  // The viewer's packed frames: every stride-th particle, classified as the report counts them.
  ParticleFrames packed;
  packed.box = sim.domain();
  packed.particles_total = static_cast<int>(n);
  packed.stride =
      std::max<int>(1, static_cast<int>((n + static_cast<std::size_t>(options.view_particles) - 1) /
                                        static_cast<std::size_t>(options.view_particles)));
  packed.particle_count = static_cast<int>((n + static_cast<std::size_t>(packed.stride) - 1) /
                                           static_cast<std::size_t>(packed.stride));
  packed.dx_m = options.dx_m;
  double next_packed = 0.0;
  auto pack_frame = [&] {
    if (options.view_frames_file.empty() || sim.time() < next_packed - 1e-9) return;
    std::vector<Eigen::Vector3d> at;
    std::vector<ParticleClass> cls;
    at.reserve(static_cast<std::size_t>(packed.particle_count));
    cls.reserve(static_cast<std::size_t>(packed.particle_count));
    for (std::size_t i = 0; i < n; i += static_cast<std::size_t>(packed.stride)) {
      at.push_back(sim.positions()[i]);
      const int c = classify.Classify(i, sim.time());
      cls.push_back(c == 0   ? ParticleClass::kSource
                    : c == 1 ? ParticleClass::kTarget
                    : c == 3 ? ParticleClass::kAirborne
                             : ParticleClass::kSpilled);
    }
    packed.AddFrame(sim.time(), at, cls);
    while (next_packed <= sim.time() + 1e-9) next_packed += 1.0 / options.view_fps;
  };
  if (!options.frames_dir.empty()) EnsureDirectory(options.frames_dir);
  if (!options.view_frames_file.empty() && !options.view_frames_file.parent_path().empty())
    EnsureDirectory(options.view_frames_file.parent_path());
  write_frame();
  pack_frame();
  record(sim.Count());
  double next_record = options.record_interval_s, next_frame = 1.0 / options.fps;
  const double settle_end = r.motion_seconds + options.settle_s;
  const double hard_end = r.motion_seconds + options.max_settle_s;
  double end_estimate = settle_end;
  r.stop = ValidationStop::kSettleLimit;
  while (sim.time() < hard_end - 1e-9) {
    // Step to the records and to the settle time exactly, so the samples line up.
    const double next_stop =
        std::min({next_record, sim.time() < settle_end - 1e-9 ? settle_end : hard_end, hard_end});
    const fluid::StepReport step = sim.Step(std::max(1e-6, next_stop - sim.time()));
    if (!step.failure.empty()) {
      r.stop = ValidationStop::kFailed;
      r.failure = step.failure;
      break;
    }
    ++r.steps;
    outflow_speed_sum += step.v_out * step.left_source;
    outflow_count += step.left_source;
    r.seconds_advect += step.seconds_advect;
    r.seconds_solids += step.seconds_solids;
    r.seconds_transfer += step.seconds_transfer;
    r.seconds_pressure += step.seconds_pressure;
    r.seconds_correct += step.seconds_correct;
    if (!step.pressure_converged) ++r.pressure_unconverged_steps;
    if (!std::isnan(step.density_ratio))
      r.max_volume_drift = std::max(r.max_volume_drift, std::abs(1.0 / step.density_ratio - 1.0));
    if (sim.time() >= next_frame - 1e-9) {
      write_frame();
      next_frame += 1.0 / options.fps;
    }
    pack_frame();
    if (sim.time() >= next_record - 1e-9) {
      record(step.counts);
      next_record += options.record_interval_s;
      if (sim.time() >= settle_end - 1e-9) {
        if (r.series.back().airborne <= options.flight_tolerance) {
          r.stop = ValidationStop::kSettled;
          break;
        }
        end_estimate = std::min(hard_end, sim.time() + 0.25);
      }
    }
    if (progress && !progress(step, end_estimate)) {
      r.stop = ValidationStop::kInterrupted;
      break;
    }
  }
  if (r.series.back().t < sim.time() - 1e-12) record(sim.Count());
  r.simulated_seconds = sim.time();
  r.frames = frame;
  if (!options.view_frames_file.empty()) {
    next_packed = 0.0;  // the end's state too, where the run stopped between frames
    if (packed.times_s.empty() || packed.times_s.back() < sim.time() - 1e-9) pack_frame();
    r.view_frames_file = options.view_frames_file;
    r.view_frames = packed.frame_count();
    WriteParticleFrames(r.view_frames_file, packed);
  }

  // Where the liquid is at the end.
  std::map<int, int> by_class;
  for (std::size_t i = 0; i < n; ++i) ++by_class[classify.Classify(i, sim.time())];
  const double total = std::max<double>(1, static_cast<double>(n));
  auto share = [&](int c) { return by_class.count(c) ? by_class[c] / total : 0.0; };
  r.fraction_in_source = share(0);
  r.fraction_in_target = share(1);
  r.fraction_in_flight = share(3);
  for (const auto& [c, count] : by_class) {
    if (c != 2 && c < 4) continue;
    SpillSite site;
    site.where = c == 2 ? "left the domain" : classify.names[static_cast<std::size_t>(c - 4)];
    site.particles = count;
    site.fraction = count / total;
    r.fraction_spilled += site.fraction;
    r.spilled.push_back(site);
  }
  std::sort(r.spilled.begin(), r.spilled.end(),
            [](const SpillSite& a, const SpillSite& b) { return a.particles > b.particles; });
  // The cup's volume against the prediction, over the prediction's horizon.
  double last_t = -1;
  for (const ValidationSample& s : r.series) {
    if (std::isnan(s.predicted_in_source)) continue;
    const double e = s.simulated_in_source - s.predicted_in_source;
    r.max_volume_error = std::max(r.max_volume_error, std::abs(e));
    if (s.t > last_t) {
      last_t = s.t;
      r.final_volume_error = e;
    }
  }
  r.validation_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

std::string ValidationReport::BriefReport() const {
  char buf[320];
  std::snprintf(
      buf, sizeof buf,
      "quality %.1f %% (spilled %.1f %%, in the cup %.1f %%, in flight %.1f %%; predicted %.1f %%), "
      "%d particles at dx %.4g m, %.2f s simulated in %.1f s",
      100 * fraction_in_target, 100 * fraction_spilled, 100 * fraction_in_source, 100 * fraction_in_flight,
      100 * predicted_in_target, particles_total, dx_m, simulated_seconds, validation_seconds);
  return buf;
}

Json ValidationToJson(const ValidationReport& r, const std::string& scene_file,
                      const std::string& plan_file) {
  Json j;
  j["format"] = kValidationFormat;
  j["scene"] = scene_file;
  j["plan"] = plan_file;
  j["quality"] = r.quality();
  j["fraction_in_target"] = r.fraction_in_target;
  j["fraction_spilled"] = r.fraction_spilled;
  j["fraction_in_source"] = r.fraction_in_source;
  j["fraction_in_flight"] = r.fraction_in_flight;
  j["predicted_share_in_target"] = r.predicted_in_target;
  j["max_volume_error"] = r.max_volume_error;
  j["final_volume_error"] = r.final_volume_error;
  j["stop"] = ToString(r.stop);
  if (!r.failure.empty()) j["failure"] = r.failure;
  j["validation_seconds"] = r.validation_seconds;
  j["simulated_seconds"] = r.simulated_seconds;
  j["motion_seconds"] = r.motion_seconds;
  j["dx_m"] = r.dx_m;
  j["transfer"] = r.transfer;
  j["walls"] = r.walls;
  j["wall_friction"] = r.wall_friction;
  j["cfl"] = r.cfl;
  j["cfl_outliers"] = r.cfl_outliers;
  j["particles_total"] = r.particles_total;
  j["fill_m3"] = r.fill_m3;
  j["seeded_volume_m3"] = r.seeded_volume_m3;
  j["steps"] = r.steps;
  j["pressure_unconverged_steps"] = r.pressure_unconverged_steps;
  j["max_volume_drift"] = r.max_volume_drift;
  j["seconds_by_stage"] = {{"advect", r.seconds_advect},
                           {"solids", r.seconds_solids},
                           {"transfer", r.seconds_transfer},
                           {"pressure", r.seconds_pressure},
                           {"correct", r.seconds_correct},
                           {"other", r.validation_seconds - r.seconds_advect - r.seconds_solids -
                                         r.seconds_transfer - r.seconds_pressure - r.seconds_correct}};
  j["domain_m"] = {{"min", {r.domain.min().x(), r.domain.min().y(), r.domain.min().z()}},
                   {"max", {r.domain.max().x(), r.domain.max().y(), r.domain.max().z()}}};
  Json spilled = Json::array();
  for (const SpillSite& s : r.spilled)
    spilled.push_back({{"where", s.where}, {"particles", s.particles}, {"fraction", s.fraction}});
  j["spilled"] = spilled;
  Json t = Json::array(), sim = Json::array(), pred = Json::array(), tgt = Json::array(), air = Json::array(),
       theta = Json::array(), v_out = Json::array();
  for (const ValidationSample& s : r.series) {
    t.push_back(s.t);
    sim.push_back(s.simulated_in_source);
    pred.push_back(std::isnan(s.predicted_in_source) ? Json(nullptr) : Json(s.predicted_in_source));
    tgt.push_back(s.in_target);
    air.push_back(s.airborne);
    theta.push_back(s.theta_rad);
    v_out.push_back(s.v_out);
  }
  j["series"] = {
      {"times_s", t},    {"simulated_in_source", sim}, {"predicted_in_source", pred}, {"in_target", tgt},
      {"airborne", air}, {"theta_rad", theta},         {"v_out_m_s", v_out}};
  Json landing = Json::array();
  for (const auto& p : r.landing_xy) landing.push_back({p.x(), p.y()});
  j["landing"] = {{"stride", r.landing_stride}, {"xy_m", landing}};
  j["frames"] = r.frames;
  if (!r.view_frames_file.empty()) {
    j["particle_frames"] = r.view_frames_file.string();
    j["particle_frames_count"] = r.view_frames;
  }
  return j;
}

}  // namespace pourplan::scene
