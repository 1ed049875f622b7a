// engine_runner_test.cc — The runtime's 50 Hz loop over a scripted driver: the mission
// starts when the UAV state is known, rangefinders come back as the altitude, stale
// odometry and silent sensors are caught whatever the driver, the status comes when due.
#include "runtime/engine_runner.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <functional>

namespace uavm::runtime {
namespace {

std::string WriteMission(const std::string& name, const std::string& body) {
  const std::string path = ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path) << body;
  return path;
}

// Flies 1 m east of wherever it is, every tick, and logs its first tick.
std::string EastMission() {
  return WriteMission("runner_east.lua",
                      "local M = {}\n"
                      "function M.state() return 'east' end\n"
                      "function M.tick(ctx, cmd)\n"
                      "  if not M.logged then cmd:log('first tick'); M.logged = true end\n"
                      "  cmd:line({ x = ctx.pose.x + 1, y = ctx.pose.y, z = ctx.pose.z }, { speed = 0.5 })\n"
                      "end\nreturn M\n");
}

// A driver whose data is whatever the test says, tick after tick at 50 Hz.
class ScriptedDriver : public Driver {
 public:
  std::function<void(double t, SensorSink*)> inputs;  // called each Advance after the clock moved
  bool odometry = true;                               // send odometry each tick
  bool start_odometry = true;                         // and at Start
  double t = 0.0;
  std::vector<EngineOutput> sent;
  std::vector<MissionCommand> commands;
  std::vector<std::vector<EngineOutput::LogLine>> logs;
  std::vector<double> altitudes;

  void Start(SensorSink* sink) override {
    if (start_odometry) sink->OnOdometry(Pose0(0.0));
  }
  DriverStep Advance(SensorSink* sink) override {
    t += 0.02;
    if (inputs) inputs(t, sink);
    if (odometry) sink->OnOdometry(Pose0(t));
    DriverStep s;
    s.kind = DriverStep::kTick;
    s.t = t;
    return s;
  }
  void Send(const EngineOutput& out) override {
    sent.push_back(out);
    commands.push_back(*out.command);
    logs.push_back(*out.log);
  }
  void OnAltitude(double, double altitude) override { altitudes.push_back(altitude); }

