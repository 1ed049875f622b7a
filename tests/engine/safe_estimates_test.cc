// safe_estimates_test.cc — A SAFE estimate is an open window the UAV can fly through
// (issue 11): the opening check (perpendicular SPACE_IS_EMPTY, divided windows as their
// parts), windows seen through another opening, the dark-gap looks that could not have
// seen a cover, the estimator's passable width, the corridor check and the bumper's
// memory of thin returns.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "engine/common/angles.h"
#include "engine/estimation/window_estimator.h"
#include "engine/engine_pipeline.h"
#include "engine/perception/dark_gap_verifier.h"
#include "engine/perception/lidar_window_detector.h"
#include "engine/perception/opening_check.h"
#include "engine/planning/bumper.h"
#include "engine/planning/corridor_check.h"

namespace uavm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Segment {
  Eigen::Vector2d a, b;
};

// A full-circle scan (1067 beams, as the stability mode) from `origin` (yaw 0: UAV frame
// = world frame shifted) of the segments: each beam returns at the nearest one it hits.
PreparedScan Cast(const Eigen::Vector2d& origin, const std::vector<Segment>& scene, int n = 1067) {
  PreparedScan s;
  s.angle_min = -kPi;
  s.angle_increment = kTwoPi / n;
  s.circular = true;
  for (int i = 0; i < n; ++i) {
    const double a = s.Bearing(i);
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    double best = kInf;
    for (const Segment& g : scene) {
      const Eigen::Vector2d q = g.b - g.a, p = g.a - origin;
      const double den = d.x() * q.y() - d.y() * q.x();
      if (std::abs(den) < 1e-12) continue;
      const double t = (p.x() * q.y() - p.y() * q.x()) / den;
      const double u = (p.x() * d.y() - p.y() * d.x()) / den;
      if (t > 1e-6 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
    }
    s.ranges.push_back(best);
    s.points.push_back(std::isfinite(best) ? Eigen::Vector2d(best * d) : Eigen::Vector2d::Zero());
  }
  return s;
}

Pose At(const Eigen::Vector2d& p, double z = 2.0) {
  Pose pose;
  pose.position = {p.x(), p.y(), z};
  return pose;
}

int BeamOf(const PreparedScan& s, const Eigen::Vector2d& origin, const Eigen::Vector2d& p) {
  const double a = std::atan2(p.y() - origin.y(), p.x() - origin.x());
  int i = static_cast<int>(std::lround((a - s.angle_min) / s.angle_increment));
  return ((i % s.size()) + s.size()) % s.size();
}

// A detection of the opening between x0 and x1 in the wall y = wall_y, as Alg. 4 reports it.
LidarWindowDetection Detection(const PreparedScan& s, const Eigen::Vector2d& origin, double x0, double x1,
                               double wall_y) {
  LidarWindowDetection d;
  d.e1 = {x1, wall_y};
  d.e2 = {x0, wall_y};
  d.beam1 = BeamOf(s, origin, d.e1);
  d.beam2 = BeamOf(s, origin, d.e2);
  d.z = d.scan_z = 2.0;
  d.apriori_index = 0;
  return d;
}

// A wall y = 5 with an opening from x = -1.05 to 1.05, a room's back wall at y = 9.
std::vector<Segment> Facade(double x0 = -1.05, double x1 = 1.05) {
  return {{{-10, 5}, {x0, 5}}, {{x1, 5}, {10, 5}}, {{-10, 9}, {10, 9}}};
}

TEST(OpeningCheck, AnOpenWindowIsReportedAsItIs) {
  const Eigen::Vector2d o(0, 0);
  const PreparedScan s = Cast(o, Facade());
  std::vector<LidarWindowDetection> out;
  OpeningCheckStats stats;
  EXPECT_EQ(CheckOpening(s, At(o), false, Detection(s, o, -1.05, 1.05, 5), {}, {}, &out, &stats), 1);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR((out[0].e1 - out[0].e2).norm(), 2.1, 1e-9);
}

TEST(OpeningCheck, ADividedWindowIsTwoSashesTooNarrowToFlyThrough) {
  // Two 1.0 m sashes either side of a 0.1 m mullion in the wall's plane, seen face-on
  // from 5 m: the mullion is one or two beams.
  const Eigen::Vector2d o(0, 0);
  std::vector<Segment> scene = Facade();
  scene.push_back({{-0.05, 5.0}, {0.05, 5.0}});
  const PreparedScan s = Cast(o, scene);
  std::vector<LidarWindowDetection> out;
  OpeningCheckStats stats;
  EXPECT_EQ(CheckOpening(s, At(o), false, Detection(s, o, -1.05, 1.05, 5), {}, {}, &out, &stats), 0);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(stats.refused_blocked, 1u);
  // A mullion off-centre leaves a 1.6 m part: reported on its own, at its own width.
  scene.back() = {{0.45, 5.0}, {0.55, 5.0}};
  const PreparedScan s2 = Cast(o, scene);
  EXPECT_EQ(CheckOpening(s2, At(o), false, Detection(s2, o, -1.05, 1.05, 5), {}, {}, &out, &stats), 1);
  ASSERT_EQ(out.size(), 1u);
  const double w = (out[0].e1 - out[0].e2).norm();
  EXPECT_GT(w, 1.4);
  EXPECT_LT(w, 1.55);
  EXPECT_LT(0.5 * (out[0].e1 + out[0].e2).x(), -0.2);  // the west part
}

TEST(OpeningCheck, AnObstacleCloseBehindBlocksButAFarOneDoesNot) {
  const Eigen::Vector2d o(0, 0);
  std::vector<Segment> scene = Facade();
  scene.push_back({{-0.3, 5.6}, {0.3, 5.6}});  // a post 0.6 m behind the opening
  const PreparedScan s = Cast(o, scene);
  std::vector<LidarWindowDetection> out;
  OpeningCheckStats stats;
  EXPECT_EQ(CheckOpening(s, At(o), false, Detection(s, o, -1.05, 1.05, 5), {}, {}, &out, &stats), 0);
  scene.back() = {{-0.3, 7.0}, {0.3, 7.0}};  // 2 m behind: the room, not the opening
  const PreparedScan s2 = Cast(o, scene);
  EXPECT_EQ(CheckOpening(s2, At(o), false, Detection(s2, o, -1.05, 1.05, 5), {}, {}, &out, &stats), 1);
}

TEST(OpeningCheck, AnObliqueShutterInAThickWallIsNoOpening) {
  // A closed shutter 0.15 m behind the wall's face, seen at ~49 deg: along the beam it is
  // 0.23 m behind the line (more than d_beyond_outside = 0.2), perpendicular 0.15 m.
  const Eigen::Vector2d o(-5.75, 0.0);
  const std::vector<Segment> scene = {{{-10, 5}, {-1, 5}}, {{1, 5}, {10, 5}}, {{-1, 5.15}, {1, 5.15}}};
  const PreparedScan s = Cast(o, scene);
  std::vector<LidarWindowDetection> out;
  OpeningCheckStats stats;
  EXPECT_EQ(CheckOpening(s, At(o), false, Detection(s, o, -1.0, 1.0, 5), {}, {}, &out, &stats), 0);
  EXPECT_EQ(stats.refused_recess, 1u);
  // The same opening open (a room behind) from the same place passes.
  const PreparedScan open = Cast(o, Facade(-1.0, 1.0));
  EXPECT_EQ(CheckOpening(open, At(o), false, Detection(open, o, -1.0, 1.0, 5), {}, {}, &out, &stats), 1);
}

TEST(OpeningCheck, ACoversPartBeyondBlackRangeIsNotSeenOpen) {
  // Branch false-safe-2 (multi_floor 43 of the campaign): a black cover 2.6 m wide in the
  // middle plane of a 0.46 m wall (0.23 m behind the face), seen from 9.6-11 m in the
  // sensitivity mode outside with no sun. Its near part returns (black to 10 m), its far
  // part does not: the near returns cut the opening, and the far part, 1.8 m of beams
  // with no return, was reported as a passable window.
  const Eigen::Vector2d o(-9.0, 0.0);
  const double x0 = -1.3, x1 = 1.3, face = 5.0, cover = 5.23, inner = 5.46;
  std::vector<Segment> scene = {{{-12, face}, {x0, face}}, {{x1, face}, {12, face}},  // the facade
                                {{x0, face}, {x0, inner}}, {{x1, face}, {x1, inner}},  // the reveals
                                {{x0, cover}, {x1, cover}}};
  PreparedScan s = Cast(o, scene);
  int on_cover = 0, blanked = 0;
  for (int i = 0; i < s.size(); ++i) {
    if (!s.HasReturn(i) || std::abs(s.points[i].y() + o.y() - cover) > 1e-6) continue;
    ++on_cover;
    if (s.ranges[i] > 10.0) {  // black_range: the sensitivity mode sees black only so far
      s.ranges[i] = kInf;
      ++blanked;
    }
  }
  ASSERT_GT(on_cover - blanked, 3);  // the near part returns
  ASSERT_GT(blanked, 3);             // the far part does not
  const LidarWindowDetection det = Detection(s, o, x0, x1, face);
  SpaceIsEmptyThresholds outside;
  outside.black_reach = 0.0;  // outside, no scan vouches for "no return = open"
  std::vector<LidarWindowDetection> out;
  OpeningCheckStats stats;
  EXPECT_EQ(CheckOpening(s, At(o), false, det, {}, outside, &out, &stats), 0);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(stats.refused_unseen, 1u);
  // The stability mode sees none of the cover: the beams between the far reveal's returns
  // and the near jamb return nothing, and are no evidence either.
  PreparedScan blind = Cast(o, scene);
  for (int i = 0; i < blind.size(); ++i)
    if (blind.HasReturn(i) && std::abs(blind.points[i].y() + o.y() - cover) < 1e-6) blind.ranges[i] = kInf;
  EXPECT_EQ(CheckOpening(blind, At(o), false, Detection(blind, o, x0, x1, face), {}, outside, &out, &stats), 0);
  // The same opening open onto a room: its beams return from the back wall, and it passes
  // (with or without a reach for black).
  scene.back() = {{-12, 9}, {12, 9}};
  const PreparedScan open = Cast(o, scene);
  EXPECT_EQ(CheckOpening(open, At(o), false, Detection(open, o, x0, x1, face), {}, outside, &out, &stats), 1);
  // A window onto smoke verified open (reach infinite): no return is open space.
  SpaceIsEmptyThresholds verified;
  EXPECT_EQ(CheckOpening(blind, At(o), false, Detection(blind, o, x0, x1, face), {}, verified, &out, &stats), 1);
}

TEST(SeenThrough, AFarWallsWindowSeenThroughANearOpening) {
  LidarWindowDetection near, far;
  near.e1 = {-1.5, -6.0};
  near.e2 = {-3.5, -6.0};
  far.e1 = {-3.5, 5.7};
  far.e2 = {-1.5, 5.7};
  const Pose outside = At({-2.5, -20.0});
  EXPECT_TRUE(SeenThrough(far, near, outside));
  EXPECT_FALSE(SeenThrough(near, far, outside));
  EXPECT_FALSE(SeenThrough(near, near, outside));
  // Beside the near opening, not through it.
  far.e1 = {4.5, 5.7};
  far.e2 = {6.5, 5.7};
  EXPECT_FALSE(SeenThrough(far, near, outside));
}

LidarWindowDetection Gap() {
  LidarWindowDetection d;
  d.e1 = {1.0, 5.0};
  d.e2 = {-1.0, 5.0};
  d.z = d.scan_z = 2.0;
  return d;
}

TEST(DarkGapVerifier, ALookFromBeyondBlackRangeGivesNoVerdict) {
  // A room behind the gap, but the look is 12 m away: a cover there would not have been
  // seen either, so the returns from behind are not asked for.
  const Eigen::Vector2d o(0.0, -7.0);
  const PreparedScan s = Cast(o, Facade(-1.0, 1.0));
  DarkGapVerifier v;
  v.AddCandidates({Gap()});
  v.Look(s, At(o), 10.0);
  EXPECT_TRUE(v.verified_open().empty());
  EXPECT_EQ(v.stats().looked_at, 0u);
  EXPECT_GT(v.stats().out_of_reach, 0u);
  v.Look(s, At(o), 25.0);  // in reach
  EXPECT_EQ(v.verified_open().size(), 1u);
}

TEST(DarkGapVerifier, ABeamStoppedShortOfTheGapGivesNoVerdict) {
  // Something in front of the gap (here a wall 2 m in front of it) hides it.
  const Eigen::Vector2d o(0, 0);
  std::vector<Segment> scene = Facade(-1.0, 1.0);
  scene.push_back({{-3, 3}, {3, 3}});
  const PreparedScan s = Cast(o, scene);
  DarkGapVerifier v;
  v.AddCandidates({Gap()});
  v.Look(s, At(o), 10.0);
  EXPECT_EQ(v.stats().looked_at, 0u);
  EXPECT_EQ(v.stats().refused, 0u);
  EXPECT_GT(v.stats().occluded, 0u);
}

TEST(WindowEstimator, AnEstimateNarrowerThanTheUavIsNeverSafe) {
  WindowEstimatorParams p;
  p.k_safe = 10;
  for (double width : {1.0, 2.0}) {
    WindowEstimator est(EstimationMode::kLidarApriori, p, {{width, 1.5, 2.0}});
    for (int k = 0; k <= p.k_safe + 15; ++k) {
      LidarWindowDetection d;
      d.e1 = {0.5 * width, 5.0};
      d.e2 = {-0.5 * width, 5.0};
      d.z = d.scan_z = 2.0;
      d.apriori_index = 0;
      est.AddLidarDetection(d);
      est.Step({0, 0, 2}, 0.05 * k);
    }
    const bool any_safe = !est.estimates().empty() && est.estimates()[0].safe;
    EXPECT_EQ(any_safe, width >= p.min_safe_width) << width;
    EXPECT_EQ(est.Best() != nullptr, width >= p.min_safe_width) << width;
  }
}

TEST(WindowEstimator, AnOpeningSeenOnlyFromInsideIsNotSafeUntilSeenFromOutside) {
  // Branch false-safe-2 (l_shape 84, u_shape 49 of the campaign): from inside, an interior
  // doorway at the window's altitude matched the a-priori width, with the next room
  // behind it, and became a SAFE estimate 5 m from any window. The LiDAR cannot tell it
  // from a window there: the estimate is kept, but safe only once seen from outside.
  WindowEstimatorParams p;
  p.k_safe = 10;
  WindowEstimator est(EstimationMode::kLidarApriori, p, {{1.5, 1.5, 2.0}});
  auto detect = [&](bool inside) {
    LidarWindowDetection d;
    d.e1 = {0.75, 5.0};
    d.e2 = {-0.75, 5.0};
    d.z = d.scan_z = 2.0;
    d.apriori_index = 0;
    d.inside = inside;
    est.AddLidarDetection(d);
  };
  int k = 0;
  for (; k <= 3 * p.k_safe; ++k) {
    detect(true);
    est.Step({0, 0, 2}, 0.05 * k);
  }
  ASSERT_EQ(est.estimates().size(), 1u);  // kept: the exit looks for its window among them
  EXPECT_FALSE(est.estimates()[0].safe);
  EXPECT_EQ(est.Best(), nullptr);
  // Seen from outside (after the flythrough out, say): judged as any other, and safe.
  for (int j = 0; j < 12; ++j, ++k) {
    detect(false);
    est.Step({0, 0, 2}, 0.05 * k);
  }
  ASSERT_EQ(est.estimates().size(), 1u);
  EXPECT_TRUE(est.estimates()[0].safe);
  EXPECT_GT(est.estimates()[0].lidar_detections_outside, 0);
}

TEST(LidarWindowDetector, APairFittingTwoAprioriWindowsAtDifferentAltitudesIsNeverSafeAtEither) {
  // Branch false-safe-2 (windy 45, corner 63, smoke 7 of the campaign): two a-priori
  // windows of nearly the same width (2.23 m) at 0.94 m and 1.56 m, their openings
  // overlapping in height. A scan plane that fits both cannot tell which one it crosses;
  // matched by width alone, the open window (at 0.94 m) was estimated at 1.56 m and SAFE,
  // 0.62 m from its centre — flown at that height, into its lintel. The estimate keeps
  // the 0.35 m common to both openings: too little to pass, never safe.
  const Eigen::Vector2d o(0, 0);
  const PreparedScan prepared = Cast(o, Facade(-1.115, 1.115));
  LaserScan scan;
  scan.angle_min = prepared.angle_min;
  scan.angle_increment = prepared.angle_increment;
  scan.ranges = prepared.ranges;
  LidarWindowDetector detector;
  ASSERT_TRUE(detector.ProcessScan(scan));
  LidarScanContext ctx;
  ctx.uav = At(o, 1.2);
  const std::vector<AprioriWindow> two = {{2.2332, 1.0475, 0.9394}, {2.2312, 0.8849, 1.5598}};
  std::vector<LidarWindowDetection> dets;
  detector.DetectStandalone(two, ctx, &dets);
  ASSERT_EQ(dets.size(), 1u);
  EXPECT_TRUE(dets[0].altitude_ambiguous);
  WindowEstimator est(EstimationMode::kLidarApriori, {}, two);
  for (int k = 0; k <= est.params().k_safe + 1; ++k) {
    est.AddLidarDetection(dets[0]);
    est.Step({0, 0, 1.2}, 0.05 * k);
    for (const WindowEstimate& e : est.estimates()) {
      EXPECT_FALSE(e.safe) << k;
      EXPECT_NEAR(e.x[kCz] - 0.5 * e.x[kHeight], 1.5598 - 0.5 * 0.8849, 1e-9);  // the higher one's sill
      EXPECT_NEAR(e.x[kCz] + 0.5 * e.x[kHeight], 0.9394 + 0.5 * 1.0475, 1e-9);  // the lower one's lintel
    }
    EXPECT_EQ(est.Best(), nullptr);
  }
  // Judged at k_safe: not passable, kept for a probe of which it is (never safe meanwhile).
  ASSERT_EQ(est.estimates().size(), 1u);
  EXPECT_FALSE(est.estimates()[0].safe);
  EXPECT_TRUE(std::isfinite(est.estimates()[0].probe_lo));
  // With one a-priori window, or from a plane only one of them fits, the pair is sure.
  for (const auto& [apriori, z] : {std::pair{std::vector<AprioriWindow>{two[0]}, 1.2}, std::pair{two, 0.2}}) {
    ctx.uav = At(o, z);
    dets.clear();
    detector.DetectStandalone(apriori, ctx, &dets);
    ASSERT_EQ(dets.size(), 1u) << z;
    EXPECT_FALSE(dets[0].altitude_ambiguous) << z;
    EXPECT_NEAR(dets[0].z, 0.9394, 1e-9);
  }
}

// The 2 m window 5 m ahead of the doorway tests, as the estimator would hand it over.
EstimateForLinking TheWindowAhead() {
  EstimateForLinking window;
  window.id = 0;
  window.geometry.center = {0, 5, 2};
  window.geometry.yaw = kPi / 2;
  window.geometry.width = 2.0;
  window.geometry.height = 1.5;
  return window;
}

// The doorway's detection from `o` is kept without estimates, dropped behind the window's.
void ExpectDroppedOnlyBehindTheWindow(const LidarWindowDetector& lidar, const Eigen::Vector2d& o,
                                      const LidarWindowDetection& doorway) {
  const std::vector<EstimateForLinking> estimates = {TheWindowAhead()};
  std::vector<LidarWindowDetection> dets, gaps, scratch;
  OpeningCheckStats stats;
  std::uint64_t seen_through = 0;
  for (const bool with_estimates : {false, true}) {
    dets = {doorway};
    FilterFlightDetections(lidar, At(o), false, false, true, {}, {}, &dets, &gaps, &scratch, &stats, &seen_through,
                           with_estimates ? &estimates : nullptr);
    EXPECT_EQ(dets.size(), with_estimates ? 0u : 1u) << with_estimates;
  }
  EXPECT_EQ(seen_through, 1u);
}

TEST(FilterFlightDetections, ADoorwaySeenThroughTheWindowJustFlownOutOfIsDropped) {
  // Branch false-safe-2 (u_shape 49 of the campaign): just out of the open window (1 m in
  // front of it, too close for the window itself to be a detection), the scans saw the
  // room's doorway 3 m behind it, from outside, and made it a SAFE estimate. The window's
  // estimate stands in for the facade: what lies behind it on the ray is seen through it.
  const Eigen::Vector2d o(0, 4.0);
  const std::vector<Segment> scene = {{{-10, 5}, {-1, 5}}, {{1, 5}, {10, 5}},      // the facade
                                      {{-10, 8}, {-0.7, 8}}, {{0.7, 8}, {10, 8}},  // the doorway's wall
                                      {{-10, 12}, {10, 12}}};                      // the next room
  const PreparedScan prepared = Cast(o, scene);
  LaserScan scan;
  scan.angle_min = prepared.angle_min;
  scan.angle_increment = prepared.angle_increment;
  scan.ranges = prepared.ranges;
  LidarWindowDetector lidar;
  ASSERT_TRUE(lidar.ProcessScan(scan));
  const LidarWindowDetection doorway = Detection(lidar.scan(), o, -0.7, 0.7, 8);
  ExpectDroppedOnlyBehindTheWindow(lidar, o, doorway);
  const std::vector<EstimateForLinking> estimates = {TheWindowAhead()};
  std::vector<LidarWindowDetection> dets, gaps, scratch;
  OpeningCheckStats stats;
  std::uint64_t seen_through = 0;
  // The window itself, detected again, is not behind its own estimate.
  dets = {Detection(lidar.scan(), o, -1.0, 1.0, 5)};
  FilterFlightDetections(lidar, At(o), false, false, true, {}, {}, &dets, &gaps, &scratch, &stats, &seen_through,
                         &estimates);
  EXPECT_EQ(dets.size(), 1u);
}

TEST(FilterFlightDetections, ADoorwaySeenFromTheThresholdOfTheWindowIsDropped) {
  // Generated interior 35, 49, 63, 71, obstacle_behind 35, 53 (branch fsafe-campaign):
  // flying in, the UAV stood in the open window's wall, 0.04-0.31 m from its middle
  // plane, where the mission's "inside" still said outside; the scan saw the room's
  // doorway (or a gap between furniture) 3 m in, the ray to it no longer crossing the
  // window's segment, and the one detection "from outside" made it judged and SAFE.
  const Eigen::Vector2d o(0.2, 5.1);  // in the window, just behind its line y = 5
  const std::vector<Segment> scene = {{{-10, 5}, {-1, 5}}, {{1, 5}, {10, 5}},      // the facade
                                      {{-10, 8}, {-0.7, 8}}, {{0.7, 8}, {10, 8}},  // the doorway's wall
                                      {{-10, 12}, {10, 12}}};                      // the next room
  const PreparedScan prepared = Cast(o, scene);
  LaserScan scan;
  scan.angle_min = prepared.angle_min;
  scan.angle_increment = prepared.angle_increment;
  scan.ranges = prepared.ranges;
  LidarWindowDetector lidar;
  ASSERT_TRUE(lidar.ProcessScan(scan));
  const LidarWindowDetection doorway = Detection(lidar.scan(), o, -0.7, 0.7, 8);
  LidarWindowDetection window_line;
  window_line.e1 = {1, 5};
  window_line.e2 = {-1, 5};
  EXPECT_FALSE(SeenThrough(doorway, window_line, At(o)));  // the ray starts behind the line
  EXPECT_TRUE(SeenFromThreshold(doorway, window_line, At(o)));
  EXPECT_FALSE(SeenFromThreshold(window_line, window_line, At(o)));  // the window itself
  EXPECT_FALSE(SeenFromThreshold(doorway, window_line, At({0.2, 3.5})));  // 1.5 m out: not in it
  EXPECT_FALSE(SeenFromThreshold(doorway, window_line, At({3.0, 5.1})));  // in the wall, 2 m aside
  ExpectDroppedOnlyBehindTheWindow(lidar, o, doorway);
  const std::vector<EstimateForLinking> estimates = {TheWindowAhead()};
  std::vector<LidarWindowDetection> dets, gaps, scratch;
  OpeningCheckStats stats;
  std::uint64_t seen_through = 0;
  // Generated obstacle_behind 37, 64: the window itself (or the room's furniture just
  // behind its line) seen from its threshold is kept, but not as seen from outside: an
  // estimate the LiDAR saw only from inside and from there turned SAFE after the exit.
  EXPECT_TRUE(WithinThreshold(window_line, At(o), 1.0));
  EXPECT_FALSE(WithinThreshold(window_line, At({0.2, 3.5}), 1.0));
  for (const double y : {4.4, 3.5}) {  // 0.6 m and 1.5 m out of the window's line
    const Eigen::Vector2d from(0.2, y);
    const PreparedScan near = Cast(from, scene);
    scan.ranges = near.ranges;
    ASSERT_TRUE(lidar.ProcessScan(scan));
    dets = {Detection(lidar.scan(), from, -1.0, 1.0, 5)};
    FilterFlightDetections(lidar, At(from), false, false, true, {}, {}, &dets, &gaps, &scratch, &stats,
                           &seen_through, nullptr);
    ASSERT_EQ(dets.size(), 1u) << y;
    EXPECT_EQ(dets[0].inside, y > 4.0) << y;
  }
}

TEST(FilterFlightDetections, InTheThresholdAPairOnlyCorrectsAnEstimateOfItsWidth) {
  // Generated u_shape 14: leaving through a 1.6 m window, the UAV in its threshold saw a
  // 2.6 m pair along the facade (the window's jamb to the next window's), which linked to
  // the window's estimate and pulled it 0.55 m aside. Here a 2.6 m opening seen from
  // 0.6 m in front of it, with an estimate 1.6 m wide or 2.6 m wide at its place.
  const std::vector<Segment> scene = {{{-10, 5}, {-1.3, 5}}, {{1.3, 5}, {10, 5}}, {{-10, 12}, {10, 12}}};
  auto filtered = [&](const Eigen::Vector2d& from, double estimate_width) {
    const PreparedScan prepared = Cast(from, scene);
    LaserScan scan;
    scan.angle_min = prepared.angle_min;
    scan.angle_increment = prepared.angle_increment;
    scan.ranges = prepared.ranges;
    LidarWindowDetector lidar;
    EXPECT_TRUE(lidar.ProcessScan(scan));
    EstimateForLinking window;
    window.id = 0;
    window.geometry.center = {0, 5, 2};
    window.geometry.yaw = kPi / 2;
    window.geometry.width = estimate_width;
    window.geometry.height = 1.5;
    const std::vector<EstimateForLinking> estimates = {window};
    std::vector<LidarWindowDetection> dets = {Detection(lidar.scan(), from, -1.3, 1.3, 5)}, gaps, scratch;
    OpeningCheckStats stats;
    std::uint64_t seen_through = 0;
    FilterFlightDetections(lidar, At(from), true, true, true, {}, {}, &dets, &gaps, &scratch, &stats, &seen_through,
                           &estimates);
    return dets.size();
  };
  EXPECT_EQ(filtered({0.2, 5.6}, 1.6), 0u);  // inside, 0.6 m from the line: another width, dropped
  EXPECT_EQ(filtered({0.2, 5.6}, 2.6), 1u);  // the estimate's own width: it corrects it
  EXPECT_EQ(filtered({0.2, 7.0}, 1.6), 1u);  // 2 m in: not in the threshold, the estimator links
}

TEST(CorridorCheck, AMullionOnTheLineBlocksTheJambsDoNot) {
  const Eigen::Vector2d o(0, 0);
  std::vector<Segment> scene = Facade();
  const Eigen::Vector2d from(0, 3), to(0, 7);
  CorridorResult r = CheckCorridor(Cast(o, scene), At(o), from, to, 0.5);
  EXPECT_TRUE(r.clear);
  scene.push_back({{-0.05, 5.0}, {0.05, 5.0}});
  r = CheckCorridor(Cast(o, scene), At(o), from, to, 0.5);
  EXPECT_FALSE(r.clear);
  EXPECT_NEAR(r.along, 2.0, 0.05);
  EXPECT_LT(r.lateral, 0.1);
}

TEST(Bumper, AThinReturnMissedByTheNextScanStillStopsTheUav) {
  const Eigen::Vector2d o(0, 0);
  std::vector<Segment> scene = Facade();
  const PreparedScan without = Cast(o, scene);
  scene.push_back({{-0.05, 5.0}, {0.05, 5.0}});
  const PreparedScan with = Cast(o, scene);
  TrajectoryReference ref;
  LineTrajectoryParams lp;
  lp.v_des = 0.5;
  ASSERT_TRUE(SampleLineTrajectory({0, 3, 2}, {0, 7, 2}, HeadingRule::Fixed(0.0), lp, &ref));
  Bumper bumper;
  bumper.SetScan(with, At(o));
  bumper.SetScan(without, At(o));  // this scan missed the mullion
  TrajectoryReference cut = ref;
  EXPECT_GE(bumper.Cut({0, 3, 2}, &cut).first_violation, 0);
  // Once it is out of the scans kept, the line is clear again.
  BumperParams one;
  one.scans_kept = 1;
  Bumper forgetful(one);
  forgetful.SetScan(with, At(o));
  forgetful.SetScan(without, At(o));
  cut = ref;
  EXPECT_LT(forgetful.Cut({0, 3, 2}, &cut).first_violation, 0);
}

}  // namespace
}  // namespace uavm
