// window_estimator_test.cc — Linking, modes, partial updates, safe/discard/best (thesis 3.3).
#include "engine/estimation/window_estimator.h"

#include <gtest/gtest.h>

#include <random>

#include "engine/common/angles.h"

namespace uavm {
namespace {

// The window: centre (0, 1, 2.5), normal +x, 2 x 1.5 m; the UAV outside at x < 0.
WindowGeometry Truth() {
  WindowGeometry g;
  g.center = {0.0, 1.0, 2.5};
  g.yaw = 0.0;
  g.width = 2.0;
  g.height = 1.5;
  return g;
}

const Eigen::Vector3d kUav(-5.0, 1.0, 2.5);

// A depth detection of `g` as seen from the side the normal points away from.
DepthWindowDetection Depth(const WindowGeometry& g, const EdgeValidity& valid = {true, true, true, true},
                           const Eigen::Vector3d& offset = Eigen::Vector3d::Zero()) {
  DepthWindowDetection d;
  const Eigen::Vector3d left(g.Left2D().x(), g.Left2D().y(), 0.0), up(0, 0, 1);
  const Eigen::Vector3d c = g.center + offset;
  d.corners[DepthWindowDetection::kTopLeft] = c + 0.5 * g.width * left + 0.5 * g.height * up;
  d.corners[DepthWindowDetection::kTopRight] = c - 0.5 * g.width * left + 0.5 * g.height * up;
  d.corners[DepthWindowDetection::kBottomRight] = c - 0.5 * g.width * left - 0.5 * g.height * up;
  d.corners[DepthWindowDetection::kBottomLeft] = c + 0.5 * g.width * left - 0.5 * g.height * up;
  d.center = c;
  d.normal = {std::cos(g.yaw), std::sin(g.yaw), 0.0};
  d.width = g.width;
  d.height = g.height;
  d.distance = (c - kUav).norm();
  d.valid = valid;
  return d;
}

LidarWindowDetection Lidar(const WindowGeometry& g, std::mt19937_64* rng = nullptr, double sigma = 0.0,
                           int estimate_id = -1) {
  std::normal_distribution<double> n(0.0, sigma);
  auto jitter = [&] { return rng ? Eigen::Vector2d(n(*rng), n(*rng)) : Eigen::Vector2d::Zero(); };
  LidarWindowDetection d;
  // Eq. 3.39 turns e1 - e2 by +90 deg into the normal: e1 is the right edge as seen
  // looking along the normal.
  d.e1 = g.RightEdge2D() + jitter();
  d.e2 = g.LeftEdge2D() + jitter();
  d.z = g.center.z();
  d.scan_z = g.center.z();
  d.estimate_id = estimate_id;
  d.apriori_index = 0;
  return d;
}

const std::vector<AprioriWindow> kApriori = {{2.0, 1.5, 2.5}};

TEST(WindowEstimator, DepthInitialisedEstimateConvergesToLidarTruth) {
  WindowEstimator est(EstimationMode::kRealsenseLidar);
  WindowGeometry off = Truth();
  est.AddDepthDetection(Depth(off, {true, true, true, true}, {0.2, -0.2, 0.1}));  // 0.3 m off
  est.Step(kUav, 0.0);
  ASSERT_EQ(est.estimates().size(), 1u);
  const int id = est.estimates()[0].id;
  EXPECT_GT((est.estimates()[0].x.head<3>() - Truth().center).norm(), 0.29);
  std::mt19937_64 rng(5);
  for (int k = 1; k <= 60; ++k) {
    est.AddLidarDetection(Lidar(Truth(), &rng, 0.02, id));
    est.Step(kUav, 0.05 * k);
  }
  ASSERT_EQ(est.estimates().size(), 1u);
  const WindowEstimate& e = est.estimates()[0];
  EXPECT_TRUE(e.safe);
  EXPECT_LT((e.x.head<2>() - Truth().center.head<2>()).norm(), 0.02);
  EXPECT_LT(std::abs(e.x[kWidth] - 2.0), 0.02);
  EXPECT_LT(std::abs(AngleDifference(e.x[kPhi], 0.0)), DegToRad(1.0));
  // c_z and h are seen by the depth camera only: they stay at its value.
  EXPECT_NEAR(e.x[kCz], 2.6, 1e-6);
}

// Fig. 3.7: for every combination of valid edges, the states that may change.
TEST(WindowEstimator, PartialDepthEdgesChangeOnlyAllowedStates) {
  for (int mask = 1; mask < 16; ++mask) {
    const EdgeValidity v{bool(mask & 1), bool(mask & 2), bool(mask & 4), bool(mask & 8)};  // top, left, right, bottom
    WindowEstimator est(EstimationMode::kRealsenseLidar);
    est.AddDepthDetection(Depth(Truth()));
    est.Step(kUav, 0.0);
    ASSERT_EQ(est.estimates().size(), 1u);
    const WindowState before = est.estimates()[0].x;
    // A detection of a window 0.3 m further right, 0.2 m higher, 5 deg turned, larger.
    WindowGeometry moved = Truth();
    moved.center += Eigen::Vector3d(0.0, -0.3, 0.2);
    moved.yaw = DegToRad(5.0);
    moved.width = 2.3;
    moved.height = 1.8;
    est.AddDepthDetection(Depth(moved, v));
    est.Step(kUav, 0.05);
    const WindowState after = est.estimates()[0].x;
    bool allowed[6] = {false, false, false, false, false, false};
    if (v.top || v.bottom) allowed[kPhi] = allowed[kCz] = true;          // steps 1 and 4
    if (v.top && v.bottom) allowed[kCz] = allowed[kHeight] = true;       // step 2
    if (v.left && v.right) allowed[kCx] = allowed[kCy] = allowed[kPhi] = allowed[kWidth] = true;  // step 3
    if (v.left || v.right) allowed[kCx] = allowed[kCy] = true;           // step 5
    for (int s = 0; s < 6; ++s) {
      if (!allowed[s]) {
        EXPECT_DOUBLE_EQ(after[s], before[s]) << "mask " << mask << " state " << s;
      }
    }
    if (v.top && v.bottom) {
      EXPECT_GT(after[kHeight], before[kHeight] + 0.05) << mask;
    }
    if (v.left && v.right) {
      EXPECT_GT(after[kWidth], before[kWidth] + 0.05) << mask;
    }
  }
}

TEST(WindowEstimator, OneVerticalEdgeGivesTheCentreFromKnownWidth) {
  WindowEstimator est(EstimationMode::kRealsenseLidar);
  est.AddDepthDetection(Depth(Truth()));
  est.Step(kUav, 0.0);
  // Only the left edge seen, and it is where the truth's left edge is: the centre
  // measured is the truth, so the estimate stays.
  DepthWindowDetection d = Depth(Truth(), {false, true, false, false});
  d.width = 0.7;  // only part of the window in view
  est.AddDepthDetection(d);
  est.Step(kUav, 0.05);
  EXPECT_LT((est.estimates()[0].x.head<2>() - Truth().center.head<2>()).norm(), 1e-6);
  PartialMeasurement z = DepthMeasurement(d, {1.5, 2.0, 0.0}, WindowEstimatorParams{}.r_depth);
  EXPECT_TRUE(z.Has(kCx));
  EXPECT_FALSE(z.Has(kWidth));
  EXPECT_FALSE(z.Has(kPhi));
  EXPECT_NEAR(z.Get(kCy), 1.0, 1e-9);
}

TEST(WindowEstimator, YawNearPiDoesNotJump) {
  WindowGeometry g = Truth();
  g.yaw = kPi - 0.01;
  WindowEstimator est(EstimationMode::kLidarApriori, {}, kApriori);
  std::mt19937_64 rng(9);
  for (int k = 0; k < 100; ++k) {
    WindowGeometry seen = g;
    seen.yaw = (k % 2) ? -kPi + 0.01 : kPi - 0.03;  // both sides of the seam
    est.AddLidarDetection(Lidar(seen, &rng, 0.005));
    est.Step(Eigen::Vector3d(5.0, 1.0, 2.5), 0.05 * k);
    ASSERT_EQ(est.estimates().size(), 1u);
    EXPECT_GT(std::abs(est.estimates()[0].x[kPhi]), kPi - 0.05) << k;
  }
}

TEST(WindowEstimator, DetectionsFromInsideAreFlipped) {
  WindowEstimator est(EstimationMode::kLidarApriori, {}, kApriori);
  for (int k = 0; k < 30; ++k) {
    est.AddLidarDetection(Lidar(Truth()));
    est.Step(kUav, 0.05 * k);
  }
  // From inside the normal points the other way; the estimate keeps its own.
  WindowGeometry inside = Truth();
  inside.yaw = kPi;
  for (int k = 30; k < 60; ++k) {
    est.AddLidarDetection(Lidar(inside));
    est.Step(Eigen::Vector3d(3.0, 1.0, 2.5), 0.05 * k);
  }
  ASSERT_EQ(est.estimates().size(), 1u);
  EXPECT_NEAR(est.estimates()[0].x[kPhi], 0.0, 1e-6);
  EXPECT_NEAR(est.estimates()[0].x[kCx], 0.0, 1e-6);
}

TEST(WindowEstimator, RealsenseLidarStartsOnlyFromCompleteDepthDetections) {
  WindowEstimator est(EstimationMode::kRealsenseLidar, {}, kApriori);
  est.AddDepthDetection(Depth(Truth(), {true, true, false, true}));
  est.AddLidarDetection(Lidar(Truth()));
  est.Step(kUav, 0.0);
  EXPECT_TRUE(est.estimates().empty());
  EXPECT_EQ(est.stats().depth_unlinked, 1u);
  EXPECT_EQ(est.stats().lidar_unlinked, 1u);
  est.AddDepthDetection(Depth(Truth()));
  est.Step(kUav, 0.05);
  ASSERT_EQ(est.estimates().size(), 1u);
  EXPECT_LT((est.estimates()[0].x.head<3>() - Truth().center).norm(), 1e-9);
  EXPECT_DOUBLE_EQ(est.estimates()[0].P(0, 0), 1.0);  // P0 = I (thesis)
}

TEST(WindowEstimator, AprioriModeStartsFromPartialDepthDetections) {
  WindowEstimator est(EstimationMode::kRealsenseLidarApriori, {}, kApriori);
  // Left and bottom edges only: phi from the bottom edge, c_z from it and the a-priori
  // height, the centre from the left edge and the a-priori width.
  DepthWindowDetection d = Depth(Truth(), {false, true, false, true});
  d.width = 1.2;
  d.height = 0.9;
  est.AddDepthDetection(d);
  est.Step(kUav, 0.0);
  ASSERT_EQ(est.estimates().size(), 1u);
  const WindowState& x = est.estimates()[0].x;
  EXPECT_LT((x.head<3>() - Truth().center).norm(), 1e-6);
  EXPECT_NEAR(x[kWidth], 2.0, 1e-9);
  EXPECT_NEAR(x[kHeight], 1.5, 1e-9);
  // Without any horizontal edge there is no orientation: no estimate.
  WindowEstimator est2(EstimationMode::kRealsenseLidarApriori, {}, kApriori);
  est2.AddDepthDetection(Depth(Truth(), {false, true, false, false}));
  est2.Step(kUav, 0.0);
  EXPECT_TRUE(est2.estimates().empty());
  // LiDAR alone does not start estimates in this mode.
  est2.AddLidarDetection(Lidar(Truth()));
  est2.Step(kUav, 0.05);
  EXPECT_TRUE(est2.estimates().empty());
}

TEST(WindowEstimator, LidarAprioriStartsFromLidarWithAprioriAltitudeAndHeight) {
  WindowEstimator est(EstimationMode::kLidarApriori, {}, kApriori);
  WindowGeometry g = Truth();
  g.width = 2.1;  // the detected width starts the estimate, not the a-priori one
  est.AddLidarDetection(Lidar(g));
  est.AddDepthDetection(Depth(Truth()));  // ignored in this mode
  est.Step(kUav, 0.0);
  ASSERT_EQ(est.estimates().size(), 1u);
  const WindowState& x = est.estimates()[0].x;
  EXPECT_NEAR(x[kWidth], 2.1, 1e-9);
  EXPECT_NEAR(x[kHeight], 1.5, 1e-9);
  EXPECT_NEAR(x[kCz], 2.5, 1e-9);
  EXPECT_NEAR(x[kCy], 1.0, 1e-9);
  EXPECT_EQ(est.stats().depth_ignored_mode, 1u);
}

// A generated corner building: a 1.94 x 1.61 m window centred at 1.16 m and others of
// 2.11 x 1.69 m at 1.81 m. The first pair (scan plane at 2.5 m, the UAV still climbing
// down: its width fits both, its plane only the higher one by eq. 3.12) took the higher
// window's altitude and the UAV flew into the real one's lintel at 1.97 m. Later planes at
// 1.81 m cross both openings; the filtered width (1.925 m) is the lower one's only.
TEST(WindowEstimator, AnEstimateIsTheAprioriWindowOfItsFilteredWidthWhoseOpeningItsPlanesCrossed) {
  const std::vector<AprioriWindow> apriori = {{2.1058, 1.6936, 1.8103}, {1.9375, 1.6148, 1.1596}};
  WindowEstimator est(EstimationMode::kLidarApriori, {}, apriori);
  WindowGeometry g = Truth();
  g.width = 1.925;
  LidarWindowDetection first = Lidar(g);
  first.scan_z = 2.5;
  est.AddLidarDetection(first);
  est.Step(kUav, 0.0);
  ASSERT_EQ(est.estimates().size(), 1u);
  EXPECT_NEAR(est.estimates()[0].x[kCz], 1.8103, 1e-9);  // the plane crossed only this one
  EXPECT_NEAR(est.estimates()[0].x[kHeight], 1.6936, 1e-9);
  const int id = est.estimates()[0].id;
  for (int k = 1; k <= 30; ++k) {
    LidarWindowDetection d = Lidar(g, nullptr, 0.0, id);
    d.scan_z = 1.81;
    d.z = est.estimates()[0].x[kCz];  // linked by Alg. 3: the estimate's altitude
    d.apriori_index = -1;
    est.AddLidarDetection(d);
    est.Step(kUav, 0.05 * k);
  }
  ASSERT_EQ(est.estimates().size(), 1u);
  const WindowEstimate& e = est.estimates()[0];
  EXPECT_NEAR(e.x[kCz], 1.1596, 1e-9);
  EXPECT_NEAR(e.x[kHeight], 1.6148, 1e-9);
  EXPECT_TRUE(e.safe);
  EXPECT_EQ(est.best_id(), id);
}

// Two a-priori windows of widths the LiDAR cannot tell apart (2.0 and 2.05 m), both
// crossed by the scan plane: the estimate keeps the part of the openings common to both,
// passable whichever it is.
TEST(WindowEstimator, TwoAprioriWindowsOfOneWidthCrossedByThePlaneGiveTheOpeningCommonToBoth) {
  const std::vector<AprioriWindow> apriori = {{2.0, 1.6, 2.6}, {2.05, 1.6, 1.9}};  // 1.8-3.4 and 1.1-2.7
  WindowEstimator est(EstimationMode::kLidarApriori, {}, apriori);
  WindowGeometry g = Truth();
  g.center.z() = 2.25;
  for (int k = 0; k <= 30; ++k) {
    LidarWindowDetection d = Lidar(g);
    d.scan_z = 2.25;
    est.AddLidarDetection(d);
    est.Step(kUav, 0.05 * k);
  }
  ASSERT_EQ(est.estimates().size(), 1u);
  const WindowEstimate& e = est.estimates()[0];
  EXPECT_NEAR(e.x[kCz] - 0.5 * e.x[kHeight], 1.8, 1e-9);  // the higher one's sill
  EXPECT_NEAR(e.x[kCz] + 0.5 * e.x[kHeight], 2.7, 1e-9);  // the lower one's lintel
  EXPECT_TRUE(e.safe);
}

// Two a-priori windows the scan plane crosses that share too little of their openings to
// pass the body: the estimate is not passable, whichever window it is.
TEST(WindowEstimator, TwoFittingAprioriWindowsSharingTooLittleHeightAreNotSafe) {
  const std::vector<AprioriWindow> apriori = {{2.0, 1.0, 2.6}, {2.0, 1.0, 1.9}};  // 0.3 m in common
  WindowEstimatorParams p;
  WindowEstimator est(EstimationMode::kLidarApriori, p, apriori);
  WindowGeometry g = Truth();
  g.center.z() = 2.25;
  for (int k = 0; k <= p.k_safe + 1; ++k) {
    LidarWindowDetection d = Lidar(g);
    d.scan_z = 2.25;
    est.AddLidarDetection(d);
    est.Step(kUav, 0.05 * k);
    for (const WindowEstimate& e : est.estimates()) {
      EXPECT_FALSE(e.safe) << k;
      EXPECT_NEAR(e.x[kHeight], 0.3, 1e-9);
    }
    EXPECT_EQ(est.best_id(), -1);
  }
  // Judged at k_safe, not passable, but kept: scans from where only one of them is open
  // may yet tell which it is; the band to probe is from the lower sill to the upper lintel.
  ASSERT_EQ(est.estimates().size(), 1u);
  EXPECT_EQ(est.stats().discarded_unsafe, 0u);
  EXPECT_NEAR(est.estimates()[0].probe_lo, 1.4, 1e-9);
  EXPECT_NEAR(est.estimates()[0].probe_hi, 3.1, 1e-9);
}

// Marked safe, then measured narrower than the UAV passes (the depth camera looking into a
// smoke-filled room shrank a window to its top 0.39 m): no longer safe, not the best, and
// kept, not discarded as unsafe, so that it can widen again.
TEST(WindowEstimator, ASafeEstimateThatNarrowsBelowPassableIsNoLongerSafe) {
  WindowEstimatorParams p;
  WindowEstimator est(EstimationMode::kLidarApriori, p, kApriori);
  int k = 0;
  for (; k <= p.k_safe + 2; ++k) {
    est.AddLidarDetection(Lidar(Truth()));
    est.Step(kUav, 0.05 * k);
  }
  ASSERT_EQ(est.estimates().size(), 1u);
  ASSERT_TRUE(est.estimates()[0].safe);
  WindowGeometry narrow = Truth();
  narrow.width = 1.0;
  bool lost_safe = false;
  for (int i = 0; i < 200 && !lost_safe; ++i, ++k) {
    est.AddLidarDetection(Lidar(narrow));
    est.Step(kUav, 0.05 * k);
    ASSERT_EQ(est.estimates().size(), 1u) << i;
    const WindowEstimate& e = est.estimates()[0];
    if (e.x[kWidth] < p.min_safe_width - p.narrowed_margin) {
      EXPECT_FALSE(e.safe) << i;
      EXPECT_EQ(est.best_id(), -1);
      lost_safe = true;
    } else {
      EXPECT_TRUE(e.safe) << i;
    }
  }
  EXPECT_TRUE(lost_safe);
  EXPECT_EQ(est.stats().discarded_unsafe, 0u);
  for (int i = 0; i < 400; ++i, ++k) {  // wide again: safe again
    est.AddLidarDetection(Lidar(Truth()));
    est.Step(kUav, 0.05 * k);
  }
  ASSERT_EQ(est.estimates().size(), 1u);
  EXPECT_TRUE(est.estimates()[0].safe);
}

// The probe: planes above the lower window's lintel (2.4 m) by more than
// probe_altitude_tol that still see the opening rule the lower window out; the estimate is
// then the upper one, whole, and safe. One such pair alone (a stray) rules nothing out.
TEST(WindowEstimator, PlanesThatSawTheOpeningWhereOneWindowHasWallRuleItOut) {
  const std::vector<AprioriWindow> apriori = {{2.0, 1.0, 2.6}, {2.0, 1.0, 1.9}};
  WindowEstimatorParams p;
  WindowEstimator est(EstimationMode::kLidarApriori, p, apriori);
  WindowGeometry g = Truth();
  g.center.z() = 2.25;
  int k = 0;
  auto pair_at = [&](double plane_z) {
    LidarWindowDetection d = Lidar(g);
    d.scan_z = plane_z;
    est.AddLidarDetection(d);
    est.Step(kUav, 0.05 * k++);
  };
  for (int i = 0; i <= p.k_safe + 1; ++i) pair_at(2.25);
  ASSERT_EQ(est.estimates().size(), 1u);
  ASSERT_TRUE(std::isfinite(est.estimates()[0].probe_lo));
  pair_at(2.4 + p.probe_altitude_tol + 0.05);  // one stray
  for (int i = 0; i < 3; ++i) pair_at(2.25);
  EXPECT_NEAR(est.estimates()[0].x[kHeight], 0.3, 1e-9);
  EXPECT_FALSE(est.estimates()[0].safe);
  pair_at(2.4 + p.probe_altitude_tol + 0.05);  // the second and third: ruled out
  pair_at(2.4 + p.probe_altitude_tol + 0.1);
  for (int i = 0; i < 3; ++i) pair_at(2.7);
  ASSERT_EQ(est.estimates().size(), 1u);
  const WindowEstimate& e = est.estimates()[0];
  EXPECT_NEAR(e.x[kCz], 2.6, 1e-9);
  EXPECT_NEAR(e.x[kHeight], 1.0, 1e-9);
  EXPECT_FALSE(std::isfinite(e.probe_lo));
  EXPECT_TRUE(e.safe);
  // A plane within probe_altitude_tol of a window's lintel rules nothing out.
  WindowEstimator near(EstimationMode::kLidarApriori, p, apriori);
  for (int i = 0; i <= p.k_safe + 6; ++i) {
    LidarWindowDetection d = Lidar(g);
    d.scan_z = i <= p.k_safe ? 2.25 : 2.4 + p.probe_altitude_tol - 0.02;
    near.AddLidarDetection(d);
    near.Step(kUav, 0.05 * i);
  }
  ASSERT_EQ(near.estimates().size(), 1u);
  EXPECT_NEAR(near.estimates()[0].x[kHeight], 0.3, 1e-9);
  EXPECT_FALSE(near.estimates()[0].safe);
}

// A free part of a wider window (an obstacle close behind part of it, CheckOpening) is of
// the window it was cut from: the 1.55 m part of a 2.28 m window fits a 1.59 m a-priori
// window 0.77 m lower, whose opening the plane crosses too (within apriori_altitude_tol).
// Taken by its width, the estimate was safe at the lower window's altitude, 0.08 m above
// the real sill (generated obstacle_behind 60). Both are candidates, the common opening too
// low to pass; the planes at 1.8 m, outside the lower one's opening, rule it out.
TEST(WindowEstimator, APartOfAWiderWindowIsOfTheWindowItWasCutFrom) {
  const std::vector<AprioriWindow> apriori = {{2.28, 1.69, 1.77}, {1.59, 0.86, 1.0}};
  WindowEstimatorParams p;
  WindowEstimator est(EstimationMode::kLidarApriori, p, apriori);
  WindowGeometry g = Truth();
  g.width = 1.55;
  g.center.z() = 1.77;
  for (int k = 0; k <= p.k_safe + 20; ++k) {
    LidarWindowDetection d = Lidar(g);
    d.scan_z = 1.8;
    d.apriori_index = 0;  // the whole window's pair matched the 2.28 m one
    d.z = 1.77;
    d.part = true;
    est.AddLidarDetection(d);
    est.Step(kUav, 0.05 * k);
    ASSERT_EQ(est.estimates().size(), 1u);
    const WindowEstimate& e = est.estimates()[0];
    if (e.safe) {
      EXPECT_NEAR(e.x[kCz], 1.77, 1e-9) << k;
    }
  }
  const WindowEstimate& e = est.estimates()[0];
  EXPECT_TRUE(e.safe);
  EXPECT_NEAR(e.x[kCz], 1.77, 1e-9);
  EXPECT_NEAR(e.x[kHeight], 1.69, 1e-9);
  // From a plane both openings contain, the part may be either: only their common
  // opening (0.93-1.43 m) is known open, too little to pass.
  WindowEstimator low(EstimationMode::kLidarApriori, p, apriori);
  for (int k = 0; k <= p.k_safe + 20; ++k) {
    LidarWindowDetection d = Lidar(g);
    d.scan_z = 1.2;
    d.apriori_index = 0;
    d.z = 1.77;
    d.part = true;
    low.AddLidarDetection(d);
    low.Step(kUav, 0.05 * k);
  }
  ASSERT_EQ(low.estimates().size(), 1u);
  EXPECT_FALSE(low.estimates()[0].safe);
  EXPECT_NEAR(low.estimates()[0].x[kHeight], 1.43 - 0.925, 1e-9);
}

// Two a-priori windows 0.15 m apart in width (2.16 and 2.01 m), the narrower one 0.76 m
// lower; the plane crosses both openings. After two pairs, 2.16 and 1.99 m, the filtered
// width was 1.99 m — yet known only to +-0.07 m: taken as the 2.01 m window's by
// apriori_width_tol alone, the estimate was judged safe at its altitude (generated
// interior 8). While its width cannot tell them apart, only their common opening counts,
// too low to pass; once it can (many pairs of 2.16 m), the estimate is the wider window.
TEST(WindowEstimator, AWidthNotYetKnownWellEnoughKeepsBothAprioriWindows) {
  const std::vector<AprioriWindow> apriori = {{2.1615, 1.5169, 4.5423}, {2.0115, 0.9898, 3.7849}};
  WindowEstimatorParams p;
  WindowEstimator est(EstimationMode::kLidarApriori, p, apriori);
  WindowGeometry g = Truth();
  g.center.z() = 4.5423;
  int k = 0;
  auto pair = [&](double width) {
    WindowGeometry seen = g;
    seen.width = width;
    LidarWindowDetection d = Lidar(seen);
    d.scan_z = 3.7;
    d.apriori_index = 1;
    d.z = 3.7849;
    est.AddLidarDetection(d);
    est.Step(kUav, 0.05 * k++);
  };
  pair(2.16);
  for (int i = 0; i < 3; ++i) est.Step(kUav, 0.05 * k++);
  pair(1.99);
  for (int i = 0; i < p.k_safe + 5; ++i) {
    est.Step(kUav, 0.05 * k++);
    ASSERT_EQ(est.estimates().size(), 1u);
    const WindowEstimate& e = est.estimates()[0];
    if (e.safe) {  // safe only as an opening of the real (upper) window
      EXPECT_GE(e.x[kCz] - 0.5 * e.x[kHeight], 4.5423 - 0.5 * 1.5169 - 1e-9) << i;
    }
  }
  for (int i = 0; i < 200; ++i) pair(2.16);
  const WindowEstimate& e = est.estimates()[0];
  EXPECT_TRUE(e.safe);
  EXPECT_NEAR(e.x[kCz], 4.5423, 1e-9);
}

// A 1.39 m window 0.12 m from a 1.27 m a-priori one: at the edge of the width band (the
// tolerance plus twice the width's standard deviation) that window came in and out as the
// filtered width wandered by a few centimetres; safe, then narrowed to the two's common
// opening, the flythrough gave up (generated divided 1). Once out of the band it is back
// only within apriori_width_tol: safe once, the estimate stays safe.
TEST(WindowEstimator, AnAprioriWindowThatLeftTheWidthBandDoesNotFlickerBackIn) {
  const std::vector<AprioriWindow> apriori = {{1.4084, 1.0899, 1.6082}, {1.2679, 0.8852, 1.3163}};
  WindowEstimatorParams p;
  WindowEstimator est(EstimationMode::kLidarApriori, p, apriori);
  WindowGeometry g = Truth();
  g.center.z() = 1.6082;
  int k = 0, safe_then_not = 0;
  bool was_safe = false;
  for (int i = 0; i < 400; ++i) {
    WindowGeometry seen = g;
    seen.width = i < 150 ? 1.42 : 1.385;  // measured wide first, then a little narrow
    LidarWindowDetection d = Lidar(seen);
    d.scan_z = 1.41;  // through both openings
    d.apriori_index = 0;
    d.z = 1.6082;
    est.AddLidarDetection(d);
    est.Step(kUav, 0.05 * k++);
    ASSERT_EQ(est.estimates().size(), 1u);
    const bool safe = est.estimates()[0].safe;
    safe_then_not += was_safe && !safe;
    was_safe = was_safe || safe;
  }
  EXPECT_TRUE(was_safe);
  EXPECT_EQ(safe_then_not, 0);
  EXPECT_NEAR(est.estimates()[0].x[kCz], 1.6082, 1e-9);  // the 1.41 m window's own opening
}

TEST(WindowEstimator, SafeAfterKSafeWithLidarOtherwiseDiscarded) {
  WindowEstimatorParams p;
  p.k_safe = 10;
  // Depth only: never seen by the LiDAR, discarded at k_safe.
  WindowEstimator depth_only(EstimationMode::kRealsenseLidar, p);
  for (int k = 0; k <= p.k_safe + 1; ++k) {
    depth_only.AddDepthDetection(Depth(Truth()));
    depth_only.Step(kUav, 0.05 * k);
    if (k <= p.k_safe) {
      ASSERT_EQ(depth_only.estimates().size(), 1u) << k;
      EXPECT_FALSE(depth_only.estimates()[0].safe);
    }
  }
  EXPECT_TRUE(depth_only.estimates().empty());
  EXPECT_EQ(depth_only.stats().discarded_unsafe, 1u);
  // With LiDAR: safe.
  WindowEstimator both(EstimationMode::kRealsenseLidar, p);
  both.AddDepthDetection(Depth(Truth()));
  both.Step(kUav, 0.0);
  const int id = both.estimates()[0].id;
  for (int k = 1; k <= p.k_safe + 1; ++k) {
    both.AddLidarDetection(Lidar(Truth(), nullptr, 0.0, id));
    both.Step(kUav, 0.05 * k);
  }
  ASSERT_EQ(both.estimates().size(), 1u);
  EXPECT_TRUE(both.estimates()[0].safe);
}

TEST(WindowEstimator, LostEstimatesAreDiscarded) {
  WindowEstimatorParams p;
  p.n_lost_max = 5;
  WindowEstimator est(EstimationMode::kLidarApriori, p, kApriori);
  est.AddLidarDetection(Lidar(Truth()));
  est.Step(kUav, 0.0);
  for (int k = 1; k <= p.n_lost_max; ++k) {
    est.Step(kUav, 0.05 * k);
    ASSERT_EQ(est.estimates().size(), 1u) << k;
    EXPECT_EQ(est.estimates()[0].steps_without_detection, k);
  }
  est.Step(kUav, 1.0);
  EXPECT_TRUE(est.estimates().empty());
  EXPECT_EQ(est.stats().discarded_lost, 1u);
}

TEST(WindowEstimator, BestIsTheNearestEligibleEstimate) {
  WindowEstimator est(EstimationMode::kLidarApriori, {}, kApriori);
  WindowGeometry near = Truth(), far = Truth(), fresh = Truth();
  far.center.y() = 9.0;
  fresh.center.y() = -3.0;  // nearest of all, but too young to be safe
  const Eigen::Vector3d uav(-4.0, -2.0, 2.5);
  for (int k = 0; k < 40; ++k) {
    est.AddLidarDetection(Lidar(near));
    est.AddLidarDetection(Lidar(far));
    if (k > 30) est.AddLidarDetection(Lidar(fresh));
    est.Step(uav, 0.05 * k);
  }
  ASSERT_EQ(est.estimates().size(), 3u);
  const WindowEstimate* best = est.Best();
  ASSERT_NE(best, nullptr);
  EXPECT_NEAR(best->x[kCy], 1.0, 1e-6);
  EXPECT_EQ(est.Find(-1), nullptr);
}

TEST(WindowEstimator, NonFiniteDetectionsAreRefusedAndNothingBecomesNaN) {
  WindowEstimator est(EstimationMode::kRealsenseLidarApriori, {}, kApriori);
  DepthWindowDetection bad = Depth(Truth());
  bad.center.x() = std::nan("");
  est.AddDepthDetection(bad);
  LidarWindowDetection lbad = Lidar(Truth());
  lbad.e1.y() = std::numeric_limits<double>::infinity();
  est.AddLidarDetection(lbad);
  DepthWindowDetection tilted = Depth(Truth());
  tilted.normal = Eigen::Vector3d(0.5, 0.0, 0.8).normalized();  // |v_z| over v_max
  est.AddDepthDetection(tilted);
  est.Step(kUav, 0.0);
  EXPECT_TRUE(est.estimates().empty());
  EXPECT_EQ(est.stats().depth_rejected_nonfinite, 1u);
  EXPECT_EQ(est.stats().lidar_rejected_nonfinite, 1u);
  EXPECT_EQ(est.stats().depth_rejected_limits, 1u);
  est.AddDepthDetection(Depth(Truth()));
  est.Step(Eigen::Vector3d(std::nan(""), 0, 0), 0.05);  // a broken UAV position
  ASSERT_EQ(est.estimates().size(), 1u);
  EXPECT_TRUE(est.estimates()[0].x.allFinite());
  EXPECT_EQ(est.Best(), nullptr);
}

TEST(WindowEstimator, QueueAndCapacityLimitsAreCounted) {
  WindowEstimatorParams p;
  p.max_queued = 3;
  p.max_estimates = 2;
  WindowEstimator est(EstimationMode::kLidarApriori, p, kApriori);
  for (int i = 0; i < 5; ++i) {
    WindowGeometry g = Truth();
    g.center.y() = 5.0 * i;
    est.AddLidarDetection(Lidar(g));
  }
  EXPECT_EQ(est.stats().queue_overflow, 2u);
  est.Step(kUav, 0.0);
  EXPECT_EQ(est.estimates().size(), 2u);
  EXPECT_EQ(est.stats().estimates_refused_full, 1u);
}

TEST(EstimationMode, NamesRoundTrip) {
  for (EstimationMode m : {EstimationMode::kRealsenseLidar, EstimationMode::kRealsenseLidarApriori,
                           EstimationMode::kLidarApriori}) {
    EXPECT_EQ(ParseEstimationMode(ToString(m)), m);
  }
  EXPECT_FALSE(ParseEstimationMode("lidar").has_value());
}

}  // namespace
}  // namespace uavm
