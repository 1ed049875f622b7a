// lcm_driver_test.cc — The engine on the LCM driver, in process (memq://): bad input
// detected and counted, stale odometry makes it hover, and a clean stream flies a mission.
#include "drivers/lcm/lcm_driver.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <lcm/lcm-cpp.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <thread>

#include "runtime/engine_loop.h"
#include "runtime/engine_runner.h"
#include "tests/lcm/lcm_test_messages.h"

#include "uavm_lcm/depth_image_t.hpp"
#include "uavm_lcm/laser_scan_t.hpp"
#include "uavm_lcm/mission_status_t.hpp"
#include "uavm_lcm/odometry_t.hpp"
#include "uavm_lcm/rangefinders_t.hpp"
#include "uavm_lcm/trajectory_reference_t.hpp"

namespace uavm::lcmio {
namespace {

using testing::Bytes;
using testing::Odom;
using testing::Scan;


runtime::EngineLoopConfig HoverMission() { return testing::HoverMission("lcm_hover.lua"); }

// The LCM driver ticked by the runtime, messages pushed as a log replay pushes them.
struct Fixture {
  explicit Fixture(lcm::LCM* out = nullptr) : driver(LcmDriverConfig{}, out), loop(HoverMission()), runner(&loop, &driver) {
    std::string error;
    EXPECT_TRUE(runner.Start(&error)) << error;
  }
  void OnMessage(const char* channel, const void* data, int size) {
    driver.Push(channel, data, size);
    runner.Drain();
  }
  template <typename Msg>
  void Send(const char* channel, const Msg& m) {
    const auto b = Bytes(m);
    OnMessage(channel, b.data(), static_cast<int>(b.size()));
  }
  std::int64_t Fault(InputFault f) const { return runner.summary().faults[f]; }
  LcmDriver driver;
  runtime::EngineLoop loop;
  runtime::EngineRunner runner;
};

TEST(LcmInputs, MalformedAndMisSizedMessagesAreCountedNotCrashes) {
  Fixture f;
  auto bytes = Bytes(Scan(1000, 1));
  f.OnMessage(kLaserScan, bytes.data(), static_cast<int>(bytes.size()) / 2);  // truncated
  f.OnMessage(kLaserScan, nullptr, 0);
  const std::vector<std::uint8_t> junk(64, 0xAB);
  f.OnMessage(kOdometry, junk.data(), static_cast<int>(junk.size()));  // wrong type hash
  EXPECT_EQ(f.Fault(InputFault::kMalformed), 3);
  // A count that disagrees with the array: encode, then patch the count on the wire.
  uavm_lcm::depth_image_t img{};
  img.utime = 1000;
  img.width = 4;
  img.height = 4;
  img.fx = img.fy = 2;
  img.depth.assign(16, 1.0f);
  img.ndepth = 16;
  f.Send(kDepthImage, img);  // no odometry yet: accepted but not used
  img.width = 5;             // 5 x 4 != 16 values
  img.utime = 2000;
  img.seq = 1;
  f.Send(kDepthImage, img);
  EXPECT_EQ(f.Fault(InputFault::kBadSize), 1);
  auto scan = Scan(3000, 2);
  scan.angle_increment = std::numeric_limits<double>::quiet_NaN();
  f.Send(kLaserScan, scan);
  auto odom = Odom(3000, 1);
  odom.pose.yaw = std::numeric_limits<double>::infinity();
  f.Send(kOdometry, odom);
  EXPECT_EQ(f.Fault(InputFault::kNotFinite), 2);
  // Only the first image passed the checks, and without a pose yet it could not be used.
  EXPECT_EQ(f.runner.summary().faults.total(), 6);
  EXPECT_EQ(f.runner.summary().inputs, 0);
  EXPECT_EQ(f.driver.accepted(), 1);
}

TEST(LcmInputs, TimeStampsAndSequenceNumbers) {
  Fixture f;
  f.Send(kOdometry, Odom(1000000, 1));
  f.Send(kOdometry, Odom(1020000, 2));
  f.Send(kOdometry, Odom(1020000, 2));   // the same again
  EXPECT_EQ(f.Fault(InputFault::kDuplicate), 1);
  f.Send(kOdometry, Odom(1010000, 3));   // earlier than the last
  EXPECT_EQ(f.Fault(InputFault::kOutOfOrder), 1);
  f.Send(kOdometry, Odom(9000000, 4));   // 8 s ahead of the data clock
  EXPECT_EQ(f.Fault(InputFault::kFuture), 1);
  f.Send(kOdometry, Odom(1040000, 7));   // 5 and 6 lost
  EXPECT_EQ(f.Fault(InputFault::kDropped), 2);
  EXPECT_EQ(f.driver.accepted(), 3);
  EXPECT_GE(f.runner.summary().ticks, 2);
}

TEST(LcmInputs, SilentSensorAndStaleOdometry) {
  lcm::LCM out("memq://");
  ASSERT_TRUE(out.good());
  struct Refs {
    int hovers = 0, total = 0;
    void On(const lcm::ReceiveBuffer* rbuf, const std::string&) {
      uavm_lcm::trajectory_reference_t m{};
      if (m.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0) return;
      ++total;
      hovers += m.npoints == 1;
    }
  } refs;
  out.subscribe(kTrajectory, &Refs::On, &refs);
  struct Status {
    std::map<std::string, int> faults;
    bool failsafe = false;
    void On(const lcm::ReceiveBuffer* rbuf, const std::string&) {
      uavm_lcm::mission_status_t m{};
      if (m.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0) return;
      for (int k = 0; k < m.nfaults; ++k) faults[m.fault_names[k]] = m.fault_counts[k];
      failsafe = failsafe || m.failsafe_hover;
    }
  } status;
  out.subscribe(kMissionStatus, &Status::On, &status);
  Fixture f(&out);
  std::int32_t seq = 0;
  for (int k = 0; k < 110; ++k) {  // 2.2 s: odometry every tick, scans in the first second
    const std::int64_t t = 1000000 + 20000LL * k;
    f.Send(kOdometry, Odom(t, ++seq));
    if (k < 50) f.Send(kLaserScan, Scan(t, k + 1));
  }
  EXPECT_EQ(f.Fault(InputFault::kSilentSensor), 1);  // once, not every tick
  EXPECT_EQ(f.Fault(InputFault::kStaleOdometry), 0);
  EXPECT_TRUE(f.runner.summary().started);
  // Scans go on, odometry stops: after 0.2 s of data time the engine holds position.
  for (int k = 110; k < 140; ++k) f.Send(kLaserScan, Scan(1000000 + 20000LL * k, k + 1));
  EXPECT_EQ(f.Fault(InputFault::kStaleOdometry), 1);
  EXPECT_GT(f.runner.summary().failsafe_ticks, 10);
  while (out.handleTimeout(0) > 0) {
  }
  EXPECT_GT(refs.hovers, 10);
  // The ground station hears of it in the mission status.
  EXPECT_TRUE(status.failsafe);
  EXPECT_EQ(status.faults["stale_odometry"], 1);
  EXPECT_EQ(status.faults["silent_sensor"], 1);
  // Nothing at all on the wire: the wall-clock watchdog holds position too.
  Fixture quiet(&out);
  quiet.Send(kOdometry, Odom(1000000, 1));
  quiet.Send(kOdometry, Odom(1020000, 2));
  lcm::LCM silent("memq://");
  quiet.driver.Listen(&silent);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(quiet.runner.Step().kind, DriverStep::kIdle);
  EXPECT_EQ(quiet.Fault(InputFault::kStaleOdometry), 1);
  EXPECT_EQ(quiet.runner.summary().failsafe_ticks, 1);
}

}  // namespace
}  // namespace uavm::lcmio
