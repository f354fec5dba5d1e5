#pragma once
/// \file
/// The training pours of the identification (paper §IV-B) and the standing stop test.
/// Two families: a *tilt* pour turns a container from upright to a random final angle in
/// [90, 150] deg along a random, monotone theta(t) and holds it there while it drains (the
/// paper's pours); a *stop* pour makes the motions a planner makes: it tilts to a stop
/// anywhere from 40 to 150 deg, holds there, sometimes tilts further and holds again, and
/// turns back upright, and is recorded until the flow has stopped. Both turn about the lip
/// or the centre. A pour is a pure function of (seed, index) and the container, so shards of
/// a job array make exactly the pours one run would.

#include <string>
#include <vector>

#include "pourplan/fluid/tilt_motion.h"
#include "pourplan/geometry/container_tables.h"

namespace pourplan::identify {

/// theta(t) through knots: the shape-preserving piecewise cubic of Fritsch & Carlson (1980).
/// Between two knots it is monotone (no overshoot); its rate is zero at both ends, at every
/// knot where the tilt turns back and on every flat segment (two equal values: a hold).
class TiltProfile {
 public:
  /// Knot times strictly increasing, values finite; throws InputError otherwise.
  TiltProfile(std::vector<double> times, std::vector<double> values);
  double operator()(double t) const;  ///< held outside the knots
  double Rate(double t) const;        ///< d theta / dt (0 outside the knots)
  double end_time() const { return t_.back(); }
  double Peak() const;  ///< the largest value
  const std::vector<double>& times() const { return t_; }
  const std::vector<double>& values() const { return y_; }

 private:
  std::vector<double> t_, y_, m_;  // knots and slopes
};

enum class PourKind {
  kTilt,  ///< monotone to a final tilt, held there (recorded for tilt + hold seconds)
  kStop,  ///< to a stop (or two), held, back upright; recorded until the flow has stopped
};
const char* ToString(PourKind kind);  ///< "tilt" or "stop"

struct PourSpec {
  int index = 0;
  PourKind kind = PourKind::kTilt;
  double peak_theta = 0.0;     ///< the largest tilt [rad] (a tilt pour's final one)
  double tilt_seconds = 0.0;   ///< the motion through the knots lasts this long [s]
  double hold_seconds = 0.0;   ///< then it is held at the last knot's tilt for this long [s]
  double fill_fraction = 0.0;  ///< of |B|
  fluid::TiltPivot pivot = fluid::TiltPivot::kLip;
  std::vector<double> knot_times, knot_thetas;  ///< the profile's knots
  /// The simulator's particle-jitter seed. 1; identify reruns a pour whose simulation blew up
  /// with 2, then 3 (the same motion; a different seeding of the same liquid).
  unsigned jitter_seed = 1;
  TiltProfile Profile() const { return TiltProfile(knot_times, knot_thetas); }
  /// The least recorded: motion and hold. A stop pour's recording goes on from there until
  /// no liquid has left for kQuietSeconds (at most kMaxSettleSeconds more).
  double total_seconds() const { return tilt_seconds + hold_seconds; }
  bool RecordsUntilStopped() const { return kind == PourKind::kStop; }
  std::string Describe() const;
};

/// A stop pour's recording ends once no particle has left the container for this long...
inline constexpr double kQuietSeconds = 0.25;
/// ... or this long after its motion and hold, whichever comes first.
inline constexpr double kMaxSettleSeconds = 3.0;

/// Ranges the tilt pours are drawn from.
struct PourRanges {
  double min_final_deg = 90.0, max_final_deg = 150.0;
  double min_tilt_seconds = 1.5, max_tilt_seconds = 3.0;
  double hold_seconds = 0.75;
  double min_fill = 0.4, max_fill = 0.9;
  int interior_knots = 3;
};

/// Ranges the stop pours are drawn from. Each move (up to a stop, further, back upright) is
/// one smoothstep whose peak rate is log-uniform in [min_rate, max_rate].
struct StopPourRanges {
  double min_stop_deg = 40.0, max_stop_deg = 150.0;
  /// The first stop also lies within these of the fill's onset tilt (OnsetTilt) [deg].
  double min_stop_over_onset_deg = -15.0, max_stop_over_onset_deg = 180.0;
  double min_hold_seconds = 0.0, max_hold_seconds = 2.0;  ///< the first hold, uniform
  double second_stage_share = 0.3;                        ///< share that tilt further after the first hold
  double min_further_deg = 10.0, max_further_deg = 50.0;
  double max_second_hold_seconds = 1.0;
  double min_rate_deg_s = 45.0, max_rate_deg_s = 400.0;
  double min_fill = 0.1, max_fill = 0.95;
  double upright_seconds = 0.5;  ///< held upright at least this long after the return
};

/// The mix of one identification run: each pour is a stop pour with odds `stop_share`.
struct PourDraw {
  double stop_share = 0.6;
  PourRanges tilt;
  StopPourRanges stop;
};

/// Which draw a run's pours come from (recorded in sample files; 1: before stop pours, every
/// pour a tilt pour).
inline constexpr int kPourDrawVersion = 2;

/// The tilt at which liquid of `fill_fraction` of |B| first reaches the lip (its capacity
/// falls below the fill) [rad]; pi when it never does.
double OnsetTilt(const geometry::ContainerTables& tables, double fill_fraction);

/// Tilt pour number `index` of the run with `seed`.
PourSpec RandomTiltPour(unsigned seed, int index, const PourRanges& ranges = {});
/// Stop pour number `index` of the run with `seed`. With `tables`, a first stop short of
/// the fill's onset tilt (plus 3 deg) always goes on to a second stage that pours.
PourSpec RandomStopPour(unsigned seed, int index, const geometry::ContainerTables* tables,
                        const StopPourRanges& ranges = {});
/// Pour number `index` of the run with `seed`: a stop pour or a tilt pour as `draw` mixes them.
PourSpec RandomPour(unsigned seed, int index, const geometry::ContainerTables* tables,
                    const PourDraw& draw = {});

/// The standing stop test: kStopTestPours stop pours drawn from a fixed seed of their own
/// (never the training draw's), never used in a fit; identify reports the model on them.
/// Pours that stop while liquid is left, as a planner's `amount` mode does (StopTestRanges):
/// the first stop 3-45 deg past the fill's onset, held 0.2-1.5 s, a second stage with odds
/// 0.2 (10-30 deg further), fills 20-95 %, rates and pivots as the training stop pours.
inline constexpr int kStopTestPours = 20;
StopPourRanges StopTestRanges();
PourSpec StopTestPour(int index, const geometry::ContainerTables* tables);

}  // namespace pourplan::identify
