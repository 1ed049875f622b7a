// hover_hold_test.cc — A run of hover ticks holds one point: where the first of them found
// the UAV (EngineLoop::LatchHover). Re-reading the pose at every hover tick held the UAV
// wherever the last gust had left it: a UAV held by the bumper 0.48 m from a pier was blown
// into it so (generated windy 11).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "drivers/synthetic/planar_scene.h"
#include "runtime/engine_loop.h"

namespace uavm {
namespace {

struct MissionFile {
  explicit MissionFile(const std::string& source)
      : path(::testing::TempDir() + "/" + std::to_string(::getpid()) + "_hover_hold_" +
             std::to_string(reinterpret_cast<std::uintptr_t>(this)) + ".lua") {
    std::ofstream(path) << source;
  }
  ~MissionFile() { std::remove(path.c_str()); }
  std::string path;
};

runtime::TickInput At(double x, double y, double z, double t, double yaw = 0.0, double vx = 0.0) {
  runtime::TickInput in;
  in.t = t;
  in.pose.position = {x, y, z};
  in.pose.yaw = yaw;
  in.velocity = {vx, 0, 0};
  in.altitude = z;
  return in;
}

// Hovers, except for one line between t = 0.1 and 0.12 s.
const char* kHoverMission =
    "return { tick = function(ctx, cmd)\n"
    "  if ctx.t > 0.09 and ctx.t < 0.11 then cmd:line({ x = ctx.pose.x + 1, y = ctx.pose.y, z = ctx.pose.z })\n"
    "  else cmd:hover() end\n"
    "end }";

// The engine loop flying kHoverMission, started at (x, 0, 2).
std::unique_ptr<runtime::EngineLoop> StartLoop(const MissionFile& m, double x = 0.0) {
  runtime::EngineLoopConfig c;
  c.mission = m.path;
  auto loop = std::make_unique<runtime::EngineLoop>(c);
  std::string error;
  EXPECT_TRUE(loop->Start(At(x, 0, 2, 0), &error)) << error;
  return loop;
}

void ExpectHold(const MissionCommand& c, double x, double y, double z, double yaw) {
  ASSERT_EQ(c.kind, MissionCommand::Kind::kHover);
  ASSERT_TRUE(c.hold.has_value());
  EXPECT_DOUBLE_EQ(c.hold->x, x);
  EXPECT_DOUBLE_EQ(c.hold->y, y);
  EXPECT_DOUBLE_EQ(c.hold->z, z);
  EXPECT_DOUBLE_EQ(c.hold->yaw, yaw);
}

TEST(HoverHold, ARunOfHoverTicksHoldsThePointWhereItBegan) {
  MissionFile m(kHoverMission);
  auto owned = StartLoop(m);
  runtime::EngineLoop& loop = *owned;
  ExpectHold(loop.Tick(At(0, 0, 2, 0.02, 0.1)), 0, 0, 2, 0.1);
  // Blown 0.4 m aside and turned: still held where the hover began.
  ExpectHold(loop.Tick(At(0.4, 0.1, 2.1, 0.04, 0.3)), 0, 0, 2, 0.1);
  ExpectHold(loop.Tick(At(-0.3, 0.2, 1.9, 0.06, 0.0)), 0, 0, 2, 0.1);
  // A jump of the estimate by more than a metre: held where the UAV is now.
  ExpectHold(loop.Tick(At(1.5, 0, 2, 0.08)), 1.5, 0, 2, 0);
  // A line in between ends the run; the next hover holds where it finds the UAV.
  EXPECT_EQ(loop.Tick(At(1.5, 0, 2, 0.10)).kind, MissionCommand::Kind::kTrajectory);
  ExpectHold(loop.Tick(At(1.6, 0, 2, 0.12)), 1.6, 0, 2, 0);
  ExpectHold(loop.Tick(At(1.7, 0, 2, 0.14)), 1.6, 0, 2, 0);
}

// A hover that begins at speed lets the UAV brake on its velocity (the point follows it)
// and latches where it has slowed below 0.2 m/s: held where the hover began, it overshot
// by a quarter of a metre at 1 m/s and came back.
TEST(HoverHold, ThePointIsLatchedOnceTheUavHasBraked) {
  MissionFile m(kHoverMission);
  auto owned = StartLoop(m);
  runtime::EngineLoop& loop = *owned;
  ExpectHold(loop.Tick(At(0, 0, 2, 0.02, 0, 1.0)), 0, 0, 2, 0);
  ExpectHold(loop.Tick(At(0.1, 0, 2, 0.04, 0, 0.5)), 0.1, 0, 2, 0);
  ExpectHold(loop.Tick(At(0.15, 0, 2, 0.06, 0, 0.1)), 0.15, 0, 2, 0);  // slow: latched here
  ExpectHold(loop.Tick(At(0.3, 0, 2, 0.08, 0, 0.4)), 0.15, 0, 2, 0);   // a gust: held
}

// The way back to the held point must be one the bumper allows: blown towards a wall,
// back away from it is fine; a held point within the bumper's radius of the wall and nearer
// to it than the UAV is (blown away from it, or the estimate moved) is dropped for where
// the UAV is.
TEST(HoverHold, TheHeldPointIsDroppedWhereTheBumperWouldNotLetTheUavBack) {
  MissionFile m(kHoverMission);
  std::vector<synthetic::PlanarSegment> wall;
  synthetic::AddWall(&wall, {1.0, -3}, {1.0, 3});  // 1 m ahead of the start
  Pose pose;
  pose.position = {0, 0, 2};
  const LaserScan scan = synthetic::CastPlanarScan(wall, pose, synthetic::PlanarScannerModel::Stability());
  auto owned = StartLoop(m, 0.5);
  runtime::EngineLoop& loop = *owned;
  loop.OnScan(scan, pose, false);
  ExpectHold(loop.Tick(At(0.5, 0, 2, 0.02)), 0.5, 0, 2, 0);  // 0.5 m from the wall
  // Blown to 0.3 m from the wall: the way back is away from it, allowed.
  ExpectHold(loop.Tick(At(0.7, 0, 2, 0.04)), 0.5, 0, 2, 0);
  // Blown back out to 0.8 m: the held point, 0.5 m from the wall (inside the 0.6 m radius)
  // and nearer to it than the UAV, is not allowed; held here instead.
  ExpectHold(loop.Tick(At(0.2, 0, 2, 0.06)), 0.2, 0, 2, 0);
  ExpectHold(loop.Tick(At(0.25, 0, 2, 0.08)), 0.2, 0, 2, 0);
}

}  // namespace
}  // namespace uavm
