// config_behaviour_test.cc — Parameters set in a configuration file change what the engine
// does: the LiDAR detector's edge candidates, an estimate's variance, where the bumper cuts
// a trajectory, which trajectories the command check refuses. Each flies through the
// programs' hooks (ApplyEngineConfig) into a runtime EngineLoop, as `uavm --config` does.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include "bindings/engine_config.h"
#include "drivers/synthetic/planar_scene.h"
#include "programs/engine_config_apply.h"
#include "runtime/engine_loop.h"

namespace uavm {
namespace {

// A mission file in a private directory, removed with the object.
struct MissionFile {
  explicit MissionFile(const std::string& source) {
    dir = ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_uavm_cfg_behaviour_" + std::to_string(getpid());
    ::mkdir(dir.c_str(), 0755);
    path = dir + "/mission.lua";
    std::ofstream(path) << source;
  }
  ~MissionFile() {
    std::remove(path.c_str());
    ::rmdir(dir.c_str());
  }
  std::string dir, path;
};

std::unique_ptr<runtime::EngineLoop> LoopFromConfig(const std::string& config_source, const std::string& mission) {
  lua::EngineConfig c;
  std::string error;
  EXPECT_TRUE(lua::LoadEngineConfigString(config_source, "cfg.lua", &c, &error)) << error;
  runtime::EngineLoopConfig lc;
  programs::ApplyEngineConfig(c, &lc);
  lc.mission = mission;
  auto loop = std::make_unique<runtime::EngineLoop>(lc);
  programs::ApplyEngineConfig(c, loop.get());
  return loop;
}

// A facade along y = 5 with a 2 m window (x in [-1, 1]) onto a room to y = 9, seen from
// the origin at 2 m in the outdoor mode.
LaserScan FacadeScan() {
  std::vector<synthetic::PlanarSegment> scene;
  synthetic::AddWall(&scene, {-6, 5}, {6, 5}, {{5.0, 7.0, false}});
  synthetic::AddWall(&scene, {-6, 9}, {6, 9});
  synthetic::AddWall(&scene, {-6, 5}, {-6, 9});
  synthetic::AddWall(&scene, {6, 5}, {6, 9});
  Pose uav;
  uav.position = {0, 0, 2};
  return synthetic::CastPlanarScan(scene, uav, synthetic::PlanarScannerModel::Stability());
}

Pose At(double x, double y, double z) {
  Pose p;
  p.position = {x, y, z};
  return p;
}

const char* kApriori = "apriori = { {width = 2, height = 1.5, altitude = 2} }";

// The edge candidates of one scan: range jumps (Alg. 1), corners (Alg. 2), where they are.
struct Candidates {
  int jumps = 0, corners = 0;
  std::string beams;
  std::size_t detections = 0;
};

TEST(ConfigBehaviour, SegmentThresholdChangesTheCandidatesOfAScan) {
  MissionFile m("return { tick = function(ctx, cmd) cmd:hover() end }");
  const LaserScan scan = FacadeScan();
  auto candidates = [&](const std::string& lidar) {
    auto loop = LoopFromConfig(std::string("return { ") + kApriori + ", pipeline = { lidar = { " + lidar + " } } }", m.path);
    loop->OnScan(scan, At(0, 0, 2));
    Candidates c;
    for (const EdgeCandidate& e : loop->pipeline().lidar().candidates()) {
      (e.kind == EdgeKind::kCorner ? c.corners : c.jumps) += 1;
      c.beams += std::to_string(e.beam) + " ";
    }
    c.detections = loop->pipeline().last_lidar_detections().size();
    return c;
  };
  const Candidates defaults = candidates("");
  // The window's jamb edges and the facade's ends are range jumps with the default 0.3 m.
  EXPECT_EQ(defaults.jumps, 4) << defaults.beams;
  EXPECT_EQ(defaults.corners, 0);
  EXPECT_EQ(defaults.detections, 1u) << "the window is found";
  // Above the window's 4 m depth step its edges are no range jumps: IEPF finds them as
  // corners (the window is still found, from its corners).
  const Candidates coarse = candidates("d_thr_sef = 4.9");
  EXPECT_EQ(coarse.jumps, 2) << coarse.beams;
  EXPECT_EQ(coarse.corners, 2);
  // Below the beam-to-beam steps of the facade seen obliquely, the facade breaks up
  // nearer the UAV: the outer jumps move in.
  const Candidates fine = candidates("d_thr_sef = 0.02");
  EXPECT_EQ(fine.jumps, 4);
  EXPECT_NE(fine.beams, defaults.beams);
}

TEST(ConfigBehaviour, MeasurementNoiseChangesAnEstimatesVariance) {
  MissionFile m("return { tick = function(ctx, cmd) cmd:hover() end }");
  const LaserScan scan = FacadeScan();
  auto variance = [&](const std::string& estimator) {
    auto loop = LoopFromConfig(std::string("return { ") + kApriori + ", pipeline = { estimator = { " + estimator + " } } }", m.path);
    for (int k = 1; k <= 10; ++k) {
      loop->OnScan(scan, At(0, 0, 2));
      loop->pipeline().Tick(0.05 * k, {0, 0, 2});
    }
    const auto& e = loop->pipeline().estimator().estimates();
    EXPECT_EQ(e.size(), 1u);
    return e.empty() ? 0.0 : e[0].P(kCy, kCy);
  };
  const double base = variance("");
  const double noisy = variance("r_lidar = {0.04, 0.04, 0.04, 0.04}, lidar_quantisation = false");
  const double quiet = variance("r_lidar = {1e-4, 1e-4, 1e-4, 1e-4}, lidar_quantisation = false");
  EXPECT_GT(base, 0.0);
  EXPECT_GT(noisy, 2 * quiet) << "var(cy) with R_lidar 0.04: " << noisy << ", with 1e-4: " << quiet;
  EXPECT_GT(variance("p0 = {4, 4, 4, 4, 4, 4}"), base) << "a larger initial covariance";
}

// A UAV at the origin facing a wall 3 m ahead (y = 3) that the mission flies at.
struct WallAhead {
  WallAhead() : mission("return { tick = function(ctx, cmd) cmd:line({ x = 0, y = 2.8, z = 2 }, { speed = 1 }) end }") {
    std::vector<synthetic::PlanarSegment> scene;
    synthetic::AddWall(&scene, {-5, 3}, {5, 3});
    scan = synthetic::CastPlanarScan(scene, At(0, 0, 2), synthetic::PlanarScannerModel::Sensitivity());
  }
  // The command the engine would send on the first tick, and the loop's counters.
  MissionCommand Fly(const std::string& config, runtime::EngineLoopStats* stats) {
    auto loop = LoopFromConfig(config, mission.path);
    runtime::TickInput in;
    in.pose = At(0, 0, 2);
    in.altitude = 2;
    std::string error;
    EXPECT_TRUE(loop->Start(in, &error)) << error;
    loop->OnScan(scan, in.pose, true);
    in.t = 0.02;
    const MissionCommand cmd = loop->Tick(in);
    *stats = loop->stats();
    return cmd;
  }
  MissionFile mission;
  LaserScan scan;
};

TEST(ConfigBehaviour, BumperRadiusChangesWhereATrajectoryIsCut) {
  WallAhead w;
  runtime::EngineLoopStats s;
  const MissionCommand near = w.Fly("return { bumper = { radius = 0.6 } }", &s);
  ASSERT_EQ(near.kind, MissionCommand::Kind::kTrajectory);
  EXPECT_EQ(s.trajectories_cut, 1);
  const MissionCommand far = w.Fly("return { bumper = { radius = 1.5 } }", &s);
  ASSERT_EQ(far.kind, MissionCommand::Kind::kTrajectory);
  const double end_near = near.trajectory.points[near.trajectory.size - 1].y;
  const double end_far = far.trajectory.points[far.trajectory.size - 1].y;
  EXPECT_LE(end_near, 3.0 - 0.6 + 1e-9);
  EXPECT_LE(end_far, 3.0 - 1.5 + 1e-9);
  EXPECT_GT(end_near - end_far, 0.7) << "cut at y = " << end_near << " and " << end_far;
  const MissionCommand off = w.Fly("return { bumper = { enabled = false } }", &s);
  EXPECT_EQ(s.trajectories_cut, 0);
  EXPECT_NEAR(off.trajectory.points[off.trajectory.size - 1].y, 2.8, 1e-9);
}

TEST(ConfigBehaviour, CommandLimitsRefuseATrajectoryAcceptedBefore) {
  WallAhead w;
  runtime::EngineLoopStats s;
  EXPECT_EQ(w.Fly("return {}", &s).kind, MissionCommand::Kind::kTrajectory);
  EXPECT_EQ(s.commands_refused, 0);
  // 1 m/s is within the default 2 m/s, not within 0.5 m/s.
  EXPECT_EQ(w.Fly("return { limits = { v_max = 0.5 } }", &s).kind, MissionCommand::Kind::kHover);
  EXPECT_EQ(s.commands_refused, 1);
  EXPECT_NE(s.last_refusal.find("limit 0.5 m/s"), std::string::npos) << s.last_refusal;
  // A geofence below the goal refuses it too (as a world's bounds would in the simulator).
  EXPECT_EQ(w.Fly("return { limits = { fence_max = {10, 2, 10} } }", &s).kind, MissionCommand::Kind::kHover);
  EXPECT_EQ(s.commands_refused, 1);
}

TEST(ConfigBehaviour, WallFollowingDefaultsReachTheMissionsFollowers) {
  MissionFile m(
      "local wf\n"
      "return { init = function() wf = uavm.WallFollower() end,\n"
      "         tick = function(ctx, cmd) cmd:log(tostring(wf)); cmd:finish(true) end }");
  auto loop = LoopFromConfig("return { wall_follow = { d_des = 2.5, counter_clockwise = false } }", m.path);
  runtime::TickInput in;
  in.pose = At(0, 0, 2);
  std::string error;
  ASSERT_TRUE(loop->Start(in, &error)) << error;
  loop->Tick(in);
  ASSERT_FALSE(loop->host().log().empty());
  EXPECT_NE(loop->host().log().back().find("uavm.WallFollower(d_des=2.5, clockwise)"), std::string::npos)
      << loop->host().log().back();
}

}  // namespace
}  // namespace uavm
