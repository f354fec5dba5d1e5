#include "pourplan/identify/pours.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "pourplan/common/error.h"
#include "pourplan/common/math.h"

namespace pourplan::identify {

TiltProfile::TiltProfile(std::vector<double> times, std::vector<double> values)
    : t_(std::move(times)), y_(std::move(values)) {
  if (t_.size() < 2 || t_.size() != y_.size()) {
    throw InputError("tilt profile: expected at least two knots with one value each");
  }
  for (std::size_t i = 0; i < t_.size(); ++i) {
    if (!std::isfinite(t_[i]) || !std::isfinite(y_[i]))
      throw InputError("tilt profile: knot times and values must be finite numbers");
    if (i > 0 && !(t_[i] > t_[i - 1])) throw InputError("tilt profile: knot times must increase");
  }
  // Fritsch & Carlson (1980): at a knot between two segments that rise (or two that fall) the
  // weighted harmonic mean of their slopes, which keeps both monotone; zero where the tilt
  // turns back or stops, and at both ends.
  const std::size_t n = t_.size();
  m_.assign(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double d0 = (y_[i] - y_[i - 1]) / (t_[i] - t_[i - 1]);
    const double d1 = (y_[i + 1] - y_[i]) / (t_[i + 1] - t_[i]);
    if (d0 * d1 > 0) {
      const double w0 = 2 * (t_[i + 1] - t_[i]) + (t_[i] - t_[i - 1]);
      const double w1 = (t_[i + 1] - t_[i]) + 2 * (t_[i] - t_[i - 1]);
      m_[i] = (w0 + w1) / (w0 / d0 + w1 / d1);
    }
  }
}

double TiltProfile::operator()(double t) const {
  if (t <= t_.front()) return y_.front();
  if (t >= t_.back()) return y_.back();
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  const double h = t_[k + 1] - t_[k], s = (t - t_[k]) / h;
  const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
  const double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
  return h00 * y_[k] + h10 * h * m_[k] + h01 * y_[k + 1] + h11 * h * m_[k + 1];
}

double TiltProfile::Rate(double t) const {
  if (t <= t_.front() || t >= t_.back()) return 0.0;
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  const double h = t_[k + 1] - t_[k], s = (t - t_[k]) / h;
  const double d00 = 6 * s * (s - 1), d10 = (1 - s) * (1 - 3 * s);
  const double d01 = -d00, d11 = s * (3 * s - 2);
  return (d00 * y_[k] + d01 * y_[k + 1]) / h + d10 * m_[k] + d11 * m_[k + 1];
}

double TiltProfile::Peak() const {
  return *std::max_element(y_.begin(), y_.end());
}

const char* ToString(PourKind kind) {
  return kind == PourKind::kStop ? "stop" : "tilt";
}

std::string PourSpec::Describe() const {
  // For people: tilts to 0.1 deg, times to 0.01 s, fills to 0.1 % (the sample file keeps
  // every digit).
  char text[160];
  const char* about = pivot == fluid::TiltPivot::kLip ? "lip" : "centre";
  if (kind == PourKind::kStop) {
    std::snprintf(text, sizeof text,
                  "pour %d: stop pour to %.1f deg and back upright in %.2f s about the %s, %.1f %% full",
                  index, RadToDeg(peak_theta), tilt_seconds, about, 100 * fill_fraction);
  } else {
    std::snprintf(text, sizeof text, "pour %d: to %.1f deg in %.2f s about the %s, %.1f %% full", index,
                  RadToDeg(peak_theta), tilt_seconds, about, 100 * fill_fraction);
  }
  return text;
}

double OnsetTilt(const geometry::ContainerTables& tables, double fill_fraction) {
  const double vol = fill_fraction * tables.bounding_volume();
  const double step = tables.theta_step();
  for (double theta = 0.0; theta <= kPi + 1e-12; theta += step) {
    if (tables.Capacity(theta) < vol) return theta;
  }
  return kPi;
}

namespace {

// One generator per pour, seeded from (seed, index, family) through seed_seq: pours do not
// depend on which others were drawn before them, nor the families on each other.
std::mt19937_64 PourGenerator(unsigned seed, int index, unsigned family) {
  std::seed_seq sequence{seed, static_cast<unsigned>(index), family};
  return std::mt19937_64(sequence);
}

constexpr unsigned kTiltFamily = 0x706f7572u;  // "pour": the draw of every pour before stop pours
constexpr unsigned kStopFamily = 0x73746f70u;  // "stop"
constexpr unsigned kMixFamily = 0x6d697821u;   // which family pour k is
// The standing stop test's own seed and family: no training generator has this family, so
// no --seed draws a test pour.
constexpr unsigned kStopTestSeed = 0x74657374u, kStopTestFamily = 0x73746f74u;

PourSpec DrawStopPour(std::mt19937_64& rng, int index, const geometry::ContainerTables* tables,
                      const StopPourRanges& r) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto between = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  // A move of `angle` [rad] as one smoothstep with its peak rate log-uniform in the range:
  // a cubic at rest at both ends peaks at 1.5 angle / duration.
  auto move_seconds = [&](double angle) {
    const double rate = DegToRad(r.min_rate_deg_s * std::pow(r.max_rate_deg_s / r.min_rate_deg_s, unit(rng)));
    return std::max(1.5 * std::abs(angle) / rate, 0.02);
  };
  PourSpec p;
  p.index = index;
  p.kind = PourKind::kStop;
  p.fill_fraction = between(r.min_fill, r.max_fill);
  p.pivot = unit(rng) < 0.5 ? fluid::TiltPivot::kLip : fluid::TiltPivot::kCenter;
  const double lo = DegToRad(r.min_stop_deg), hi = DegToRad(r.max_stop_deg);
  const double onset = tables ? OnsetTilt(*tables, p.fill_fraction) : lo;
  // The first stop: from 15 deg short of the onset (liquid at the lip that may slop over;
  // the training draw) to the range's top, each end within the range.
  const double first_lo = std::clamp(onset + DegToRad(r.min_stop_over_onset_deg), lo, hi);
  const double first_hi = std::clamp(onset + DegToRad(r.max_stop_over_onset_deg), first_lo, hi);
  const double first = between(first_lo, first_hi);
  const double hold = between(r.min_hold_seconds, r.max_hold_seconds);
  const bool short_of_onset = first < onset + DegToRad(3.0);
  const bool second =
      first < hi - DegToRad(r.min_further_deg) && (unit(rng) < r.second_stage_share || short_of_onset);
  std::vector<double> times = {0.0}, thetas = {0.0};
  auto go = [&](double theta) {
    times.push_back(times.back() + move_seconds(theta - thetas.back()));
    thetas.push_back(theta);
  };
  auto stay = [&](double seconds) {
    if (seconds < 1e-3) return;  // knots closer than 1 ms would only make the profile steep
    times.push_back(times.back() + seconds);
    thetas.push_back(thetas.back());
  };
  go(first);
  stay(hold);
  if (second) {
    const double further = std::max(first + DegToRad(between(r.min_further_deg, r.max_further_deg)),
                                    short_of_onset ? onset + DegToRad(5.0) : 0.0);
    go(std::min(further, hi));
    stay(between(0.0, r.max_second_hold_seconds));
  }
  go(0.0);
  p.knot_times = times;
  p.knot_thetas = thetas;
  p.peak_theta = *std::max_element(thetas.begin(), thetas.end());
  p.tilt_seconds = times.back();
  p.hold_seconds = r.upright_seconds;
  return p;
}

}  // namespace

