// laser_scan_test.cc — Scan validation, bad beams, the RPLIDAR convention, circularity.
#include "engine/perception/laser_scan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/common/angles.h"

namespace uavm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

LaserScan FullCircle(int n, double r) {
  LaserScan s;
  s.angle_min = -kPi;
  s.angle_increment = kTwoPi / n;
  s.ranges.assign(n, r);
  return s;
}

TEST(PrepareScan, PointsFollowEquations31And32) {
  LaserScan s = FullCircle(1067, 3.0);
  s.ranges[100] = 7.5;
  PreparedScan p;
  ASSERT_EQ(PrepareScan(s, {}, &p, nullptr), ScanRejection::kNone);
  ASSERT_EQ(p.size(), 1067);
  for (int i : {0, 100, 533, 1066}) {
    const double th = s.angle_min + i * s.angle_increment;
    EXPECT_NEAR(p.points[i].x(), s.ranges[i] * std::cos(th), 1e-9) << i;
    EXPECT_NEAR(p.points[i].y(), s.ranges[i] * std::sin(th), 1e-9) << i;
  }
  EXPECT_TRUE(p.circular);
}

TEST(PrepareScan, BadBeamsBecomeNoReturnAndAreCounted) {
  LaserScan s = FullCircle(360, 2.0);
  s.range_min = 0.15;
  s.range_max = 25.0;
  s.ranges[1] = std::nan("");
  s.ranges[2] = -1.0;
  s.ranges[3] = 0.05;
  s.ranges[4] = 1e9;
  s.ranges[5] = kInf;  // a legitimate "no return"
  s.ranges[6] = 0.0;
  PreparedScan p;
  BeamDefects d;
  ASSERT_EQ(PrepareScan(s, {}, &p, &d), ScanRejection::kNone);
  for (int i = 1; i <= 6; ++i) {
    EXPECT_FALSE(p.HasReturn(i)) << i;
    EXPECT_TRUE(std::isnan(p.points[i].x())) << i;
  }
  EXPECT_TRUE(p.HasReturn(0));
  EXPECT_EQ(d.nan, 1u);
  EXPECT_EQ(d.negative, 1u);
  EXPECT_EQ(d.below_range_min, 2u);
  EXPECT_EQ(d.above_range_max, 1u);
}

TEST(PrepareScan, RejectsMalformedScans) {
  PreparedScan p;
  LaserScan s;
  EXPECT_EQ(PrepareScan(s, {}, &p, nullptr), ScanRejection::kEmpty);
  s = FullCircle(100, 1.0);
  s.angle_increment = 0.0;
  EXPECT_EQ(PrepareScan(s, {}, &p, nullptr), ScanRejection::kBadAngleIncrement);
  s.angle_increment = -0.01;
  EXPECT_EQ(PrepareScan(s, {}, &p, nullptr), ScanRejection::kBadAngleIncrement);
  s.angle_increment = std::nan("");
  EXPECT_EQ(PrepareScan(s, {}, &p, nullptr), ScanRejection::kBadAngleIncrement);
  s = FullCircle(100, 1.0);
  s.angle_min = kInf;
  EXPECT_EQ(PrepareScan(s, {}, &p, nullptr), ScanRejection::kBadAngleMin);
  s = FullCircle(100, 1.0);
  s.angle_increment *= 1.2;  // 432 deg of beams
  EXPECT_EQ(PrepareScan(s, {}, &p, nullptr), ScanRejection::kMoreThanFullCircle);
  s = FullCircle(100, 1.0);
  s.range_max = -1.0;
  EXPECT_EQ(PrepareScan(s, {}, &p, nullptr), ScanRejection::kBadRangeLimits);
  s = FullCircle(20000, 1.0);
  EXPECT_EQ(PrepareScan(s, {}, &p, nullptr), ScanRejection::kTooManyBeams);
  EXPECT_EQ(p.size(), 0);
  EXPECT_STRNE(ToString(ScanRejection::kTooManyBeams), "unknown");
}

TEST(PrepareScan, OpenScanHasNoWrapNeighbours) {
  LaserScan s;
  s.angle_min = -0.5 * kPi;
  s.angle_increment = kPi / 179;
  s.ranges.assign(180, 4.0);
  PreparedScan p;
  ASSERT_EQ(PrepareScan(s, {}, &p, nullptr), ScanRejection::kNone);
  EXPECT_FALSE(p.circular);
  EXPECT_EQ(p.Next(179), -1);
  EXPECT_EQ(p.Prev(0), -1);
  PreparedScan c;
  ASSERT_EQ(PrepareScan(FullCircle(360, 1.0), {}, &c, nullptr), ScanRejection::kNone);
  EXPECT_EQ(c.Next(359), 0);
  EXPECT_EQ(c.Prev(0), 359);
  EXPECT_EQ(c.BeamsBetween(358, 2), 3);
}

TEST(RplidarConvention, ArrayStartsAtTheBack) {
  // The sensor's beam 0 points backwards: a lone return in beam 0 is behind the UAV.
  LaserScan s = FullCircle(400, kInf);
  s.angle_min = 0.0;
  s.ranges[0] = 2.0;
  ApplyRplidarArrayConvention(s);
  PreparedScan p;
  ASSERT_EQ(PrepareScan(s, {}, &p, nullptr), ScanRejection::kNone);
  EXPECT_NEAR(p.points[0].x(), -2.0, 1e-9);
  EXPECT_NEAR(p.points[0].y(), 0.0, 1e-9);
}

TEST(Angles, WrapIntoHalfOpenInterval) {
  EXPECT_NEAR(WrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(-3 * kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(AngleDifference(-kPi + 0.05, kPi - 0.05), 0.1, 1e-12);
}

}  // namespace
}  // namespace uavm
