// sim_bench.cc — Google Benchmark figures for the simulator (docs/performance.md).
//
// Targets (../shared/DESIGN.md): a whole mission >= 500x real time without depth frames,
// >= 100x with the depth camera rendered. The 3-minute flights here run the engine's
// perception and estimation on the simulated sensors too; the Lua mission tick is not
// in them yet (it comes with the Lua engine).
#include <benchmark/benchmark.h>

#include <chrono>

#include "drivers/sim/simulator.h"
#include "drivers/sim/world_loader.h"
#include "engine/engine_pipeline.h"

namespace uavm::sim {
namespace {

const World& Mbzirc() {
  static const World w = LoadWorldFile(std::string(UAVM_SOURCE_DIR) + "/examples/worlds/mbzirc_building.lua");
  return w;
}

void BM_SimLidarScan(benchmark::State& state) {
  const Scene scene(Mbzirc());
  const LidarMode mode = state.range(0) ? LidarMode::kSensitivity : LidarMode::kStability;
  LidarConfig cfg;
  std::mt19937_64 rng(1);
  const Eigen::Matrix3d r = BodyRotation(0.02, -0.03, 1.2);
  for (auto _ : state) benchmark::DoNotOptimize(RenderLidar(scene, {-4.0, -12.0, 2.2}, r, mode, cfg, &rng));
  state.SetLabel(ToString(mode));
}
BENCHMARK(BM_SimLidarScan)->Arg(0)->Arg(1);

void BM_SimDepthFrame(benchmark::State& state) {
  const Scene scene(Mbzirc());
  DepthCameraConfig cfg;
  cfg.width = static_cast<int>(state.range(0));
  cfg.height = cfg.width * 9 / 16;
  const CameraIntrinsics k = CameraIntrinsics::FromFov(cfg.width, cfg.height, cfg.hfov);
  Pose uav;
  uav.position = {-2.5, -9.0, 2.2};
  uav.yaw = 1.57;
  const CameraPose cam = CameraPose::FromUav(uav, cfg.offset);
  std::mt19937_64 rng(1);
  for (auto _ : state) benchmark::DoNotOptimize(RenderDepth(scene, cam, k, cfg, &rng));
}
BENCHMARK(BM_SimDepthFrame)->Arg(160)->Arg(1280)->Unit(benchmark::kMicrosecond);

void BM_SimOneSecond(benchmark::State& state) {
  SimConfig cfg;
  cfg.depth_enabled = state.range(0) != 0;
  Simulator sim(Mbzirc(), cfg, 1);
  TrajectoryReference ref;
  LineTrajectoryParams lp;
  SampleLineTrajectory(sim.truth().position, {10.0, -12.0, 2.2}, HeadingRule::Fixed(1.57), lp, &ref);
  sim.SetReference(ref);
  for (auto _ : state) {
    sim.RunFor(1.0);
    benchmark::DoNotOptimize(sim.TakeScan());
    benchmark::DoNotOptimize(sim.TakeDepthFrame());
  }
  state.SetLabel(cfg.depth_enabled ? "with depth" : "without depth");
}
BENCHMARK(BM_SimOneSecond)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Three minutes along and around the MBZIRC facade with the engine's LiDAR detector,
// window estimator and (with depth) depth detector on every frame.
void BM_SimThreeMinuteFlight(benchmark::State& state) {
  const bool depth = state.range(0) != 0;
  double rtf = 0.0;
  for (auto _ : state) {
    SimConfig cfg;
    cfg.depth_enabled = depth;
    Simulator sim(Mbzirc(), cfg, 2);
    EnginePipeline pipeline(depth ? EstimationMode::kRealsenseLidarApriori : EstimationMode::kLidarApriori,
                            Mbzirc().apriori);
    TrajectoryReference ref;
    LineTrajectoryParams lp;
    const Eigen::Vector3d waypoints[] = {{-12, -12, 2.2}, {12, -12, 2.2}, {12, -14, 7.2}, {-12, -14, 7.2}};
    int wp = 0;
    const auto t0 = std::chrono::steady_clock::now();
    while (sim.time() < 180.0) {
      if ((sim.EstimatedPose().position - waypoints[wp]).norm() < 0.3) wp = (wp + 1) % 4;
      SampleLineTrajectory(sim.EstimatedPose().position, waypoints[wp], HeadingRule::Fixed(1.57), lp, &ref);
      sim.SetReference(ref);
      for (int i = 0; i < 2; ++i) {  // 50 Hz planning
        sim.Step();
        if (auto s = sim.TakeScan()) {
          ApplyRplidarArrayConvention(s->scan);
          pipeline.OnScan(s->scan, s->pose, false, std::nullopt);
        }
        if (auto f = sim.TakeDepthFrame()) pipeline.OnDepthFrame(f->image, f->intrinsics, f->camera);
        pipeline.Tick(sim.time(), sim.EstimatedPose().position);
      }
    }
    rtf = 180.0 / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(pipeline.estimator().estimates().data());
  }
  state.counters["real_time_factor"] = rtf;
  state.SetLabel(depth ? "with depth camera" : "LiDAR only");
}
BENCHMARK(BM_SimThreeMinuteFlight)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace uavm::sim

BENCHMARK_MAIN();
