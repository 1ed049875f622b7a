// closed_opening_test.cc — Issue 10, command check: an opening a scan that sees black
// found closed (a surface across it) is remembered with its plane and extent, and no
// trajectory may cross it; the bumper checks the latest scans of both LiDAR modes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/command/command_check.h"
#include "engine/common/angles.h"
#include "engine/perception/dark_gap_verifier.h"
#include "engine/planning/bumper.h"
#include "tests/support/facade_scans.h"

namespace uavm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

PreparedScan Facade(double through, bool wall = true) { return test::FacadeWithGap(through, wall); }
Pose At(double z) { return test::AtAltitude(z); }

// The dark gap Alg. 4 refused there, matched to an a-priori window 2 m x 2 m at z = 2.
LidarWindowDetection Gap() {
  LidarWindowDetection d;
  d.e1 = {1.0, 5.0};
  d.e2 = {-1.0, 5.0};
  d.z = 2.0;
  d.scan_z = 2.0;
  d.apriori_index = 0;
  return d;
}

const std::vector<AprioriWindow> kApriori = {{2.0, 2.0, 2.0}};

// The same opening as a window estimate (normal along +y, away from the UAV).
EstimateForLinking Estimate(int id, double z = 2.0) {
  EstimateForLinking e;
  e.id = id;
  e.geometry.center = {0, 5, z};
  e.geometry.yaw = kPi / 2;
  e.geometry.width = 2.0;
  e.geometry.height = 2.0;
  return e;
}

TEST(ClosedOpening, ACoverAcrossADarkGapIsRememberedWithItsPlaneAndExtent) {
  DarkGapVerifier v;
  v.AddCandidates({Gap()}, &kApriori);
  v.Look(Facade(5.1), At(2.0), 10.0);  // a cover 0.1 m behind the face
  ASSERT_EQ(v.closed().size(), 1u);
  const ClosedOpening& c = v.closed()[0];
  EXPECT_NEAR(c.z_min, 1.0, 1e-9);
  EXPECT_NEAR(c.z_max, 3.0, 1e-9);
  EXPECT_NEAR(0.5 * (c.e1 + c.e2).y(), 5.0, 1e-9);
  EXPECT_NEAR((c.e1 - c.e2).norm(), 2.0, 1e-9);
  EXPECT_EQ(c.estimate_id, -1);
  EXPECT_EQ(v.stats().closed, 1u);
  // A later look that finds the room behind it forgets it (and verifies the gap).
  v.Look(Facade(9.0), At(2.0), 10.0);
  EXPECT_TRUE(v.closed().empty());
  EXPECT_EQ(v.verified_open().size(), 1u);
}

TEST(ClosedOpening, NoReturnIsNoCover) {
  // Sunlit, or beyond reach: the opening is refused as open but not found closed.
  DarkGapVerifier v;
  v.AddCandidates({Gap()}, &kApriori);
  v.Look(Facade(kInf), At(2.0), 10.0);
  EXPECT_EQ(v.stats().refused, 1u);
  EXPECT_TRUE(v.closed().empty());
  // Beyond black_range the beams say nothing at all.
  v.Look(Facade(5.1), At(2.0), 4.0);
  EXPECT_TRUE(v.closed().empty());
}

TEST(ClosedOpening, AnEstimateWithASurfaceAcrossItIsClosed) {
  DarkGapVerifier v;
  v.LookAtEstimates(Facade(9.0), At(2.0), 10.0, {Estimate(7)});  // open: nothing
  EXPECT_TRUE(v.closed().empty());
  v.LookAtEstimates(Facade(5.2), At(2.0), 10.0, {Estimate(7)});
  ASSERT_EQ(v.closed().size(), 1u);
  EXPECT_EQ(v.closed()[0].estimate_id, 7);
  EXPECT_NEAR(v.closed()[0].z_min, 1.0, 1e-9);
  // Seen again: still one.
  v.LookAtEstimates(Facade(5.2), At(2.0), 10.0, {Estimate(7)});
  EXPECT_EQ(v.closed().size(), 1u);
  // A scan plane below the estimate's sill says nothing of it.
  DarkGapVerifier below;
  below.LookAtEstimates(Facade(5.2), At(2.0), 10.0, {Estimate(8, 4.0)});
  EXPECT_TRUE(below.closed().empty());
}

TEST(ClosedOpening, ReturnsAtAJambOnlyDoNotClose) {
  // Returns at the line over only the opening's left quarter (a frame, a jamb seen at a
  // slant, an estimate half on the wall): not across it.
  PreparedScan s = Facade(9.0);
  for (int i = 0; i < s.size(); ++i) {
    if (!s.HasReturn(i)) continue;
    const Eigen::Vector2d p = s.points[i];
    if (p.y() > 8.0 && p.x() * 5.0 / p.y() < -0.5) {
      const double r = 5.05 / std::sin(std::atan2(p.y(), p.x()));
      s.ranges[static_cast<std::size_t>(i)] = r;
      s.points[static_cast<std::size_t>(i)] = p.normalized() * r;
    }
  }
  DarkGapVerifier v;
  v.LookAtEstimates(s, At(2.0), 10.0, {Estimate(3)});
  EXPECT_TRUE(v.closed().empty());
}

TrajectoryReference Line(const Eigen::Vector3d& from, const Eigen::Vector3d& to, int n = 40) {
  TrajectoryReference r;
  r.dt = 0.2;
  for (int i = 1; i <= n; ++i) {
    const Eigen::Vector3d p = from + (to - from) * (static_cast<double>(i) / n);
    r.Push({p.x(), p.y(), p.z(), 0.0});
  }
  return r;
}

