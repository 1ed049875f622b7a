// depth_window_detector_test.cc — Rectangular holes in rendered depth images.
#include "engine/perception/depth_window_detector.h"

#include <cmath>

#include <gtest/gtest.h>

#include "drivers/synthetic/depth_scene.h"
#include "engine/common/angles.h"

namespace uavm {
namespace {

using synthetic::DepthScene;
using synthetic::SceneWall;

// A wall x = 0 whose normal points +x, with a 2 x 1.5 m window centred at y = 0.5,
// z = 2.2, and a room wall 4 m behind it.
DepthScene Facade() {
  DepthScene s;
  SceneWall wall;
  wall.center = {0.0, 0.0, 3.0};
  wall.yaw = 0.0;
  wall.width = 20.0;
  wall.height = 6.0;
  wall.openings = {{0.5, 2.2, 2.0, 1.5}};
  s.walls.push_back(wall);
  SceneWall back = wall;
  back.center.x() = 4.0;
  back.yaw = kPi;
  back.openings.clear();
  s.walls.push_back(back);
  s.ground = true;
  return s;
}

struct Shot {
  std::vector<DepthWindowDetection> dets;
  bool ok = false;
};

Shot Look(const DepthScene& scene, const Pose& uav, int w = 160, int h = 90, double noise = 0.0) {
  const CameraIntrinsics k = CameraIntrinsics::FromFov(w, h, DegToRad(87.0));
  const CameraPose cam = CameraPose::FromUav(uav);
  std::mt19937_64 rng(3);
  const DepthImage img = synthetic::RenderDepth(scene, k, w, h, cam, 10.0, noise, &rng);
  DepthWindowDetector det;
  Shot s;
  s.ok = det.Detect(img, k, cam, &s.dets);
  return s;
}

Pose At(double x, double y, double z, double yaw) {
  Pose p;
  p.position = {x, y, z};
  p.yaw = yaw;
  return p;
}

TEST(DepthWindowDetector, FindsAWholeWindowInFront) {
  const WindowGeometry truth = Facade().walls[0].Window(0);
  for (double dist : {3.0, 5.0, 7.0}) {
    const Shot s = Look(Facade(), At(-dist, 0.3, 2.2, 0.0));
    ASSERT_TRUE(s.ok);
    ASSERT_EQ(s.dets.size(), 1u) << dist;
    const DepthWindowDetection& d = s.dets[0];
    EXPECT_TRUE(d.valid.All()) << dist;
    EXPECT_LT((d.center - truth.center).norm(), 0.06) << dist;
    EXPECT_NEAR(d.width, 2.0, 0.1) << dist;
    EXPECT_NEAR(d.height, 1.5, 0.1) << dist;
    EXPECT_GT(d.normal.x(), 0.999);  // away from the UAV
    EXPECT_NEAR(d.distance, (d.center - Eigen::Vector3d(-dist, 0.3, 2.2)).norm(), 1e-9);
    // Corners as seen from the camera: left is +y here.
    EXPECT_GT(d.corners[DepthWindowDetection::kTopLeft].y(), d.corners[DepthWindowDetection::kTopRight].y());
    EXPECT_GT(d.corners[DepthWindowDetection::kTopLeft].z(), d.corners[DepthWindowDetection::kBottomLeft].z());
  }
}

TEST(DepthWindowDetector, FullResolutionIsDownsampledByEight) {
  const Shot s = Look(Facade(), At(-5.0, 0.3, 2.2, 0.0), 1280, 720);
  ASSERT_EQ(s.dets.size(), 1u);
  EXPECT_TRUE(s.dets[0].valid.All());
  EXPECT_NEAR(s.dets[0].width, 2.0, 0.1);
}

TEST(DepthWindowDetector, SeenObliquelyGivesTheWallsYaw) {
  const WindowGeometry truth = Facade().walls[0].Window(0);
  for (double yaw : {-0.5, 0.4}) {
    const Eigen::Vector2d c = truth.center.head<2>();
    const Pose uav = At(c.x() - 5.0 * std::cos(yaw), c.y() - 5.0 * std::sin(yaw), 2.2, yaw);
    const Shot s = Look(Facade(), uav);
    ASSERT_EQ(s.dets.size(), 1u) << yaw;
    EXPECT_NEAR(std::atan2(s.dets[0].normal.y(), s.dets[0].normal.x()), 0.0, DegToRad(3.0));
    EXPECT_LT((s.dets[0].center - truth.center).norm(), 0.1);
  }
}

TEST(DepthWindowDetector, EdgesCutByTheImageBorderAreInvalid) {
  // Close and to the side: the window runs off the right of the image; then close and
  // low, it runs off the top.
  Shot s = Look(Facade(), At(-1.6, 2.1, 2.2, 0.0));
  ASSERT_EQ(s.dets.size(), 1u);
  EXPECT_TRUE(s.dets[0].valid.left);
  EXPECT_FALSE(s.dets[0].valid.right);
  EXPECT_TRUE(s.dets[0].valid.top);
  EXPECT_TRUE(s.dets[0].valid.bottom);
  // The left edge is where it is, even if the width is not known.
  EXPECT_NEAR(s.dets[0].corners[DepthWindowDetection::kTopLeft].y(), 1.5, 0.06);
  s = Look(Facade(), At(-1.3, 0.5, 2.2, 0.0));
  ASSERT_EQ(s.dets.size(), 1u);
  EXPECT_FALSE(s.dets[0].valid.top);
  EXPECT_FALSE(s.dets[0].valid.bottom);
  EXPECT_TRUE(s.dets[0].valid.left);
  EXPECT_TRUE(s.dets[0].valid.right);
  EXPECT_NEAR(s.dets[0].width, 2.0, 0.1);
}

TEST(DepthWindowDetector, ProtrusionIsNotAHole) {
  DepthScene s = Facade();
  s.walls[0].openings.clear();
  SceneWall panel;  // a 2 x 1.5 m board standing 0.6 m in front of the wall
  panel.center = {-0.6, 0.5, 2.2};
  panel.yaw = 0.0;
  panel.width = 2.0;
  panel.height = 1.5;
  s.walls.push_back(panel);
  const Shot shot = Look(s, At(-5.0, 0.3, 2.2, 0.0));
  ASSERT_TRUE(shot.ok);
  EXPECT_TRUE(shot.dets.empty());
}

TEST(DepthWindowDetector, NoisyDepthStillFindsTheWindow) {
  const Shot s = Look(Facade(), At(-4.0, 0.3, 2.2, 0.0), 160, 90, 0.003);
  ASSERT_EQ(s.dets.size(), 1u);
  EXPECT_NEAR(s.dets[0].width, 2.0, 0.15);
}

TEST(DepthWindowDetector, AprioriSizeFilterDropsOtherSizes) {
  const CameraIntrinsics k = CameraIntrinsics::FromFov(160, 90, DegToRad(87.0));
  const CameraPose cam = CameraPose::FromUav(At(-5.0, 0.3, 2.2, 0.0));
  const DepthImage img = synthetic::RenderDepth(Facade(), k, 160, 90, cam);
  DepthDetectorParams p;
  p.apriori_sizes = {{1.0, 1.0}};
  DepthWindowDetector det(p);
  std::vector<DepthWindowDetection> out;
  ASSERT_TRUE(det.Detect(img, k, cam, &out));
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(det.stats().rejected_apriori, 1u);
  p.apriori_sizes = {{2.0, 1.5}};
  DepthWindowDetector det2(p);
  ASSERT_TRUE(det2.Detect(img, k, cam, &out));
  EXPECT_EQ(out.size(), 1u);
}

TEST(DepthWindowDetector, RefusesMalformedFrames) {
  DepthWindowDetector det;
  std::vector<DepthWindowDetection> out;
  const CameraIntrinsics k = CameraIntrinsics::FromFov(160, 90, DegToRad(87.0));
  DepthImage img;
  EXPECT_FALSE(det.Detect(img, k, CameraPose{}, &out));
  EXPECT_EQ(det.stats().last_rejection, DepthRejection::kEmpty);
  img.width = 160;
  img.height = 90;
  img.depth.assign(100, 1.0f);
  EXPECT_FALSE(det.Detect(img, k, CameraPose{}, &out));
  EXPECT_EQ(det.stats().last_rejection, DepthRejection::kSizeMismatch);
  img.depth.assign(160 * 90, 1.0f);
  CameraIntrinsics bad = k;
  bad.fx = 0.0;
  EXPECT_FALSE(det.Detect(img, bad, CameraPose{}, &out));
  EXPECT_EQ(det.stats().last_rejection, DepthRejection::kBadIntrinsics);
  CameraPose pose;
  pose.position.x() = std::nan("");
  EXPECT_FALSE(det.Detect(img, k, pose, &out));
  EXPECT_EQ(det.stats().last_rejection, DepthRejection::kBadPose);
  EXPECT_EQ(det.stats().frames_rejected, 4u);
  // NaN and negative pixels are just "no data".
  for (std::size_t i = 0; i < img.depth.size(); i += 7) img.depth[i] = (i % 2) ? std::nanf("") : -3.0f;
  EXPECT_TRUE(det.Detect(img, k, CameraPose{}, &out));
}

// Found by uavm_fuzz_depth_detector (docs/fuzzing.md): a hole one pixel wide in the last
// column (or one pixel high in the last row), seen with the camera rolled so that its
// pixels spread along the wall, had its pixel size measured against a neighbour beyond
// the image (a heap read past the ray table; ASan reports it in a -DUAVM_SANITIZE=ON build).
TEST(DepthWindowDetector, AHoleInTheLastColumnOrRowReadsNoRayBeyondTheImage) {
  const int w = 40, h = 30;
  const CameraIntrinsics k = CameraIntrinsics::FromFov(w, h, DegToRad(87.0));
  for (const bool column : {true, false}) {
    for (const double roll : {-0.4, 0.0, 0.4}) {
      DepthImage img;
      img.width = w;
      img.height = h;
      img.depth.assign(static_cast<std::size_t>(w * h), 3.0f);
      for (int i = 5; i < (column ? h - 5 : w - 5); ++i) {
        const int x = column ? w - 1 : i, y = column ? i : h - 1;
        img.depth[static_cast<std::size_t>(y * w + x)] = 0.0f;  // no data: behind the wall
      }
      Pose uav = At(-3.0, 0.0, 2.0, 0.0);
      uav.roll = roll;
      DepthWindowDetector det;
      std::vector<DepthWindowDetection> out;
      ASSERT_TRUE(det.Detect(img, k, CameraPose::FromUav(uav), &out));
      EXPECT_GE(det.stats().candidates, 1u) << "column " << column << " roll " << roll;
      for (const DepthWindowDetection& d : out) {
        EXPECT_TRUE(d.center.allFinite());
        EXPECT_TRUE(std::isfinite(d.width) && std::isfinite(d.height));
      }
    }
  }
}

}  // namespace
}  // namespace uavm
