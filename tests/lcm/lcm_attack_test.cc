// lcm_attack_test.cc — Issue 10, causes 6 and 7: what a hostile LCM peer sends is a counted
// fault, never an abort, an endless tick loop or an engine that never starts; odometry
// silence gives the failsafe hover whatever else keeps arriving.
#include <gtest/gtest.h>
#include <unistd.h>
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sys/wait.h>
#include <thread>

#include "drivers/lcm/lcm_driver.h"
#include "runtime/engine_loop.h"
#include "runtime/engine_runner.h"
#include "tests/lcm/lcm_test_messages.h"
#include "runtime/tick_clock.h"
#include "uavm_lcm/depth_detections_t.hpp"
#include "uavm_lcm/depth_image_t.hpp"
#include "uavm_lcm/laser_scan_t.hpp"
#include "uavm_lcm/odometry_t.hpp"
#include "uavm_lcm/rangefinders_t.hpp"
#include "uavm_lcm/window_estimates_t.hpp"

namespace uavm::lcmio {
namespace {

using testing::Bytes;
using testing::Odom;
using testing::Scan;

// Overwrites the big-endian int32 at `offset` (a count on the wire).
void PatchInt32(std::vector<std::uint8_t>* b, std::size_t offset, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  for (int k = 0; k < 4; ++k) (*b)[offset + k] = static_cast<std::uint8_t>(u >> (24 - 8 * k));
}


runtime::EngineLoopConfig HoverMission() { return testing::HoverMission("lcm_attack_hover.lua"); }

struct Fixture {
  Fixture() : driver(LcmDriverConfig{}, nullptr), loop(HoverMission()), runner(&loop, &driver) {
    std::string error;
    EXPECT_TRUE(runner.Start(&error)) << error;
  }
  void Raw(const char* channel, const std::vector<std::uint8_t>& b) {
    driver.Push(channel, b.data(), static_cast<int>(b.size()));
    runner.Drain();
  }
  template <typename Msg>
  void Send(const char* channel, const Msg& m) {
    Raw(channel, Bytes(m));
  }
  std::int64_t Fault(InputFault f) const { return runner.summary().faults[f]; }
  LcmDriver driver;
  runtime::EngineLoop loop;
  runtime::EngineRunner runner;
};

// The count's offset: the wire size of the message without its array, minus 4.
template <typename Msg>
std::size_t CountOffset(Msg m) {
  return static_cast<std::size_t>(m.getEncodedSize()) - 4;
}

TEST(LcmAttack, AbsurdArrayCountsAreBadSizeNotAborts) {
  Fixture f;
  std::int64_t expected = 0;
  for (std::int32_t count : {-1, std::numeric_limits<std::int32_t>::max(), std::numeric_limits<std::int32_t>::min(),
                             1 << 24}) {
    uavm_lcm::laser_scan_t empty = Scan(1000, 1);
    empty.nranges = 0;
    empty.ranges.clear();
    const std::size_t at = CountOffset(empty);
    auto b = Bytes(Scan(1000, 1));
    PatchInt32(&b, at, count);
    f.Raw(kLaserScan, b);

    uavm_lcm::depth_image_t img{};
    img.width = img.height = 2;
    img.fx = img.fy = 1;
    const std::size_t img_at = CountOffset(img);
    img.depth.assign(4, 1.0f);
    img.ndepth = 4;
    b = Bytes(img);
    PatchInt32(&b, img_at, count);
    f.Raw(kDepthImage, b);

    uavm_lcm::depth_detections_t det{};
    const std::size_t det_at = CountOffset(det);
    det.detections.resize(1);
    det.ndetections = 1;
    b = Bytes(det);
    PatchInt32(&b, det_at, count);
    f.Raw(kDepthDetections, b);
    expected += 3;
  }
  EXPECT_EQ(f.Fault(InputFault::kBadSize), expected);
  EXPECT_EQ(f.driver.accepted(), 0);
}

TEST(LcmAttack, CorrectTypeHashOverGarbageIsCountedNotACrash) {
  Fixture f;
  std::mt19937 rng(10);
  const auto scan_hash = Bytes(Scan(1, 1));
  uavm_lcm::depth_image_t img{};
  const auto img_bytes = Bytes(img);
  uavm_lcm::depth_detections_t det{};
  const auto det_bytes = Bytes(det);
  const auto odo_bytes = Bytes(Odom(1, 1));
  uavm_lcm::rangefinders_t rf{};
  const auto rf_bytes = Bytes(rf);
  const std::vector<std::pair<const char*, const std::vector<std::uint8_t>*>> types = {
      {kLaserScan, &scan_hash}, {kDepthImage, &img_bytes}, {kDepthDetections, &det_bytes},
      {kOdometry, &odo_bytes},  {kRangefinders, &rf_bytes}};
  int sent = 0;
  for (const auto& [channel, good] : types) {
    for (int trial = 0; trial < 300; ++trial) {
      std::vector<std::uint8_t> b(8 + rng() % 400);
      for (auto& x : b) x = static_cast<std::uint8_t>(rng());
      std::memcpy(b.data(), good->data(), 8);  // the right type hash, garbage after it
      f.Raw(channel, b);
      ++sent;
    }
  }
  // Every garbage message was refused (or, rarely, decoded into something checked) and
  // the process is still here to count them.
  EXPECT_GE(f.runner.summary().faults.total() + f.driver.accepted(), sent);
  EXPECT_GT(f.Fault(InputFault::kMalformed) + f.Fault(InputFault::kBadSize), sent / 2);
}

TEST(LcmAttack, RecordedEstimatesWithAbsurdCountsAreRefused) {
  uavm_lcm::window_estimates_t m{};
  const std::size_t at = CountOffset(m);
  m.estimates.resize(2);
  m.nestimates = 2;
  auto b = Bytes(m);
  uavm_lcm::window_estimates_t out{};
  EXPECT_TRUE(DecodeRecordedEstimates(b.data(), static_cast<int>(b.size()), &out));
  EXPECT_EQ(out.nestimates, 2);
  for (std::int32_t count : {-1, std::numeric_limits<std::int32_t>::max(), 3}) {
    PatchInt32(&b, at, count);
    EXPECT_FALSE(DecodeRecordedEstimates(b.data(), static_cast<int>(b.size()), &out)) << count;
  }
  uavm_lcm::window_estimates_t any{};
  EXPECT_FALSE(DecodeAny(&any, b.data(), static_cast<int>(b.size())));
}

// A clean stream of odometry and scans from `t0_us` for `n` ticks.
void CleanStream(Fixture* f, std::int64_t t0_us, int n, std::int32_t* seq) {
  for (int k = 0; k < n; ++k) {
    const std::int64_t t = t0_us + 20000LL * k;
    ++*seq;
    f->Send(kOdometry, Odom(t, *seq));
    f->Send(kLaserScan, Scan(t, *seq));
  }
}

TEST(LcmAttack, AbsurdFirstTimeStampsNeitherLoopNorBlock) {
  const std::int64_t t0 = 1'700'000'000'000'000;  // a wall-clock stamp [us]
  for (std::int64_t first : std::initializer_list<std::int64_t>{std::numeric_limits<std::int64_t>::max(), -(std::int64_t{1} << 62),
                             std::numeric_limits<std::int64_t>::min(), std::int64_t{1}, t0 + std::int64_t{3'600'000'000}}) {
    Fixture f;
    f.Send(kOdometry, Odom(first, 1));
    f.Send(kLaserScan, Scan(first, 1));
    std::int32_t seq = 1;
    CleanStream(&f, t0, 200, &seq);  // 4 s
    // The engine runs on the real stream: about one tick per message pair, not 2^60.
    EXPECT_TRUE(f.runner.summary().started) << first;
    EXPECT_GT(f.runner.summary().ticks, 100) << first;
    EXPECT_LT(f.runner.summary().ticks, 400) << first;
    EXPECT_GT(f.Fault(InputFault::kFuture) + f.Fault(InputFault::kOutOfOrder), 0) << first;
    // The engine's time goes on from where it was: seconds, not years.
    EXPECT_LT(f.runner.summary().data_seconds, 10.0) << first;
  }
}

TEST(LcmAttack, OneAbsurdStampMidStreamIsAFaultNotAJump) {
  Fixture f;
  const std::int64_t t0 = 1'700'000'000'000'000;
  std::int32_t seq = 0;
  CleanStream(&f, t0, 50, &seq);
  const long ticks = f.runner.summary().ticks;
  for (std::int64_t bad : std::initializer_list<std::int64_t>{std::numeric_limits<std::int64_t>::max(), t0 + std::int64_t{1'000'000'000'000}, -(std::int64_t{1} << 62),
                           std::int64_t{1}}) {
    uavm_lcm::rangefinders_t r{};
    r.utime = bad;
    r.seq = ++seq;
    r.lower = 1.5;
    r.upper = NAN;
    f.Send(kRangefinders, r);
  }
  EXPECT_EQ(f.runner.summary().ticks, ticks);
  EXPECT_EQ(f.Fault(InputFault::kFuture) + f.Fault(InputFault::kOutOfOrder), 4);
  CleanStream(&f, t0 + 1'000'000, 50, &seq);
  EXPECT_EQ(f.Fault(InputFault::kStaleOdometry), 0);
  EXPECT_EQ(f.driver.rebases(), 0);
}

TEST(LcmAttack, ALongGapInALogDoesNotReplayEveryTick) {
  Fixture f;
  const std::int64_t t0 = 1'700'000'000'000'000;
  std::int32_t seq = 0;
  CleanStream(&f, t0, 50, &seq);
  // The sender comes back a day later (a log with a gap, a restarted sender).
  CleanStream(&f, t0 + 86'400'000'000LL, 100, &seq);
  EXPECT_LT(f.runner.summary().ticks, 400);
  EXPECT_GT(f.runner.summary().ticks, 100);
  EXPECT_EQ(f.driver.rebases(), 1);
}

// Live on memq://: odometry stops while rangefinder readings (accepted, but not moving the
// clock), duplicates and junk keep coming. The runner must still see the silence.
TEST(LcmAttack, OdometrySilenceGivesTheFailsafeWhateverElseArrives) {
  lcm::LCM in("memq://");
  ASSERT_TRUE(in.good());
  LcmDriverConfig config;
  LcmDriver driver(config, nullptr);
  runtime::EngineLoop loop(HoverMission());
  runtime::EngineRunner runner(&loop, &driver);
  std::string error;
  ASSERT_TRUE(runner.Start(&error)) << error;
  driver.Listen(&in);
  const std::int64_t t0 = 1'700'000'000'000'000;
  for (int k = 0; k < 20; ++k) {
    auto o = Odom(t0 + 20000LL * k, k + 1);
    in.publish(kOdometry, &o);
    runner.Step();
    runner.Step();
  }
  ASSERT_TRUE(runner.summary().started);
  EXPECT_EQ(runner.summary().faults[InputFault::kStaleOdometry], 0);
  const auto last_odometry = std::chrono::steady_clock::now();
  const auto junk = std::vector<std::uint8_t>(32, 0x5A);
  auto duplicate = Odom(t0 + 20000LL * 19, 20);
  std::int64_t range_us = t0 + 20000LL * 10;
  bool failsafe = false;
  double failsafe_after_s = 0;
  for (int round = 0; round < 200 && !failsafe; ++round) {
    // A burst of other traffic before every step: more than one slice can handle.
    for (int k = 0; k < 200; ++k) {
      in.publish(kOdometry, junk.data(), static_cast<int>(junk.size()));
      in.publish(kOdometry, &duplicate);
      uavm_lcm::rangefinders_t r{};
      r.utime = ++range_us;  // in order, behind the clock: accepted, the clock stays
      r.seq = static_cast<std::int32_t>(round * 200 + k + 1);
      r.lower = 1.5;
      r.upper = NAN;
      in.publish(kRangefinders, &r);
    }
    const auto before = std::chrono::steady_clock::now();
    runner.Step();
    // One step returns within its slice (generous bound: a loaded machine), whatever
    // arrives. Not a timing figure: the old driver never returned while traffic came.
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - before).count(), 5.0);
    failsafe = runner.summary().faults[InputFault::kStaleOdometry] > 0;
    failsafe_after_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_odometry).count();
  }
  EXPECT_TRUE(failsafe);
  ::testing::Test::RecordProperty("failsafe_after_ms", static_cast<int>(1000 * failsafe_after_s));
  EXPECT_GT(runner.summary().failsafe_ticks, 0);
  EXPECT_GT(runner.summary().faults[InputFault::kDuplicate], 0);
  EXPECT_GT(runner.summary().faults[InputFault::kMalformed], 0);
}

// `uavm replay` over a log with every attack above in it: it ends by itself (ctest's
// timeout is the hang check), with an exit code, not a signal.
TEST(LcmAttack, ReplayOfAHostileLogEndsCleanly) {
  // tests/lcm/live_attack_check.sh plays this file (it gives the test a TMPDIR of its own).
  const std::string path = ::testing::TempDir() + "/hostile.lcmlog";
  {
    lcm::LogFile log(path, "w");
    ASSERT_TRUE(log.good());
    std::int64_t event = 0;
    const std::int64_t t0 = 1'700'000'000'000'000;
    auto write = [&](const char* channel, const std::vector<std::uint8_t>& b, std::int64_t t) {
      lcm::LogEvent e{};
      e.eventnum = event++;
      e.timestamp = t;
      e.channel = channel;
      e.datalen = static_cast<std::int32_t>(b.size());
      e.data = const_cast<std::uint8_t*>(b.data());
      log.writeEvent(&e);
    };
    write(kOdometry, Bytes(Odom(std::numeric_limits<std::int64_t>::max(), 1)), t0);
    write(kOdometry, Bytes(Odom(1, 1)), t0);
    uavm_lcm::laser_scan_t empty = Scan(t0, 1);
    empty.nranges = 0;
    empty.ranges.clear();
    const std::size_t at = CountOffset(empty);
    std::mt19937 rng(7);
    for (int k = 0; k < 300; ++k) {
      const std::int64_t t = t0 + 20000LL * k;
      write(kOdometry, Bytes(Odom(t, k + 2)), t);
      auto scan = Bytes(Scan(t, k + 1));
      if (k % 3 == 0) PatchInt32(&scan, at, k % 2 ? -1 : std::numeric_limits<std::int32_t>::max());
      write(kLaserScan, scan, t);
      std::vector<std::uint8_t> junk(64 + rng() % 64);
      for (auto& x : junk) x = static_cast<std::uint8_t>(rng());
      std::memcpy(junk.data(), scan.data(), 8);
      write(kDepthImage, junk, t);
      write(kWindowEstimates, junk, t);
      if (k == 150) write(kRangefinders, Bytes(uavm_lcm::rangefinders_t{-(std::int64_t{1} << 62), 1, 1.0, 1.0}), t);
    }
  }
  const std::string out = ::testing::TempDir() + "/hostile_replay.out";
  const std::string command = std::string(UAVM_BINARY) + " replay " + path + " --quiet > " + out + " 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal: " << status;
  // 1: the log ended before the (interactive) mission finished; not 2 (bad input), not 134.
  EXPECT_EQ(WEXITSTATUS(status), 1);
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"success\": false"), std::string::npos) << text;
}

// The pacing clock of `uavm sim --speed` and live runs: a speed or period that is no
// number gives a finite schedule, never a division by zero or an int overflow.
TEST(LcmAttack, TickClockWithAbsurdSpeedsKeepsAFiniteSchedule) {
  for (double speed : {0.0, -1.0, std::nan(""), HUGE_VAL, 1e300, 1e-300}) {
    double now = 100.0;
    runtime::TickClock clock(0.02, speed, [&] { return now; }, [&](double t) { now = t; });
    for (int k = 0; k < 5; ++k) {
      now += 1e6;  // a late tick: a million seconds of missed deadlines
      clock.WaitNext();
    }
    EXPECT_TRUE(std::isfinite(clock.next_deadline())) << speed;
    EXPECT_GE(clock.missed(), 0) << speed;
  }
  EXPECT_DOUBLE_EQ(runtime::TickClock::Step(0.02, 10.0), 0.002);
  EXPECT_DOUBLE_EQ(runtime::TickClock::Step(std::nan(""), 1.0), 0.02);
}

}  // namespace
}  // namespace uavm::lcmio
