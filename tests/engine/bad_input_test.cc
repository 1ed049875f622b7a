// bad_input_test.cc — Random and hostile input through the whole engine: no crash, no NaN.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "engine/estimation/altitude_filter.h"
#include "engine/estimation/window_estimator.h"
#include "engine/perception/depth_window_detector.h"
#include "engine/perception/lidar_window_detector.h"
#include "engine/planning/trajectory.h"
#include "engine/planning/wall_following.h"

namespace uavm {
namespace {

double Hostile(std::mt19937_64& rng) {
  const double special[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                            -std::numeric_limits<double>::infinity(), -1.0, 0.0, 1e300, -1e-300, 1e-12};
  std::uniform_int_distribution<int> pick(0, 9);
  const int k = pick(rng);
  if (k < 8 && std::uniform_real_distribution<double>(0, 1)(rng) < 0.3) return special[k];
  return std::uniform_real_distribution<double>(0.05, 30.0)(rng);
}

TEST(BadInput, FuzzedScansThroughDetectorsEstimatorAndPlanners) {
  std::mt19937_64 rng(1234);
  LidarWindowDetector det;
  WindowEstimator est(EstimationMode::kLidarApriori, {}, {{2.0, 2.0, 1.0}, {1.0, 1.0, 1.0}});
  WallFollower follower;
  WallApproach approach;
  std::vector<LidarWindowDetection> out;
  int accepted = 0;
  for (int k = 0; k < 400; ++k) {
    LaserScan s;
    const int n = std::uniform_int_distribution<int>(0, 1500)(rng);
    s.ranges.resize(n);
    for (double& r : s.ranges) r = Hostile(rng);
    s.angle_increment = (k % 10 == 0) ? Hostile(rng) : 6.283185307179586 / std::max(1, n);
    s.angle_min = (k % 13 == 0) ? Hostile(rng) : -3.14;
    Pose uav;
    uav.position = {std::uniform_real_distribution<double>(-5, 5)(rng), 0.0, 1.0};
    uav.yaw = (k % 17 == 0) ? std::nan("") : 0.5;
    if (!det.ProcessScan(s)) continue;
    ++accepted;
    LidarScanContext ctx;
    ctx.uav = uav;
    ctx.inside = k % 2;
    out.clear();
    det.DetectStandalone(est.apriori(), ctx, &out);
    std::vector<EstimateForLinking> link;
    for (const auto& e : est.estimates()) link.push_back({e.id, e.Geometry()});
    det.LinkToEstimates(link, ctx, &out);
    for (const auto& d : out) est.AddLidarDetection(d);
    est.Step(uav.position, 0.05 * k);
    for (const auto& e : est.estimates()) {
      ASSERT_TRUE(e.x.allFinite()) << k;
      ASSERT_TRUE(e.P.allFinite()) << k;
    }
    const auto g = approach.Update(det.scan(), uav);
    if (g) {
      ASSERT_TRUE(g->position.allFinite());
    }
    const auto step = follower.Update(det.scan(), uav);
    if (step) {
      ASSERT_TRUE(step->goal.position.allFinite());
    }
  }
  EXPECT_GT(accepted, 100);
  EXPECT_GT(det.stats().beams.nan, 0u);
  EXPECT_GT(det.stats().scans_rejected, 0u);
}

TEST(BadInput, FuzzedDepthImages) {
  std::mt19937_64 rng(99);
  DepthWindowDetector det;
  std::vector<DepthWindowDetection> out;
  WindowEstimator est(EstimationMode::kRealsenseLidarApriori, {}, {{2.0, 2.0, 1.0}});
  for (int k = 0; k < 60; ++k) {
    DepthImage img;
    img.width = std::uniform_int_distribution<int>(-2, 200)(rng);
    img.height = std::uniform_int_distribution<int>(-2, 120)(rng);
    const int n = std::max(0, img.width) * std::max(0, img.height) + (k % 7 == 0 ? 3 : 0);
    img.depth.resize(n);
    for (float& d : img.depth) d = static_cast<float>(Hostile(rng));
    CameraIntrinsics kk = CameraIntrinsics::FromFov(std::max(1, img.width), std::max(1, img.height), 1.5);
    if (k % 11 == 0) kk.fy = Hostile(rng);
    if (det.Detect(img, kk, CameraPose{}, &out)) {
      for (const auto& d : out) {
        ASSERT_TRUE(d.center.allFinite());
        est.AddDepthDetection(d);
      }
    }
    est.Step(Eigen::Vector3d::Zero(), 0.05 * k);
    for (const auto& e : est.estimates()) ASSERT_TRUE(e.x.allFinite());
  }
  EXPECT_GT(det.stats().frames_rejected, 0u);
}

TEST(BadInput, AltitudeFilterNeverEmitsNaNAfterTheFirstReading) {
  std::mt19937_64 rng(5);
  AltitudeFilter f;
  f.Update(2.0, 1.0, 0.0, 0.0);
  for (int k = 0; k < 5000; ++k) {
    if (k == 2000) f.SetInside(true);
    if (k == 4000) f.SetInside(false);
    const double out = f.Update(Hostile(rng), Hostile(rng), (k % 9 == 0) ? Hostile(rng) : 0.0, 0.0);
    ASSERT_TRUE(std::isfinite(out)) << k;
  }
}

TEST(BadInput, TrajectoryFromHostileGoals) {
  std::mt19937_64 rng(8);
  TrajectoryReference ref;
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d a(Hostile(rng), Hostile(rng), Hostile(rng)), b(Hostile(rng), Hostile(rng), Hostile(rng));
    LineTrajectoryParams p;
    p.v_des = Hostile(rng);
    if (SampleLineTrajectory(a, b, HeadingRule::Fixed(Hostile(rng)), p, &ref)) {
      for (int i = 0; i < ref.size; ++i) {
        ASSERT_TRUE(std::isfinite(ref.points[i].x) && std::isfinite(ref.points[i].heading));
      }
    } else {
      ASSERT_TRUE(ref.empty());
    }
  }
}

}  // namespace
}  // namespace uavm
