// dark_gap_verifier_test.cc — Windows onto smoke told from black covers by a look in the
// LiDAR's sensitivity mode.
#include "engine/perception/dark_gap_verifier.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/common/angles.h"
#include "tests/support/facade_scans.h"

namespace uavm {
namespace {

// A gap in a wall y = 5 between x = -1 and 1, seen at altitude 2.
LidarWindowDetection Gap(double z = 2.0) {
  LidarWindowDetection d;
  d.e1 = {1.0, 5.0};
  d.e2 = {-1.0, 5.0};
  d.z = z;
  d.scan_z = z;
  return d;
}

// A full-circle scan from the origin: beams towards the gap return at `through` (the room
// behind, or the cover), none elsewhere (a sunlit facade).
PreparedScan Look(double through) { return test::FacadeWithGap(through, false); }
Pose At(double z) { return test::AtAltitude(z); }

TEST(DarkGapVerifier, AnOpenWindowOntoSmokeIsVerified) {
  DarkGapVerifier v;
  v.AddCandidates({Gap()});
  EXPECT_EQ(v.pending(), 1);
  v.Look(Look(9.0), At(2.0), 10.0);  // the room's back wall 4 m behind the gap
  ASSERT_EQ(v.verified_open().size(), 1u);
  EXPECT_NEAR(v.verified_open()[0].x(), 0.0, 1e-9);
  EXPECT_NEAR(v.verified_open()[0].y(), 5.0, 1e-9);
  EXPECT_NEAR(v.verified_open()[0].z(), 2.0, 1e-9);
  EXPECT_EQ(v.pending(), 0);
  // Seen again in the stability mode, the same gap is no new candidate.
  v.AddCandidates({Gap()});
  EXPECT_EQ(v.pending(), 0);
}

TEST(DarkGapVerifier, ABlackCoverIsNeverVerified) {
  DarkGapVerifier v;
  v.AddCandidates({Gap()});
  v.Look(Look(5.15), At(2.0), 10.0);  // the cover, in the wall's middle plane
  v.Look(Look(std::numeric_limits<double>::infinity()), At(2.0), 10.0);  // a sunlit cover: no return
  EXPECT_TRUE(v.verified_open().empty());
  EXPECT_EQ(v.stats().refused, 2u);
  EXPECT_EQ(v.pending(), 1);  // still waiting (a cover stays closed)
}

// false-safe: the gap's line comes from an earlier scan placed with that scan's pose; the
// look's pose has drifted 0.35 m away from the wall since (GPS-like localisation
// outside, the windy worlds), so a cover in a 0.46 m wall's middle plane (0.23 m behind
// the face) returns 0.58 m behind the remembered line. Not a room behind the window.
TEST(DarkGapVerifier, ACoverLookedAtWithADriftedPoseIsNotVerified) {
  DarkGapVerifier v;
  v.AddCandidates({Gap()});
  v.Look(Look(5.0 + 0.23 + 0.35), At(2.0), 10.0);
  EXPECT_TRUE(v.verified_open().empty());
  EXPECT_EQ(v.stats().refused, 1u);
  // With the former 0.5 m margin the same look verified the cover open.
  DarkGapParams former;
  former.d_behind = 0.5;
  DarkGapVerifier old(former);
  old.AddCandidates({Gap()});
  old.Look(Look(5.0 + 0.23 + 0.35), At(2.0), 10.0);
  EXPECT_EQ(old.verified_open().size(), 1u);
}

// Seen from the side at a grazing angle: a beam crossing the gap's line and hitting a
// cover 0.15 m behind it travels far "behind the line" along the beam, but not in depth.
PreparedScan Oblique(Eigen::Vector2d origin, double behind_y, double half_extent) {
  PreparedScan s;
  const int n = 4000;
  s.angle_min = -kPi;
  s.angle_increment = kTwoPi / n;
  s.circular = true;
  for (int i = 0; i < n; ++i) {
    const double a = s.Bearing(i);
    double r = std::numeric_limits<double>::infinity();
    if (std::sin(a) > 1e-6) {
      const double t = (behind_y - origin.y()) / std::sin(a);
      const double x = origin.x() + t * std::cos(a);
      if (std::abs(x) < half_extent) r = t;
    }
    s.ranges.push_back(r);
    s.points.push_back(std::isfinite(r) ? Eigen::Vector2d(r * std::cos(a), r * std::sin(a)) : Eigen::Vector2d::Zero());
  }
  return s;
}

TEST(DarkGapVerifier, AGrazingLookAtACoverIsNoLookIntoARoom) {
  Pose at;
  at.position = {-6.0, 4.5, 2.0};
  DarkGapVerifier cover;
  cover.AddCandidates({Gap()});
  cover.Look(Oblique(at.position.head<2>(), 5.15, 1.0), at, 10.0);  // the cover spans the opening
  EXPECT_TRUE(cover.verified_open().empty()) << "a cover in the wall's middle plane was taken for the room";
  DarkGapVerifier room;
  room.AddCandidates({Gap()});
  room.Look(Oblique(at.position.head<2>(), 9.0, 60.0), at, 10.0);  // a room (a long back wall) behind it
  EXPECT_EQ(room.verified_open().size(), 1u);
}

TEST(DarkGapVerifier, OnlyAScanThroughTheSameOpeningLooks) {
  DarkGapVerifier v;
  v.AddCandidates({Gap(2.0)});
  v.Look(Look(9.0), At(7.0), 10.0);  // another floor's window at the same x, y
  EXPECT_TRUE(v.verified_open().empty());
  EXPECT_EQ(v.stats().looked_at, 0u);
  // Unlooked-at gaps expire.
  for (int i = 0; i < DarkGapParams().max_age_scans + 1; ++i) v.NextScan();
  EXPECT_EQ(v.pending(), 0);
}

}  // namespace
}  // namespace uavm