  static Odometry Pose0(double t) {
    Odometry o;
    o.t = t;
    o.pose.position = {0.0, 0.0, 1.5};
    return o;
  }
};

struct Rig {
  explicit Rig(const std::string& mission, EngineRunnerConfig rc = {}) : loop(Config(mission)), runner(&loop, &driver, rc) {}
  static EngineLoopConfig Config(const std::string& mission) {
    EngineLoopConfig c;
    c.mission = mission;
    return c;
  }
  void Run(int ticks) {
    for (int i = 0; i < ticks; ++i) runner.Step();
  }
  ScriptedDriver driver;
  EngineLoop loop;
  EngineRunner runner;
};

TEST(EngineRunner, StartsTheMissionWhenThePoseIsKnownAndFliesIt) {
  Rig rig(EastMission());
  std::string error;
  ASSERT_TRUE(rig.runner.Start(&error)) << error;
  EXPECT_TRUE(rig.runner.summary().started);
  rig.Run(5);
  ASSERT_EQ(rig.driver.commands.size(), 5u);
  for (const MissionCommand& c : rig.driver.commands) EXPECT_EQ(c.kind, MissionCommand::Kind::kTrajectory);
  EXPECT_FALSE(rig.driver.sent.back().failsafe);
  // The mission's log line goes out once, with the tick it was written in.
  ASSERT_EQ(rig.driver.logs[0].size(), 1u);
  EXPECT_NE(rig.driver.logs[0][0].text.find("first tick"), std::string::npos);
  EXPECT_TRUE(rig.driver.logs[1].empty());
}

TEST(EngineRunner, WithoutAPoseAtStartTheMissionLoadsAtTheFirstTick) {
  Rig rig(EastMission());
  rig.driver.start_odometry = false;
  std::string error;
  ASSERT_TRUE(rig.runner.Start(&error)) << error;
  EXPECT_FALSE(rig.runner.summary().started);
  rig.Run(1);
  EXPECT_TRUE(rig.runner.summary().started);
  EXPECT_EQ(rig.driver.commands.size(), 1u);
}

TEST(EngineRunner, AMissionThatCannotStartSaysWhereAndIsNeverTicked) {
  Rig rig(WriteMission("runner_broken.lua", "local M = {}\nfunction M.tick(ctx, cmd)\n  cmd:hover(\nend\nreturn M\n"));
  std::string error;
  EXPECT_FALSE(rig.runner.Start(&error));
  EXPECT_NE(error.find("runner_broken.lua:"), std::string::npos) << error;
  rig.Run(3);
  EXPECT_TRUE(rig.driver.sent.empty());
  EXPECT_FALSE(rig.runner.summary().start_error.empty());
}

TEST(EngineRunner, RangefinderReadingsComeBackAsTheFilteredAltitude) {
  Rig rig(EastMission());
  rig.driver.inputs = [](double, SensorSink* sink) { sink->OnRangefinders(0, 1.5, std::nan(""), 0.0, 0.0); };
  std::string error;
  ASSERT_TRUE(rig.runner.Start(&error)) << error;
  rig.Run(20);
  ASSERT_EQ(rig.driver.altitudes.size(), 20u);  // at the rangefinders' rate, not the status'
  EXPECT_NEAR(rig.driver.altitudes.back(), 1.5, 1e-9);
  EXPECT_NEAR(rig.driver.sent.back().altitude, 1.5, 1e-9);
  EXPECT_NEAR(rig.loop.last_uav().altitude, 1.5, 1e-9);
}

TEST(EngineRunner, StaleOdometryHoldsWithoutAskingTheMissionThenResumes) {
  Rig rig(EastMission());
  std::string error;
  ASSERT_TRUE(rig.runner.Start(&error)) << error;
  rig.Run(10);
  rig.driver.odometry = false;  // the localisation stops
  rig.Run(30);                  // 0.6 s
  const auto& c = rig.driver.commands;
  // 0.2 s of grace (ten ticks flown on the last pose), then a failsafe hover every tick.
  int failsafe = 0;
  for (std::size_t i = 10; i < c.size(); ++i) {
    if (rig.driver.sent[i].failsafe) {
      ++failsafe;
      EXPECT_EQ(c[i].kind, MissionCommand::Kind::kHover);
      EXPECT_FALSE(c[i].lidar_indoor.has_value());
    }
  }
  EXPECT_EQ(failsafe, 20);
  EXPECT_EQ(rig.runner.summary().faults[InputFault::kStaleOdometry], 1);  // once per outage
  ASSERT_NE(rig.driver.sent.back().status, nullptr);                       // the ground station hears of it
  EXPECT_TRUE(rig.driver.sent.back().status->failsafe_hover);
  rig.driver.odometry = true;
  rig.Run(3);
  EXPECT_FALSE(rig.driver.sent.back().failsafe);
  EXPECT_EQ(rig.driver.commands.back().kind, MissionCommand::Kind::kTrajectory);
}

TEST(EngineRunner, ASilentLidarIsReportedOncePerSilence) {
  Rig rig(EastMission());
  LaserScan scan;
  scan.angle_min = -M_PI;
  scan.angle_increment = 2 * M_PI / 360;
  scan.ranges.assign(360, 4.0);
  bool scanning = true;
  rig.driver.inputs = [&](double t, SensorSink* sink) {
    if (scanning) sink->OnScan(t, scan, Pose{}, false);
  };
  std::string error;
  ASSERT_TRUE(rig.runner.Start(&error)) << error;
  rig.Run(10);
  scanning = false;
  rig.Run(100);  // 2 s
  EXPECT_EQ(rig.runner.summary().faults[InputFault::kSilentSensor], 1);
  int warnings = 0;
  for (const auto& lines : rig.driver.logs)
    for (const auto& l : lines) warnings += l.level == 1 && l.text.find("no LiDAR scan") != std::string::npos;
  EXPECT_EQ(warnings, 1);
  scanning = true;
  rig.Run(1);
  scanning = false;
  rig.Run(100);
  EXPECT_EQ(rig.runner.summary().faults[InputFault::kSilentSensor], 2);
}

TEST(EngineRunner, TheStatusComesAtItsRateWithTheMissionState) {
  EngineRunnerConfig rc;
  rc.status_every_ticks = 10;
  Rig rig(EastMission(), rc);
  std::string error;
  ASSERT_TRUE(rig.runner.Start(&error)) << error;
  rig.Run(30);
  int with_status = 0;
  for (const EngineOutput& o : rig.driver.sent) with_status += o.status != nullptr;
  EXPECT_EQ(with_status, 3);
  EXPECT_EQ(rig.runner.status().state, "east");
  EXPECT_TRUE(rig.runner.status().started);
}

}  // namespace
}  // namespace uavm::runtime
