#pragma once
/// \file
/// Validation of a plan in the full simulator (the paper's §V): the plan's joint trajectory
/// replayed in continuous time (the C1 spline between its waypoints, the cup's pose and
/// velocity from forward kinematics at the simulator's own steps), the source filled as the
/// scene says, the target, the table and the obstacles in place, and the run carried on past
/// the motion until nothing is in flight. The report says where the liquid ended up — the
/// plan's quality is the share inside the target — and compares the simulated volume in the
/// cup with the plan's prediction. Schema of the report file: docs/validation.md.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pourplan/fluid/simulator.h"
#include "pourplan/scene/plan_file.h"
#include "pourplan/scene/scene.h"

namespace pourplan::scene {

inline constexpr const char* kValidationFormat = "pourplan.validation/1";

struct ValidationOptions {
  double dx_m = 0.005;  ///< simulator cell size [m], in [0.001, 0.05]
  /// Where dx_m came from, for errors about it ("--dx", "scene.yaml: validation.dx_m");
  /// empty: "validation dx".
  std::string dx_origin;
  /// Simulated at least this long after the motion ends [s], in [0, 30]: the hold the planner
  /// predicted (a cup left tilted keeps pouring) and the liquid's fall.
  double settle_s = 1.5;
  /// ... and then on until the airborne share is at most `flight_tolerance`, at most this long
  /// after the motion [s] (>= settle_s, <= 60).
  double max_settle_s = 5.0;
  double flight_tolerance = 0.001;  ///< share of the particles, in [0, 0.1]
  fluid::SimulatorOptions::Transfer transfer = fluid::SimulatorOptions::Transfer::kFlip;
  bool separating_walls = false;    ///< fluid::SimulatorOptions::separating_walls
  double wall_friction = 0.0;       ///< fluid::SimulatorOptions::wall_friction, in [0, 1]
  double cfl = fluid::kDefaultCfl;  ///< fluid::SimulatorOptions::cfl, in (0, 5]
  double cfl_outliers = 0.0;        ///< fluid::SimulatorOptions::cfl_outliers, in [0, 0.01]
  double record_interval_s = 0.02;  ///< the time series' spacing [s], in [0.001, 1]
  /// Folder for VTK particle frames at `fps` (empty: none).
  std::filesystem::path frames_dir;
  double fps = 30.0;
  /// The viewer's packed frames (pourplan.frames/1: at most `view_particles` particles at
  /// `view_fps`), written at the end, also when the run stops early (empty: none).
  std::filesystem::path view_frames_file;
  double view_fps = 10.0;     ///< packed frames per simulated second, in (0, 100]
  int view_particles = 3000;  ///< at most this many particles per packed frame, in [1, 1e6]
  /// Throws InputError naming the field.
  void Validate() const;
};

/// One sample of the time series [t in s, shares of the liquid].
struct ValidationSample {
  double t = 0.0;
  double simulated_in_source = 0.0;  ///< particles in the cup's B / all particles
  double predicted_in_source = 0.0;  ///< the plan's vol(t) / its fill (NaN past its horizon)
  double in_target = 0.0;
  double airborne = 0.0;   ///< outside both containers, not resting on anything
  double theta_rad = 0.0;  ///< the cup's tilt
  /// Mean speed [m/s] of the particles that left the cup since the last sample (0: none left).
  double v_out = 0.0;
};

/// Liquid outside both containers at the end, by where it is.
struct SpillSite {
  std::string
      where;  ///< "table", an obstacle's name, "target (outside)", "source (outside)", "left the domain"
  int particles = 0;
  double fraction = 0.0;  ///< of all particles
};

/// Why the replay stopped: nothing in flight; max_settle_s reached; Ctrl-C; the simulation
/// blew up (ValidationReport::failure says when and why; the shares are those at that time).
enum class ValidationStop { kSettled, kSettleLimit, kInterrupted, kFailed };
const char* ToString(ValidationStop stop);

struct ValidationReport {
  ValidationStop stop = ValidationStop::kSettled;
  std::string failure;  ///< kFailed: the simulator's line
  // Where the liquid is at the end, shares of all particles (they sum to 1).
  double fraction_in_target = 0.0;  ///< = quality
  double fraction_in_source = 0.0;
  double fraction_spilled = 0.0;    ///< resting outside the containers, or left the simulated box
  double fraction_in_flight = 0.0;  ///< still airborne when the run stopped
  double quality() const { return fraction_in_target; }
  std::vector<SpillSite> spilled;
  int particles_total = 0;
  double seeded_volume_m3 = 0.0;  ///< the simulator's sampling of the scene's fill
  double fill_m3 = 0.0;           ///< the scene's fill
  // The cup's volume against the plan's prediction (shares of the fill).
  double max_volume_error = 0.0;     ///< largest |simulated - predicted| over the prediction's horizon
  double final_volume_error = 0.0;   ///< at the prediction's last time (signed: simulated - predicted)
  double predicted_in_target = 0.0;  ///< the plan's predicted share landing in the target
  std::vector<ValidationSample> series;
  /// Where particles first entered the target's B, in the target's frame [m] (x, y at the
  /// moment they entered), every particle with id % landing_stride == 0.
  std::vector<Eigen::Vector2d> landing_xy;
  int landing_stride = 1;
  // The run.
  double dx_m = 0.0;
  std::string transfer = "flip";    ///< the simulator's transfers: flip or apic
  std::string walls = "hold";       ///< its walls: hold (both ways) or separate (push, never pull)
  double wall_friction = 0.0;       ///< its walls' skin-friction coefficient (0: frictionless)
  double cfl = fluid::kDefaultCfl;  ///< its step's CFL number
  double cfl_outliers = 0.0;        ///< the share of the fastest particles its step does not follow
  double motion_seconds = 0.0;      ///< the plan's duration [s]
  double simulated_seconds = 0.0;   ///< simulated time [s]
  double validation_seconds = 0.0;  ///< wall time [s], setup included
  int steps = 0, pressure_unconverged_steps = 0, frames = 0;
  /// The packed frames file written (empty: none) and its frame count.
  std::filesystem::path view_frames_file;
  int view_frames = 0;
  double max_volume_drift = 0.0;
  Eigen::AlignedBox3d domain;
  /// Wall time by stage [s]: the simulator's advection, solids, transfers and pressure, and
  /// the rest (setup, the other stages, classifying the particles for the report).
  double seconds_advect = 0.0, seconds_solids = 0.0, seconds_transfer = 0.0, seconds_pressure = 0.0,
         seconds_correct = 0.0;
  /// One line: "quality 97.2 % (spilled 0.0 %, in the cup 2.8 %, in flight 0.0 %), ...".
  std::string BriefReport() const;
};

/// Called after every step with the step's report and the current estimate of the end time;
/// return false to stop (the report then says interrupted).
using ValidationProgress = std::function<bool(const fluid::StepReport& step, double end_time)>;

/// Throws InputError "PLAN: KEY: ..." when `plan` was not made for `scene`: other joints, a
/// first waypoint away from the scene's start, or (for plans that carry it) a scene_check
/// section that differs from the scene's (another robot, source, fill, target, obstacles or
/// liquid).
void CheckPlanMatchesScene(const Scene& scene, const LoadedPlan& plan, const std::string& plan_file);

/// The cup's motion along the plan: the C1 joint spline between its waypoints (clamped to the
/// joint limits), the pose by forward kinematics at any time and the twist by the Jacobians
/// times the spline's joint velocity.
fluid::PoseTrajectory PlanMotion(const Scene& scene, const LoadedPlan& plan);

/// Replays `plan` (already checked against `scene`) in the full simulator.
ValidationReport ValidatePlan(const Scene& scene, const LoadedPlan& plan, const ValidationOptions& options,
                              const ValidationProgress& progress = {});

/// The report file's object ("format": "pourplan.validation/1").
nlohmann::ordered_json ValidationToJson(const ValidationReport& report, const std::string& scene_file,
                                        const std::string& plan_file);

}  // namespace pourplan::scene
