// engine_bench.cc — Google Benchmark figures for the engine's hot paths.
//
// Targets (../shared/DESIGN.md): LiDAR detection on a 1067-beam scan <= 10 us median;
// estimator step with 10 live windows <= 5 us. Results go to docs/performance.md.
#include <benchmark/benchmark.h>

#include <random>

#include "drivers/synthetic/depth_scene.h"
#include "drivers/synthetic/planar_scene.h"
#include "engine/common/angles.h"
#include "engine/estimation/altitude_filter.h"
#include "engine/estimation/window_estimator.h"
#include "engine/perception/depth_window_detector.h"
#include "engine/perception/lidar_window_detector.h"
#include "engine/planning/trajectory.h"
#include "engine/planning/bumper.h"
#include "engine/planning/wall_following.h"
#include "tests/support/carmen_log.h"

namespace uavm {
namespace {

using synthetic::AddWall;

// The MBZIRC-like facade from outside: three windows (two covered), a room behind, noise.
LaserScan FacadeScan(const synthetic::PlanarScannerModel& model) {
  std::vector<synthetic::PlanarSegment> scene;
  AddWall(&scene, {0, -15}, {0, 15}, {{8.0, 10.0, true}, {14.0, 16.0, false}, {20.0, 22.0, true}});
  AddWall(&scene, {5, -15}, {5, 15});
  AddWall(&scene, {-20, -8}, {-9, -8});  // something behind the UAV too
  Pose uav;
  uav.position = {-6.0, 0.5, 2.5};
  uav.yaw = 0.2;
  std::mt19937_64 rng(1);
  synthetic::PlanarScannerModel m = model;
  m.range_noise_sigma = 0.01;
  return synthetic::CastPlanarScan(scene, uav, m, &rng);
}

void BM_LidarDetection1067(benchmark::State& state) {
  const LaserScan scan = FacadeScan(synthetic::PlanarScannerModel::Sensitivity());
  LidarWindowDetector det;
  const std::vector<AprioriWindow> apriori = {{2.0, 2.0, 2.5}};
  LidarScanContext ctx;
  ctx.uav.position = {-6.0, 0.5, 2.5};
  ctx.uav.yaw = 0.2;
  std::vector<LidarWindowDetection> out;
  out.reserve(16);
  for (auto _ : state) {
    det.ProcessScan(scan);
    out.clear();
    det.DetectStandalone(apriori, ctx, &out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["beams"] = static_cast<double>(scan.ranges.size());
  state.counters["candidates"] = static_cast<double>(det.candidates().size());
  state.counters["detections"] = static_cast<double>(out.size());
}
BENCHMARK(BM_LidarDetection1067);

// A hostile scan (issue 10, docs/fuzzing.md): 16 384 beams (ScanLimits::max_beams)
// alternating between 5 m and 6 m every `run` beams, every jump an edge, through the
// detector as the pipeline runs it with an a-priori window. Before the per-beam segment
// lookups and Alg. 4's shortcuts, run 1 took 1.6–1.8 s a scan.
void BM_LidarDetectionNoisyScan(benchmark::State& state) {
  const int run = static_cast<int>(state.range(0));
  LaserScan scan;
  scan.angle_min = -kPi;
  scan.angle_increment = kTwoPi / 16384;
  scan.ranges.resize(16384);
  for (int i = 0; i < 16384; ++i) scan.ranges[i] = (i / run) % 2 ? 5.0 : 6.0;
  LidarWindowDetector det;
  const std::vector<AprioriWindow> apriori = {{1.2, 1.0, 1.5}};
  LidarScanContext ctx;
  ctx.uav.position = {0.0, 0.0, 1.5};
  std::vector<LidarWindowDetection> out;
  for (auto _ : state) {
    det.ProcessScan(scan);
    out.clear();
    det.DetectStandalone(apriori, ctx, &out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["candidates"] = static_cast<double>(det.candidates().size());
}
BENCHMARK(BM_LidarDetectionNoisyScan)->Arg(1)->Arg(3)->Arg(8)->Unit(benchmark::kMillisecond);

void BM_LidarDetectionRealScans(benchmark::State& state) {
  const std::string dir = testing::RealScansDir();
  std::vector<testing::CarmenScan> scans;
  std::string error;
  if (dir.empty() || !testing::ReadCarmenLog(dir + "/intel.log.gz", &scans, &error) ||
      !testing::ReadCarmenLog(dir + "/csail.log.gz", &scans, &error) ||
      !testing::ReadCarmenLog(dir + "/aces.log.gz", &scans, &error)) {
    state.SkipWithError("real scans not found");
    return;
  }
  LidarWindowDetector det;
  const std::vector<AprioriWindow> doors = {{0.9, 2.0, 1.0}};
  std::vector<LidarWindowDetection> out;
  out.reserve(64);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& s = scans[i++ % scans.size()];
    LidarScanContext ctx;
    ctx.uav = s.pose;
    ctx.uav.position.z() = 0.3;
    ctx.inside = true;
    det.ProcessScan(s.scan);
    out.clear();
    det.DetectStandalone(doors, ctx, &out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["scans"] = static_cast<double>(scans.size());
}
BENCHMARK(BM_LidarDetectionRealScans);

void BM_EstimatorStep10Windows(benchmark::State& state) {
  const std::vector<AprioriWindow> apriori = {{2.0, 2.0, 2.5}};
  WindowEstimator est(EstimationMode::kLidarApriori, {}, apriori);
  std::vector<LidarWindowDetection> dets;
  for (int i = 0; i < 10; ++i) {
    LidarWindowDetection d;
    d.e1 = {0.0, 4.0 * i - 1.0};
    d.e2 = {0.0, 4.0 * i + 1.0};
    d.z = 2.5;
    d.apriori_index = 0;
    dets.push_back(d);
  }
  const Eigen::Vector3d uav(-5.0, 0.0, 2.5);
  for (const auto& d : dets) est.AddLidarDetection(d);
  est.Step(uav, 0.0);
  double t = 0.0;
  for (auto _ : state) {
    for (const auto& d : dets) est.AddLidarDetection(d);
    est.Step(uav, t += 0.05);
    benchmark::DoNotOptimize(est.estimates().data());
  }
  state.counters["windows"] = static_cast<double>(est.estimates().size());
}
BENCHMARK(BM_EstimatorStep10Windows);

void BM_AltitudeFilterStep(benchmark::State& state) {
  AltitudeFilter f;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 0.01);
  std::vector<double> lower(1024);
  for (double& v : lower) v = 2.0 + n(rng);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(f.Update(lower[i++ & 1023], 1.3, 0.01, 0.02));
}
BENCHMARK(BM_AltitudeFilterStep);

void BM_LineTrajectory40Points(benchmark::State& state) {
  TrajectoryReference ref;
  LineTrajectoryParams p;
  p.v_des = 1.0;
  const Eigen::Vector3d a(0, 0, 2), b(8, 0, 2);
  for (auto _ : state) {
    SampleLineTrajectory(a, b, HeadingRule::Facing({10.0, 1.0}), p, &ref);
    benchmark::DoNotOptimize(ref.points.data());
  }
  state.counters["points"] = ref.size;
}
BENCHMARK(BM_LineTrajectory40Points);

void BM_WallFollowerStep(benchmark::State& state) {
  std::vector<synthetic::PlanarSegment> room;
  AddWall(&room, {-4, -4}, {4, -4});
  AddWall(&room, {4, -4}, {4, 4}, {{3.0, 5.0}});
  AddWall(&room, {4, 4}, {-4, 4});
  AddWall(&room, {-4, 4}, {-4, -4});
  Pose uav;
  uav.position = {2.5, 0.0, 1.5};
  uav.yaw = kPi;
  PreparedScan scan;
  PrepareScan(synthetic::CastPlanarScan(room, uav, synthetic::PlanarScannerModel::Sensitivity()), {}, &scan, nullptr);
  WallFollower f;
  for (auto _ : state) benchmark::DoNotOptimize(f.Update(scan, uav));
}
BENCHMARK(BM_WallFollowerStep);

// The command check's bumper: a 1067-beam scan of a room put in the world frame
// (SetScan, once per scan) and a 40-point (8 s) line checked against it (Cut, every tick).
void BM_BumperCut40Points(benchmark::State& state) {
  std::vector<synthetic::PlanarSegment> room;
  AddWall(&room, {-4, -4}, {4, -4});
  AddWall(&room, {4, -4}, {4, 4});
  AddWall(&room, {4, 4}, {-4, 4});
  AddWall(&room, {-4, 4}, {-4, -4});
  Pose uav;
  uav.position = {0.0, -2.5, 1.5};
  PreparedScan scan;
  PrepareScan(synthetic::CastPlanarScan(room, uav, synthetic::PlanarScannerModel::Sensitivity()), {}, &scan, nullptr);
  Bumper bumper;
  TrajectoryReference line, ref;
  LineTrajectoryParams p;
  SampleLineTrajectory(uav.position, {3.0, -2.5, 1.5}, HeadingRule::Fixed(0.0), p, &line);
  int kept = 0;
  bumper.SetScan(scan, uav);
  for (auto _ : state) {
    if (state.range(0)) bumper.SetScan(scan, uav);
    ref = line;
    kept = bumper.Cut(uav.position, &ref).kept;
    benchmark::DoNotOptimize(kept);
  }
  state.counters["kept"] = kept;
  state.SetLabel(state.range(0) ? "SetScan + Cut" : "Cut");
}
BENCHMARK(BM_BumperCut40Points)->Arg(0)->Arg(1);

void DepthBench(benchmark::State& state, int w, int h) {
  synthetic::DepthScene scene;
  synthetic::SceneWall wall;
  wall.center = {0.0, 0.0, 3.0};
  wall.width = 20.0;
  wall.height = 6.0;
  wall.openings = {{0.5, 2.2, 2.0, 1.5}, {-4.0, 2.2, 2.0, 1.5}};
  scene.walls.push_back(wall);
  synthetic::SceneWall back = wall;
  back.center.x() = 4.0;
  back.yaw = kPi;
  back.openings.clear();
  scene.walls.push_back(back);
  scene.ground = true;
  Pose uav;
  uav.position = {-5.0, 0.0, 2.2};
  const CameraIntrinsics k = CameraIntrinsics::FromFov(w, h, DegToRad(87.0));
  const CameraPose cam = CameraPose::FromUav(uav);
  std::mt19937_64 rng(2);
  const DepthImage img = synthetic::RenderDepth(scene, k, w, h, cam, 10.0, 0.002, &rng);
  DepthWindowDetector det;
  std::vector<DepthWindowDetection> out;
  for (auto _ : state) {
    det.Detect(img, k, cam, &out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["detections"] = static_cast<double>(out.size());
}
void BM_DepthDetection160x90(benchmark::State& state) { DepthBench(state, 160, 90); }
void BM_DepthDetection1280x720(benchmark::State& state) { DepthBench(state, 1280, 720); }
BENCHMARK(BM_DepthDetection160x90);
BENCHMARK(BM_DepthDetection1280x720);

}  // namespace
}  // namespace uavm

BENCHMARK_MAIN();
