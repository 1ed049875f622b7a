// allocation_test.cc — The engine's per-scan / per-step paths do not allocate once warm.
//
// A separate test program, because it replaces the global operator new to count heap
// allocations. "Warm" means after the buffers have seen inputs of this size once.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "drivers/synthetic/depth_scene.h"
#include "drivers/synthetic/planar_scene.h"
#include "engine/common/angles.h"
#include "engine/estimation/altitude_filter.h"
#include "engine/estimation/window_estimator.h"
#include "engine/perception/depth_window_detector.h"
#include "engine/perception/lidar_window_detector.h"
#include "engine/planning/flythrough_goals.h"
#include "engine/planning/wall_following.h"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace uavm {
namespace {

template <typename F>
long AllocationsDuring(F&& f) {
  const long before = g_allocations.load();
  f();
  return g_allocations.load() - before;
}

TEST(Allocation, LidarDetectionEstimatorAndPlannersAreAllocationFreeWhenWarm) {
  std::vector<synthetic::PlanarSegment> scene;
  synthetic::AddWall(&scene, {0, -15}, {0, 15}, {{8.0, 10.0, true}, {14.0, 16.0, false}, {20.0, 22.0, true}});
  synthetic::AddWall(&scene, {5, -15}, {5, 15});
  Pose uav;
  uav.position = {-6.0, 0.5, 2.5};
  const LaserScan scan = synthetic::CastPlanarScan(scene, uav, synthetic::PlanarScannerModel::Sensitivity());
  const std::vector<AprioriWindow> apriori = {{2.0, 2.0, 2.5}};
  LidarWindowDetector det;
  WindowEstimator est(EstimationMode::kLidarApriori, {}, apriori);
  AltitudeFilter alt;
  WallFollower follower;
  TrajectoryReference ref;
  std::vector<LidarWindowDetection> out;
  out.reserve(16);
  LidarScanContext ctx;
  ctx.uav = uav;
  double t = 0.0;
  auto tick = [&] {
    det.ProcessScan(scan);
    out.clear();
    det.DetectStandalone(apriori, ctx, &out);
    for (const auto& d : out) est.AddLidarDetection(d);
    est.Step(uav.position, t += 0.05);
    alt.Update(2.5, 1.0, 0.0, 0.0);
    follower.Update(det.scan(), uav);
    if (est.Best()) ApproachTrajectory(est.Best()->Geometry(), uav.position, FlythroughParams{}, &ref);
  };
  // Warming up allocates (the counter works); afterwards nothing may.
  EXPECT_GT(AllocationsDuring([&] {
              for (int i = 0; i < 50; ++i) tick();
            }),
            0);
  ASSERT_NE(est.Best(), nullptr);
  EXPECT_EQ(AllocationsDuring([&] {
              for (int i = 0; i < 200; ++i) tick();
            }),
            0);
}

TEST(Allocation, DepthDetectionIsAllocationFreeWhenWarm) {
  synthetic::DepthScene scene;
  synthetic::SceneWall wall;
  wall.center = {0.0, 0.0, 3.0};
  wall.width = 20.0;
  wall.height = 6.0;
  wall.openings = {{0.5, 2.2, 2.0, 1.5}};
  scene.walls.push_back(wall);
  scene.ground = true;
  Pose uav;
  uav.position = {-5.0, 0.0, 2.2};
  const CameraIntrinsics k = CameraIntrinsics::FromFov(160, 90, DegToRad(87.0));
  const CameraPose cam = CameraPose::FromUav(uav);
  const DepthImage img = synthetic::RenderDepth(scene, k, 160, 90, cam);
  DepthWindowDetector det;
  std::vector<DepthWindowDetection> out;
  out.reserve(16);
  det.Detect(img, k, cam, &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(AllocationsDuring([&] {
              for (int i = 0; i < 20; ++i) det.Detect(img, k, cam, &out);
            }),
            0);
}

}  // namespace
}  // namespace uavm
