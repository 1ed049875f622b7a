// altitude_filter_test.cc — Obstacles, window passages and tilt (thesis 4.3, Fig. 5.3).
#include "engine/estimation/altitude_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "engine/estimation/median_filter.h"

namespace uavm {
namespace {

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

TEST(MedianFilter, FlagsValuesFarFromTheWindowMedian) {
  MedianFilter f(5, 0.1);
  for (double v : {1.0, 1.01, 0.99, 1.02, 1.0}) EXPECT_TRUE(f.Check(v, true));
  EXPECT_NEAR(f.median(), 1.0, 1e-12);
  EXPECT_FALSE(f.Check(2.0, true));  // an edge
  EXPECT_FALSE(f.Check(2.0, true));
  EXPECT_FALSE(f.Check(2.0, true));
  EXPECT_TRUE(f.Check(2.0, true));   // the median has moved to the new level
  MedianFilter stable(3, 0.1);
  EXPECT_FALSE(stable.Check(1.0, false));  // no evidence while filling
}

// Flight at a constant 3 m over flat ground with a 1 m high box in the middle.
TEST(AltitudeFilter, OutputIgnoresABoxBelowOutside) {
  AltitudeFilter f;
  std::mt19937_64 rng(2);
  std::normal_distribution<double> noise(0.0, 0.01);
  double worst = 0.0;
  for (int i = 0; i < 1500; ++i) {  // 30 s at 50 Hz, 0.5 m/s: box from 6 s to 14 s
    const double x = 0.5 * i / 50.0;
    const double floor = (x > 3.0 && x < 7.0) ? 1.0 : 0.0;
    const double out = f.Update(3.0 - floor + noise(rng), kNone, 0.0, 0.0);
    worst = std::max(worst, std::abs(out - 3.0));
  }
  EXPECT_LT(worst, 0.05);
  EXPECT_GE(f.stats().edges, 2u);
}

TEST(AltitudeFilter, FollowsRealClimbs) {
  AltitudeFilter f;
  double out = 0.0;
  for (int i = 0; i < 500; ++i) {  // climb from 1 m to 6 m at 0.5 m/s, then hold
    const double z = std::min(6.0, 1.0 + 0.5 * i / 50.0);
    out = f.Update(z, kNone, 0.0, 0.0);
    EXPECT_NEAR(out, z, 0.05) << i;
  }
  EXPECT_NEAR(out, 6.0, 0.01);
}

// Ground outside at 0; a first floor at 3.0 m with its ceiling at 5.3 m; the UAV at
// 4.0 m flies in over the sill, climbs 0.3 m inside, passes over a 0.5 m crate, and flies
// out again. The output must stay on the true altitude above the outside ground.
TEST(AltitudeFilter, WindowPassageStaysContinuousAndLeavingResetsTheOffset) {
  AltitudeFilterParams p;
  p.room_height = 2.3;
  AltitudeFilter f(p);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> noise(0.0, 0.01);
  double worst = 0.0;
  bool used_upper = false;
  const int n = 50 * 60;
  for (int i = 0; i < n; ++i) {
    const double t = i / 50.0;
    // x: outside until 10 s, inside 10-40 s, outside after.
    const bool inside = t >= 10.0 && t < 40.0;
    double z = 4.0;
    if (t > 15.0 && t < 21.0) z = 4.0 + 0.05 * (t - 15.0);  // slow climb 0.3 m
    if (t >= 21.0) z = 4.3;
    double floor = inside ? 3.0 : 0.0;
    if (t >= 9.8 && t < 10.0) floor = 2.5;  // the sill / wall top seen while passing
    if (t > 25.0 && t < 28.0) floor = 3.5;  // the crate
    const double lower = z - floor + noise(rng);
    const double upper = inside ? 5.3 - z + noise(rng) : kNone;
    if (t >= 10.0 && t < 10.02) f.SetInside(true);
    if (t >= 40.0 && t < 40.02) f.SetInside(false);
    const double out = f.Update(lower, upper, 0.0, 0.0);
    used_upper = used_upper || f.using_upper();
    worst = std::max(worst, std::abs(out - z));
    if (t > 50.0) {
      // Outside again over the ground it started above: no offset left.
      EXPECT_NEAR(f.altitude_offset(), 0.0, 0.06) << t;
    }
  }
  EXPECT_TRUE(used_upper);
  EXPECT_LT(worst, 0.08);
  EXPECT_FALSE(f.using_upper());
}

TEST(AltitudeFilter, TiltIsCompensated) {
  AltitudeFilter f;
  double out = 0.0;
  for (int i = 0; i < 100; ++i) {
    const double roll = 0.2 * std::sin(i * 0.1), pitch = 0.15;
    out = f.Update(2.0 / (std::cos(roll) * std::cos(pitch)), kNone, roll, pitch);
    EXPECT_NEAR(out, 2.0, 1e-9);
  }
}

TEST(AltitudeFilter, MissingReadingsHoldTheLastOutput) {
  AltitudeFilter f;
  EXPECT_TRUE(std::isnan(f.Update(kNone, kNone, 0.0, 0.0)));  // nothing yet
  for (int i = 0; i < 20; ++i) f.Update(2.0, kNone, 0.0, 0.0);
  for (double bad : {kNone, -1.0, 0.0, 100.0, std::numeric_limits<double>::infinity()})
    EXPECT_DOUBLE_EQ(f.Update(bad, bad, 0.0, 0.0), 2.0);
  EXPECT_DOUBLE_EQ(f.Update(2.0, kNone, kNone, 0.0), 2.0);  // NaN attitude
  EXPECT_DOUBLE_EQ(f.Update(2.0, kNone, 1.2, 0.0), 2.0);    // too tilted to trust
  EXPECT_GE(f.stats().lower_missing, 7u);
}


// Inside, a single reading of something under the ceiling (a lintel as the UAV passes an
// opening, a beam, a lamp) is refused by the upper median filter; the next ceiling reading
// must be differenced against the last ceiling reading, not against it. (It was: one
// lintel sample at 0.47 m under a 1.9 m ceiling dropped the altitude by 1.43 m, and the
// UAV that had left through an unknown window thought itself on the ground.)
TEST(AltitudeFilter, AnUpperReadingTheMedianRefusedIsNotDifferencedAgainst) {
  for (int lintel_samples : {1, 2, 3}) {
    AltitudeFilter f;
    f.SetInside(true);
    double out = 0.0;
    for (int i = 0; i < 100; ++i) out = f.Update(1.4, 1.9, 0.0, 0.0);
    ASSERT_NEAR(out, 1.4, 1e-9);
    for (int i = 0; i < lintel_samples; ++i) f.Update(1.4, 0.47, 0.0, 0.0);
    for (int i = 0; i < 20; ++i) out = f.Update(1.4, 1.9, 0.0, 0.0);
    EXPECT_NEAR(out, 1.4, 1e-9) << lintel_samples << " lintel sample(s)";
  }
}

// Hovering in a window's opening, straddling the sill: the lower rangefinder's beam falls
// now on the ground outside, now on the sill, now on the floor inside (and on a sill below),
// in no order, and the upper one now on the lintel, now on the sky. The UAV does not move;
// neither may the output, however the readings alternate.
TEST(AltitudeFilter, ReadingsAlternatingBetweenSurfacesBelowDoNotMoveTheOutput) {
  const double z = 5.2;                                 // above the ground outside
  const double surfaces[] = {0.0, 0.0, 4.35, 3.5, 0.85, 3.2};  // ground, sill, floor inside, a sill below, a desk
  for (bool inside : {false, true}) {
    AltitudeFilter f;
    double out = 0.0;
    for (int i = 0; i < 100; ++i) out = f.Update(z, kNone, 0.0, 0.0);
    ASSERT_NEAR(out, z, 1e-9);
    f.SetInside(inside);
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<int> pick(0, 5), run(1, 4);
    // Each edge's offset carries the noise of two readings (Alg. 5 line 3), a random walk
    // over the ~400 edges of this test: 0.3 m at the rangefinder's 1 cm, 0.06 m at 2 mm.
    std::normal_distribution<double> noise(0.0, 0.002);
    std::bernoulli_distribution lintel(0.5);
    double worst = 0.0;
    for (int i = 0; i < 1000;) {
      const double below = surfaces[pick(rng)];
      for (int n = run(rng); n > 0 && i < 1000; --n, ++i) {
        out = f.Update(z - below + noise(rng), lintel(rng) ? 0.85 : kNone, 0.0, 0.0);
        worst = std::max(worst, std::abs(out - z));
      }
    }
    EXPECT_LT(worst, 0.15) << (inside ? "inside" : "outside");
  }
}

}  // namespace
}  // namespace uavm