PourSpec RandomTiltPour(unsigned seed, int index, const PourRanges& r) {
  std::mt19937_64 rng = PourGenerator(seed, index, kTiltFamily);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto between = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  PourSpec p;
  p.index = index;
  p.kind = PourKind::kTilt;
  p.peak_theta = DegToRad(between(r.min_final_deg, r.max_final_deg));
  p.tilt_seconds = between(r.min_tilt_seconds, r.max_tilt_seconds);
  p.hold_seconds = r.hold_seconds;
  p.fill_fraction = between(r.min_fill, r.max_fill);
  p.pivot = unit(rng) < 0.5 ? fluid::TiltPivot::kLip : fluid::TiltPivot::kCenter;
  // Random rates: interior knot times sorted uniform, and on each segment between knots a
  // rate drawn from [0.2, 1] of the largest (scaled so the tilt ends at the final angle), so
  // that a segment's angle is its rate times its duration. (Drawing the angles alone let a
  // 20 ms segment carry 40 deg: a 2000 deg/s jolt that throws the liquid out, a motion no
  // pouring robot makes and no model of (theta, vol) can follow. Now no segment is faster
  // than 5 times the slowest or 5 times the mean rate, and the profile's own rate peaks at
  // most 1.5 times its fastest segment's.)
  std::vector<double> times = {0.0};
  for (int k = 0; k < r.interior_knots; ++k) times.push_back(between(0.05, 0.95) * p.tilt_seconds);
  std::sort(times.begin() + 1, times.end());
  times.push_back(p.tilt_seconds);
  std::vector<double> increments;
  double total = 0.0;
  for (std::size_t k = 1; k < times.size(); ++k) {
    increments.push_back(between(0.2, 1.0) * (times[k] - times[k - 1]));
    total += increments.back();
  }
  std::vector<double> thetas = {0.0};
  for (double w : increments) thetas.push_back(thetas.back() + p.peak_theta * w / total);
  thetas.back() = p.peak_theta;
  // Knots closer than 1 ms would make the profile needlessly steep: merge them away.
  p.knot_times = {times.front()};
  p.knot_thetas = {thetas.front()};
  for (std::size_t k = 1; k < times.size(); ++k) {
    if (times[k] - p.knot_times.back() < 1e-3 && k + 1 < times.size()) continue;
    p.knot_times.push_back(times[k]);
    p.knot_thetas.push_back(thetas[k]);
  }
  return p;
}

PourSpec RandomStopPour(unsigned seed, int index, const geometry::ContainerTables* tables,
                        const StopPourRanges& ranges) {
  std::mt19937_64 rng = PourGenerator(seed, index, kStopFamily);
  return DrawStopPour(rng, index, tables, ranges);
}

PourSpec RandomPour(unsigned seed, int index, const geometry::ContainerTables* tables, const PourDraw& draw) {
  std::mt19937_64 rng = PourGenerator(seed, index, kMixFamily);
  if (std::uniform_real_distribution<double>(0.0, 1.0)(rng) < draw.stop_share)
    return RandomStopPour(seed, index, tables, draw.stop);
  return RandomTiltPour(seed, index, draw.tilt);
}

StopPourRanges StopTestRanges() {
  StopPourRanges r;
  r.min_stop_over_onset_deg = 3.0;
  r.max_stop_over_onset_deg = 45.0;
  r.min_hold_seconds = 0.2;
  r.max_hold_seconds = 1.5;
  r.second_stage_share = 0.2;
  r.max_further_deg = 30.0;
  r.min_fill = 0.2;
  return r;
}

PourSpec StopTestPour(int index, const geometry::ContainerTables* tables) {
  std::mt19937_64 rng = PourGenerator(kStopTestSeed, index, kStopTestFamily);
  return DrawStopPour(rng, index, tables, StopTestRanges());
}

}  // namespace pourplan::identify
