// command_attack_test.cc — Issue 10, cause 5: the command check refuses what no tracker
// should fly: a dt of 1e-300, references below the ground or above a known ceiling; and
// the bumper keeps the latest scan that sees black.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "drivers/synthetic/planar_scene.h"
#include "engine/command/command_check.h"
#include "engine/common/angles.h"
#include "runtime/engine_loop.h"

namespace uavm {
namespace {

TrajectoryReference Line(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double dt, int n = 10) {
  TrajectoryReference r;
  r.dt = dt;
  for (int i = 1; i <= n; ++i) {
    const Eigen::Vector3d p = from + (to - from) * (static_cast<double>(i) / n);
    r.Push({p.x(), p.y(), p.z(), 0.0});
  }
  return r;
}

TEST(CommandAttack, DtMustBeFiniteAndBounded) {
  const CommandLimits limits;
  const Eigen::Vector3d uav(0, 0, 2);
  // A single point: no speed to check, so only the dt check can refuse it.
  for (double dt : {1e-300, 0.0, -0.2, 1e300, HUGE_VAL, std::nan(""), 0.005, 11.0}) {
    TrajectoryReference r;
    r.dt = dt;
    r.Push({0.1, 0, 2, 0});
    const std::string why = CheckTrajectory(r, uav, limits);
    EXPECT_NE(why.find("trajectory dt"), std::string::npos) << dt << ": '" << why << "'";
  }
  TrajectoryReference ok;
  ok.dt = 0.2;
  ok.Push({0.1, 0, 2, 0});
  EXPECT_EQ(CheckTrajectory(ok, uav, limits), "");
}

TEST(CommandAttack, ReferencesBelowTheGroundAreRefused) {
  const CommandLimits limits;  // ground_clearance 0.2 m
  const Eigen::Vector3d uav(0, 0, 1);
  CommandSurroundings around;
  around.ground_z = 0.0;
  // Inside the geofence (fence_min z = -1e4), through the ground.
  const TrajectoryReference down = Line(uav, {0, 0, -0.5}, 1.0, 10);
  EXPECT_NE(CheckTrajectory(down, uav, limits, around).find("below the ground"), std::string::npos);
  // Without a rangefinder reading the engine knows no ground: only the geofence holds.
  EXPECT_EQ(CheckTrajectory(down, uav, limits), "");
  // Down to 0.35 m (cmd:land's height) is fine.
  EXPECT_EQ(CheckTrajectory(Line(uav, {0, 0, 0.35}, 1.0, 10), uav, limits, around), "");
  // The lower rangefinder sees a table 0.8 m below the UAV: no point under the UAV into it.
  CommandSurroundings table;
  table.below_z = 0.2;
  EXPECT_NE(CheckTrajectory(Line(uav, {0, 0, 0.3}, 1.0, 10), uav, limits, table).find("lower rangefinder"),
            std::string::npos);
  // Away from under the UAV, the rangefinder says nothing.
  EXPECT_EQ(CheckTrajectory(Line(uav, {1.0, 0, 0.3}, 1.0, 10), uav, limits, table), "");
}

TEST(CommandAttack, ReferencesAboveAKnownCeilingAreRefused) {
  const CommandLimits limits;
  const Eigen::Vector3d uav(0, 0, 1.5);
  CommandSurroundings room;
  room.ceiling_z = 2.5;
  EXPECT_NE(CheckTrajectory(Line(uav, {0, 0, 2.45}, 1.0, 10), uav, limits, room).find("above the ceiling"),
            std::string::npos);
  EXPECT_EQ(CheckTrajectory(Line(uav, {0, 0, 2.2}, 1.0, 10), uav, limits, room), "");
}

struct MissionFile {
  explicit MissionFile(const std::string& source) : path(::testing::TempDir() + "/" + std::to_string(::getpid()) + "_command_attack_" +
                                                         std::to_string(reinterpret_cast<std::uintptr_t>(this)) + ".lua") {
    std::ofstream(path) << source;
  }
  ~MissionFile() { std::remove(path.c_str()); }
  std::string path;
};

runtime::TickInput At(double x, double y, double z, double t) {
  runtime::TickInput in;
  in.t = t;
  in.pose.position = {x, y, z};
  in.altitude = z;
  return in;
}

// Through the engine loop, as a mission sends them.
TEST(CommandAttack, TheEngineHoversOnATinyDtAndOnAReferenceIntoTheGround) {
  MissionFile m(
      "local n = 0\n"
      "return { tick = function(ctx, cmd)\n"
      "  n = n + 1\n"
      "  if n == 1 then cmd:line({ x = 1, y = 0, z = 2 }, { dt = 1e-300 })\n"
      "  elseif n == 2 then cmd:line({ x = 0, y = 0, z = -0.5 }, { speed = 1 })\n"
      "  else cmd:line({ x = 0, y = 1, z = 2 }, { speed = 0.5 }) end\n"
      "end }");
  runtime::EngineLoopConfig c;
  c.mission = m.path;
  runtime::EngineLoop loop(c);
  std::string error;
  ASSERT_TRUE(loop.Start(At(0, 0, 2, 0), &error)) << error;
  // The ground 2 m below: the altitude filter has a reading.
  for (int k = 0; k < 20; ++k) loop.OnRangefinders(2.0, NAN, 0, 0);
  EXPECT_EQ(loop.Tick(At(0, 0, 2, 0.02)).kind, MissionCommand::Kind::kHover);
  EXPECT_NE(loop.stats().last_refusal.find("dt"), std::string::npos) << loop.stats().last_refusal;
  EXPECT_EQ(loop.Tick(At(0, 0, 2, 0.04)).kind, MissionCommand::Kind::kHover);
  EXPECT_NE(loop.stats().last_refusal.find("below the ground"), std::string::npos) << loop.stats().last_refusal;
  EXPECT_EQ(loop.Tick(At(0, 0, 2, 0.06)).kind, MissionCommand::Kind::kTrajectory);
  EXPECT_EQ(loop.stats().commands_refused, 2);
}

// A black cover 2 m ahead: the sensitivity mode sees it, the stability mode does not (it
// sees only the walls to the sides). The bumper keeps the sensitivity scan after the mode
// switched back, so a line into the cover is still cut.
TEST(CommandAttack, TheBumperRemembersWhatTheSensitivityModeSaw) {
  MissionFile m("return { tick = function(ctx, cmd) cmd:line({ x = 0, y = 3, z = 2 }, { speed = 1 }) end }");
  std::vector<synthetic::PlanarSegment> cover, sides;
  synthetic::AddWall(&cover, {-1, 2}, {1, 2});
  synthetic::AddWall(&cover, {-3, -3}, {-3, 3});
  synthetic::AddWall(&sides, {-3, -3}, {-3, 3});
  Pose pose;
  pose.position = {0, 0, 2};
  const LaserScan sensitive = synthetic::CastPlanarScan(cover, pose, synthetic::PlanarScannerModel::Sensitivity());
  const LaserScan stable = synthetic::CastPlanarScan(sides, pose, synthetic::PlanarScannerModel::Stability());
  auto fly = [&](bool look_in_sensitivity) {
    runtime::EngineLoopConfig c;
    c.mission = m.path;
    runtime::EngineLoop loop(c);
    std::string error;
    EXPECT_TRUE(loop.Start(At(0, 0, 2, 0), &error)) << error;
    if (look_in_sensitivity) loop.OnScan(sensitive, pose, true);
    loop.OnScan(stable, pose, false);
    loop.Tick(At(0, 0, 2, 0.02));
    return loop.stats().trajectories_cut;
  };
  EXPECT_EQ(fly(false), 0);  // the stability mode alone flies into the cover
  EXPECT_EQ(fly(true), 1);
}


// A landing descends to what the lower rangefinder sees. When the altitude filter holds an
// offset (here: the ground dropped 0.4 m below the UAV, an edge absorbed as over a sill,
// or a vertical localisation error of the same size), the filter's ground is 0.4 m above
// the rangefinder's: cmd:land's goal, 0.35 m over the rangefinder's ground, must not be
// refused as "below the ground" (the UAV hovered at home until the time limit), while a
// cmd:line to the same point still is.
TEST(CommandAttack, ALandingIsCheckedAgainstTheGroundTheRangefinderSees) {
  auto first_tick = [](const char* command, std::string* refusal) {
    MissionFile m(std::string("return { tick = function(ctx, cmd) ") + command + " end }");
    runtime::EngineLoopConfig c;
    c.mission = m.path;
    runtime::EngineLoop loop(c);
    std::string error;
    EXPECT_TRUE(loop.Start(At(0, 0, 2, 0), &error)) << error;
    for (int k = 0; k < 20; ++k) loop.OnRangefinders(2.0, NAN, 0, 0);
    double out = 0;
    for (int k = 0; k < 5; ++k) out = loop.OnRangefinders(2.4, NAN, 0, 0);
    EXPECT_LT(out, 2.2) << "the filter was to hold the ground it had (the premise of this test)";
    runtime::TickInput in = At(0, 0, 2, 0.02);
    in.range_down = 2.4;
    const MissionCommand::Kind kind = loop.Tick(in).kind;
    *refusal = loop.stats().last_refusal;
    return kind;
  };
  std::string why;
  EXPECT_EQ(first_tick("cmd:land()", &why), MissionCommand::Kind::kTrajectory) << why;
  // The same descent as a line (to 0.35 m over the rangefinder's ground, z = -0.05) is refused.
  EXPECT_EQ(first_tick("cmd:line({ x = 0, y = 0, z = -0.05 }, { speed = 0.3 })", &why), MissionCommand::Kind::kHover);
  EXPECT_NE(why.find("below the ground"), std::string::npos) << why;
}

// hardening-3: a black cover the stability mode cannot see, in a facade 3 m ahead, the
// a-priori window's size. The stability scans find a dark gap there (Alg. 4 refuses it:
// no return); one sensitivity scan sees the cover across it, and the opening is
// remembered closed. Long after that scan has left the bumper (45 stability scans), a
// line through the cover is refused by the command check, naming why; the UAV hovers.
TEST(CommandAttack, ALineThroughAnOpeningSeenClosedIsRefused) {
  MissionFile m("return { tick = function(ctx, cmd) cmd:line({ x = 0, y = 5, z = 2 }, { speed = 1 }) end }");
  std::vector<synthetic::PlanarSegment> facade;
  synthetic::AddWall(&facade, {-6, 3}, {6, 3}, {{5.0, 7.0, true}});
  Pose pose;
  pose.position = {0, 0, 2};
  pose.yaw = kPi / 2;
  const LaserScan sensitive = synthetic::CastPlanarScan(facade, pose, synthetic::PlanarScannerModel::Sensitivity());
  const LaserScan stable = synthetic::CastPlanarScan(facade, pose, synthetic::PlanarScannerModel::Stability());
  auto fly = [&](bool look_in_sensitivity, std::string* refusal, std::size_t* closed) {
    runtime::EngineLoopConfig c;
    c.mission = m.path;
    c.mode = EstimationMode::kLidarApriori;
    c.apriori = {{2.0, 2.0, 2.0}};
    runtime::EngineLoop loop(c);
    std::string error;
    EXPECT_TRUE(loop.Start(At(0, 0, 2, 0), &error)) << error;
    loop.OnScan(stable, pose, false);
    if (look_in_sensitivity) loop.OnScan(sensitive, pose, true);
    for (int k = 0; k < 45; ++k) loop.OnScan(stable, pose, false);
    runtime::TickInput in = At(0, 0, 2, 0.02);
    in.pose.yaw = pose.yaw;
    const MissionCommand::Kind kind = loop.Tick(in).kind;
    *refusal = loop.stats().last_refusal;
    *closed = loop.pipeline().dark_gaps().closed().size();
    EXPECT_EQ(loop.stats().trajectories_cut, 0);  // nothing in the scans the bumper keeps
    return kind;
  };
  std::string why;
  std::size_t closed = 0;
  EXPECT_EQ(fly(false, &why, &closed), MissionCommand::Kind::kTrajectory) << why;  // flown into the cover
  EXPECT_EQ(closed, 0u);
  EXPECT_EQ(fly(true, &why, &closed), MissionCommand::Kind::kHover);
  EXPECT_EQ(closed, 1u);
  EXPECT_NE(why.find("cross an opening known to be closed"), std::string::npos) << why;
  EXPECT_NE(why.find("a dark gap"), std::string::npos) << why;
}

// ... and a mission sees which of its estimates are known closed (ctx.windows[i].closed).
TEST(CommandAttack, AMissionSeesWhichEstimatesAreKnownClosed) {
  MissionFile m(
      "return { tick = function(ctx, cmd)\n"
      "  cmd:finish(ctx.windows[1].closed == false and ctx.windows[2].closed == true, 'seen')\n"
      "end }");
  lua::MissionHost host(m.path);
  std::vector<WindowEstimate> windows(2);
  windows[0].id = 3;
  windows[1].id = 4;
  const std::vector<ClosedOpening> closed = {{{1, 5}, {-1, 5}, 1.0, 3.0, 4}};
  lua::MissionInput in;
  in.windows = &windows;
  in.closed = &closed;
  std::string error;
  ASSERT_TRUE(host.Load({}, in, &error)) << error;
  const MissionCommand c = host.Tick(in);
  EXPECT_TRUE(c.finished);
  EXPECT_TRUE(c.success) << host.last_error();
}

}  // namespace
}  // namespace uavm
