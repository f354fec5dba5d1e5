#pragma once
/// \file
/// The training pours of the identification (paper §IV-B): each tilts a container from
/// upright to a random final angle in [90, 150] deg along a random, monotone theta(t), about
/// the lip or the centre, from a random fill, and holds it there while it drains. A pour is a
/// pure function of (seed, index), so shards of a job array make exactly the pours one run
/// would.

#include <string>
#include <vector>

#include "pourplan/fluid/tilt_motion.h"

namespace pourplan::identify {

/// A monotone piecewise-cubic theta(t) through knots (Fritsch-Carlson: no overshoot).
class MonotoneProfile {
 public:
  /// Knot times strictly increasing, values non-decreasing; throws InputError otherwise.
  MonotoneProfile(std::vector<double> times, std::vector<double> values);
  double operator()(double t) const;  ///< held outside the knots
  double end_time() const { return t_.back(); }
  const std::vector<double>& times() const { return t_; }
  const std::vector<double>& values() const { return y_; }

 private:
  std::vector<double> t_, y_, m_;  // knots and slopes
};

struct PourSpec {
  int index = 0;
  double final_theta = 0.0;    ///< [rad], in [90, 150] deg
  double tilt_seconds = 0.0;   ///< the tilt lasts this long [s]
  double hold_seconds = 0.0;   ///< then it is held [s]
  double fill_fraction = 0.0;  ///< of |B|
  fluid::TiltPivot pivot = fluid::TiltPivot::kLip;
  std::vector<double> knot_times, knot_thetas;  ///< the profile's knots
  MonotoneProfile Profile() const { return MonotoneProfile(knot_times, knot_thetas); }
  double total_seconds() const { return tilt_seconds + hold_seconds; }
  std::string Describe() const;
};

/// Ranges the random pours are drawn from.
struct PourRanges {
  double min_final_deg = 90.0, max_final_deg = 150.0;
  double min_tilt_seconds = 1.5, max_tilt_seconds = 3.0;
  double hold_seconds = 0.75;
  double min_fill = 0.4, max_fill = 0.9;
  int interior_knots = 3;
};

/// Pour number `index` of the run with `seed`.
PourSpec RandomPour(unsigned seed, int index, const PourRanges& ranges = {});

}  // namespace pourplan::identify
