#include "pourplan/identify/pours.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include <cmath>

#include "pourplan/common/error.h"
#include "pourplan/common/math.h"

namespace pourplan::identify {
namespace {

geometry::Container Cup() {
  return geometry::Container(geometry::ContainerSpec{"cup", {{0.04, 0.0}, {0.04, 0.12}}, 0.004, 0.005});
}

// The largest |rate| of a profile, sampled finely.
double FastestRate(const TiltProfile& f) {
  double top = 0.0;
  for (int k = 0; k <= 20000; ++k) top = std::max(top, std::abs(f.Rate(f.end_time() * k / 20000.0)));
  return top;
}

TEST(PoursTest, TiltProfileTurnsBackAtRestAndHoldsFlat) {
  // Up, a hold, up further, back down: at rest at every stop, monotone between knots.
  const TiltProfile f({0, 1, 2, 2.5, 4}, {0, 1, 1, 1.5, 0});
  EXPECT_EQ(f(1.5), 1.0);
  EXPECT_NEAR(f.Rate(1.0 - 1e-9), 0.0, 1e-6);
  EXPECT_NEAR(f.Rate(2.5), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(f.Peak(), 1.5);
  for (int k = 0; k < 400; ++k) {
    const double t = 2.5 + 1.5 * k / 400.0;
    EXPECT_LE(f(t + 1.5 / 400), f(t) + 1e-12);  // the return never turns back up
    EXPECT_GE(f(t), -1e-12);
    const double h = 1e-6;  // Rate is the profile's derivative
    if (t > 2.51) {
      EXPECT_NEAR(f.Rate(t), (f(t + h) - f(t - h)) / (2 * h), 1e-5);
    }
  }
  EXPECT_EQ(f(5.0), 0.0);
}

TEST(PoursTest, StopPoursCoverThePlannersMotionsAndComeBackUpright) {
  const auto tables = geometry::ContainerTables::Build(Cup());
  int below_90 = 0, two_stage = 0, fast = 0, lip = 0;
  double fastest = 0.0, longest_hold = 0.0, lowest_stop = kPi;
  for (int i = 0; i < 300; ++i) {
    const PourSpec p = RandomStopPour(1, i, &tables);
    ASSERT_EQ(p.kind, PourKind::kStop);
    EXPECT_TRUE(p.RecordsUntilStopped());
    EXPECT_GE(p.fill_fraction, 0.1);
    EXPECT_LE(p.fill_fraction, 0.95);
    const TiltProfile f = p.Profile();
    EXPECT_EQ(f(0.0), 0.0);
    EXPECT_EQ(f(p.tilt_seconds), 0.0) << p.Describe();  // back upright
    EXPECT_DOUBLE_EQ(f.Peak(), p.peak_theta);
    EXPECT_LE(p.peak_theta, DegToRad(150) + 1e-12);
    EXPECT_GE(p.knot_thetas[1], DegToRad(40) - 1e-12);
    // Every pour pours: its peak is past the tilt where its fill reaches the lip.
    EXPECT_GE(p.peak_theta, std::min(OnsetTilt(tables, p.fill_fraction) + DegToRad(3), DegToRad(150)) - 1e-9)
        << p.Describe();
    const double top = FastestRate(f);
    EXPECT_LE(top, DegToRad(400) * 1.01) << p.Describe();
    fastest = std::max(fastest, top);
    fast += top > DegToRad(250);
    below_90 += p.knot_thetas[1] < DegToRad(90) && p.knot_thetas[2] == p.knot_thetas[1];
    two_stage += p.knot_thetas.size() > 4 &&
                 std::count(p.knot_thetas.begin(), p.knot_thetas.end(), 0.0) == 2 &&
                 p.peak_theta > p.knot_thetas[1] + 1e-9;
    lip += p.pivot == fluid::TiltPivot::kLip;
    for (std::size_t k = 1; k < p.knot_thetas.size(); ++k) {
      if (p.knot_thetas[k] == p.knot_thetas[k - 1])
        longest_hold = std::max(longest_hold, p.knot_times[k] - p.knot_times[k - 1]);
    }
    lowest_stop = std::min(lowest_stop, p.knot_thetas[1]);
  }
  std::printf(
      "300 stop pours: %d held below 90 deg, %d two-stage, %d faster than 250 deg/s (fastest %.0f), "
      "longest hold %.2f s, lowest stop %.0f deg\n",
      below_90, two_stage, fast, RadToDeg(fastest), longest_hold, RadToDeg(lowest_stop));
  EXPECT_GT(below_90, 30);
  EXPECT_GT(two_stage, 50);
  EXPECT_GT(fast, 20);
  EXPECT_GT(longest_hold, 1.8);
  EXPECT_GT(lip, 110);
  EXPECT_LT(lip, 190);
}

TEST(PoursTest, ARunMixesStopAndTiltPoursAndTheStopTestIsItsOwn) {
  const auto tables = geometry::ContainerTables::Build(Cup());
  int stops = 0;
  for (int i = 0; i < 200; ++i) {
    const PourSpec p = RandomPour(1, i, &tables);
    EXPECT_EQ(p.index, i);
    if (p.kind == PourKind::kStop) {
      ++stops;
      EXPECT_EQ(p.knot_times, RandomStopPour(1, i, &tables).knot_times);
    } else {
      // A tilt pour is the one the draw before stop pours made (the same generator).
      EXPECT_EQ(p.knot_times, RandomTiltPour(1, i).knot_times);
    }
  }
  EXPECT_GT(stops, 100);
  EXPECT_LT(stops, 140);
  // The stop test is fixed: the same pours whatever was drawn before, none of them a
  // training pour of the common seeds.
  const PourSpec t = StopTestPour(3, &tables);
  RandomPour(1, 3, &tables);
  EXPECT_EQ(StopTestPour(3, &tables).knot_times, t.knot_times);
  EXPECT_EQ(t.kind, PourKind::kStop);
  for (unsigned seed = 0; seed < 4; ++seed)
    EXPECT_NE(RandomStopPour(seed, 3, &tables).knot_times, t.knot_times);
  // The test's pours stop while liquid is left: the first stop just past the fill's onset.
  for (int i = 0; i < kStopTestPours; ++i) {
    const PourSpec p = StopTestPour(i, &tables);
    const double onset = OnsetTilt(tables, p.fill_fraction);
    EXPECT_GE(p.fill_fraction, 0.2);
    EXPECT_GE(p.knot_thetas[1], std::min(onset + DegToRad(3), DegToRad(150)) - 1e-9) << p.Describe();
    EXPECT_LE(p.knot_thetas[1], std::max(onset + DegToRad(45), DegToRad(40)) + 1e-9) << p.Describe();
    EXPECT_EQ(p.knot_thetas[2], p.knot_thetas[1]);  // a hold of 0.2-1.5 s
    EXPECT_GE(p.knot_times[2] - p.knot_times[1], 0.2 - 1e-12);
    EXPECT_LE(p.knot_times[2] - p.knot_times[1], 1.5 + 1e-12);
  }
}

TEST(PoursTest, APourDependsOnlyOnSeedAndIndex) {
  const PourSpec a = RandomTiltPour(7, 12);
  RandomTiltPour(7, 3);  // drawing others in between changes nothing
  const PourSpec b = RandomTiltPour(7, 12);
  EXPECT_EQ(a.peak_theta, b.peak_theta);
  EXPECT_EQ(a.knot_times, b.knot_times);
  EXPECT_NE(RandomTiltPour(8, 12).peak_theta, a.peak_theta);
  EXPECT_NE(RandomTiltPour(7, 13).peak_theta, a.peak_theta);
}

TEST(PoursTest, PoursStayInTheirRangesAndTiltMonotonically) {
  int lip = 0;
  for (int i = 0; i < 200; ++i) {
    const PourSpec p = RandomTiltPour(1, i);
    EXPECT_GE(p.peak_theta, DegToRad(90) - 1e-12);
    EXPECT_LE(p.peak_theta, DegToRad(150) + 1e-12);
    EXPECT_GE(p.fill_fraction, 0.4);
    EXPECT_LE(p.fill_fraction, 0.9);
    EXPECT_GE(p.tilt_seconds, 1.5);
    EXPECT_LE(p.tilt_seconds, 3.0);
    lip += p.pivot == fluid::TiltPivot::kLip;
    const TiltProfile f = p.Profile();
    EXPECT_EQ(f(0.0), 0.0);
    EXPECT_NEAR(f(p.tilt_seconds), p.peak_theta, 1e-12);
    EXPECT_NEAR(f(p.tilt_seconds + 1.0), p.peak_theta, 1e-12);
    double last = 0.0;
    for (int k = 1; k <= 400; ++k) {
      const double now = f(p.tilt_seconds * k / 400.0);
      ASSERT_GE(now, last - 1e-12) << p.Describe();
      last = now;
    }
  }
  EXPECT_GT(lip, 70);
  EXPECT_LT(lip, 130);
}

TEST(PoursTest, TiltRatesStayWithinWhatAPouringArmDoes) {
  // Random rates, not jolts: no segment between knots faster than 5 times the pour's mean
  // rate, the profile's own rate never over 1.5 times its fastest segment's.
  double fastest = 0.0;
  for (int i = 0; i < 200; ++i) {
    const PourSpec p = RandomTiltPour(1, i);
    const double mean = p.peak_theta / p.tilt_seconds;
    double top_segment = 0.0;
    for (std::size_t k = 1; k < p.knot_times.size(); ++k) {
      const double rate = (p.knot_thetas[k] - p.knot_thetas[k - 1]) / (p.knot_times[k] - p.knot_times[k - 1]);
      EXPECT_LE(rate, 5 * mean + 1e-9) << p.Describe();
      top_segment = std::max(top_segment, rate);
    }
    const TiltProfile f = p.Profile();
    double top = 0.0;
    for (int k = 0; k < 3000; ++k) {
      const double t = p.tilt_seconds * k / 3000.0, h = 1e-5;
      top = std::max(top, (f(t + h) - f(t)) / h);
    }
    EXPECT_LE(top, 1.5 * top_segment * (1 + 1e-3)) << p.Describe();
    fastest = std::max(fastest, top);
  }
  std::printf("fastest tilt rate over 200 pours: %.0f deg/s\n", RadToDeg(fastest));
}

TEST(PoursTest, TiltProfileInterpolatesWithoutOvershoot) {
  const TiltProfile f({0, 1, 2, 3}, {0, 0, 1, 1});
  EXPECT_EQ(f(0.5), 0.0);  // flat segments stay flat
  EXPECT_EQ(f(2.5), 1.0);
  EXPECT_NEAR(f(1.5), 0.5, 1e-12);
  for (int k = 0; k <= 300; ++k) {
    const double v = f(k / 100.0);
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
  }
  EXPECT_THROW(TiltProfile({0, 1}, {1, std::nan("")}), InputError);
  EXPECT_THROW(TiltProfile({0, 0}, {0, 1}), InputError);
}

}  // namespace
}  // namespace pourplan::identify