TEST(ClosedOpening, TheCommandCheckRefusesAStepThroughIt) {
  const std::vector<ClosedOpening> closed = {{{1.0, 5.0}, {-1.0, 5.0}, 1.0, 3.0, 4}};
  CommandSurroundings around;
  around.closed = &closed;
  CommandLimits limits;
  const Eigen::Vector3d uav(0, 3, 2);
  const std::string why = CheckTrajectory(Line(uav, {0, 7, 2}), uav, limits, around);
  EXPECT_NE(why.find("cross an opening known to be closed at (0, 5, 2)"), std::string::npos) << why;
  EXPECT_NE(why.find("estimate 4"), std::string::npos) << why;
  // Without the memory the same line passes (the command check alone).
  EXPECT_EQ(CheckTrajectory(Line(uav, {0, 7, 2}), uav, limits), "");
  // Beside it, above it, up to it and back: not through it.
  EXPECT_EQ(CheckTrajectory(Line({1.5, 3, 2}, {1.5, 7, 2}), {1.5, 3, 2}, limits, around), "");
  EXPECT_EQ(CheckTrajectory(Line({0, 3, 3.5}, {0, 7, 3.5}), {0, 3, 3.5}, limits, around), "");
  EXPECT_EQ(CheckTrajectory(Line(uav, {0, 4.8, 2}), uav, limits, around), "");
  // The first step (from the UAV to point 1) counts too.
  TrajectoryReference one;
  one.dt = 0.5;
  one.Push({0, 5.3, 2, 0});
  const std::string first = CheckTrajectory(one, {0, 4.7, 2}, limits, around);
  EXPECT_NE(first.find("the step from the UAV to point 1"), std::string::npos) << first;
}

TEST(ClosedOpening, CrossingIsWithinTheRectangleOnly) {
  const ClosedOpening c{{1.0, 5.0}, {-1.0, 5.0}, 1.0, 3.0, -1};
  Eigen::Vector3d at;
  EXPECT_TRUE(CrossesOpening({0.9, 4, 1.1}, {0.9, 6, 1.1}, c, &at));
  EXPECT_NEAR(at.y(), 5.0, 1e-12);
  EXPECT_FALSE(CrossesOpening({1.1, 4, 2}, {1.1, 6, 2}, c));   // beside
  EXPECT_FALSE(CrossesOpening({0, 4, 0.9}, {0, 6, 0.9}, c));   // below the sill
  EXPECT_FALSE(CrossesOpening({0, 4, 2}, {0, 4.99, 2}, c));    // short of it
  EXPECT_FALSE(CrossesOpening({0, 5, 1}, {0, 5, 3}, c));       // along its plane, vertically
  EXPECT_TRUE(CrossesOpening({0, 6, 2.5}, {0, 4, 1.5}, c));    // from the other side, sloping
}

// A scan from the origin whose only returns are a wall y = 2 between x = -1 and 1.
PreparedScan WallAhead(bool present) {
  PreparedScan s;
  const int n = 721;
  s.angle_min = -kPi;
  s.angle_increment = kTwoPi / n;
  s.circular = true;
  for (int i = 0; i < n; ++i) {
    const double a = s.Bearing(i);
    double r = kInf;
    if (present && std::sin(a) > 0.1 && std::abs(2.0 * std::cos(a) / std::sin(a)) < 1.0) r = 2.0 / std::sin(a);
    s.ranges.push_back(r);
    s.points.push_back(std::isfinite(r) ? Eigen::Vector2d(r * std::cos(a), r * std::sin(a)) : Eigen::Vector2d::Zero());
  }
  return s;
}

TEST(BumperModes, TheOtherModesLatestScanStands) {
  Pose at;
  at.position = {0, 0, 2};
  auto cut = [&](Bumper& b) {
    TrajectoryReference ref = Line({0, 0, 2}, {0, 3, 2});
    return b.Cut({0, 0, 2}, &ref).first_violation >= 0;
  };
  // A black cover the stability mode cannot see: one sensitivity scan, then stability ones.
  Bumper black;
  black.SetScan(WallAhead(true), at, true);
  for (int k = 0; k < 10; ++k) black.SetScan(WallAhead(false), at, false);
  EXPECT_TRUE(cut(black));
  // A sunlit wall the sensitivity mode outside is blind to: one stability scan, then more
  // sensitivity scans than scans_kept (one memory of three scans forgot it).
  Bumper sunlit;
  sunlit.SetScan(WallAhead(true), at, false);
  for (int k = 0; k < 10; ++k) sunlit.SetScan(WallAhead(false), at, true);
  EXPECT_TRUE(cut(sunlit));
  // Not for ever: after max_age_scans scans the pose they were placed with has drifted.
  BumperParams p;
  p.max_age_scans = 8;
  Bumper old(p);
  old.SetScan(WallAhead(true), at, false);
  for (int k = 0; k < 8; ++k) old.SetScan(WallAhead(false), at, true);
  EXPECT_FALSE(cut(old));
  // Within one mode, only the latest scans_kept count, as before.
  Bumper same;
  same.SetScan(WallAhead(true), at, false);
  for (int k = 0; k < 3; ++k) same.SetScan(WallAhead(false), at, false);
  EXPECT_FALSE(cut(same));
}

}  // namespace
}  // namespace uavm
