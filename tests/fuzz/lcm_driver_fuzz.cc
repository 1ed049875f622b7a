// lcm_driver_fuzz.cc — libFuzzer: a stream of LCM messages into the LCM driver, as a log
// replay pushes them. Records (tests/fuzz/corpus/lcm_driver):
//   0 channel len bytes...        raw bytes on one of the five input channels
//   1 utime[8] seq[4]              an odometry message with that time stamp
//   2 utime[8] seq[4] n            a scan of n beams
//   3 utime[8] seq[4]              rangefinder readings
//   4 dt                           odometry 20 ms * dt after the last one (a plausible stream)
// Invariants: the data clock's ticks never go back, at most ~1 s of ticks follow one
// message (no endless tick loop whatever the stamps), and everything handed over is finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/lcm/lcm_driver.h"
#include "uavm_lcm/laser_scan_t.hpp"
#include "uavm_lcm/odometry_t.hpp"
#include "uavm_lcm/rangefinders_t.hpp"

namespace {

void Check(bool ok) {
  if (!ok) __builtin_trap();
}

struct Sink : uavm::SensorSink {
  void OnOdometry(const uavm::Odometry& o) override {
    Check(std::isfinite(o.t) && o.pose.position.allFinite() && o.velocity.allFinite());
  }
  void OnScan(double t, const uavm::LaserScan& scan, const uavm::Pose& pose, bool) override {
    Check(std::isfinite(t) && !scan.ranges.empty() && pose.position.allFinite());
  }
  void OnDepthFrame(double t, const uavm::DepthImage&, const uavm::CameraIntrinsics&, const uavm::CameraPose&) override {
    Check(std::isfinite(t));
  }
  void OnDepthDetections(double t, const std::vector<uavm::DepthWindowDetection>&) override { Check(std::isfinite(t)); }
  void OnRangefinders(double t, double lower, double upper, double, double) override {
    Check(std::isfinite(t) && !std::isinf(lower) && !std::isinf(upper));
  }
  void OnLidarMode(bool) override {}
  void CountFault(uavm::InputFault, std::int64_t n) override { Check(n > 0); }
};

struct Bytes {
  const std::uint8_t* p;
  std::size_t n;
  bool Take(std::size_t k) const { return n >= k; }
  std::uint8_t U8() { return n ? (--n, *p++) : 0; }
  std::int64_t I64() {
    std::uint64_t v = 0;
    for (int k = 0; k < 8; ++k) v = (v << 8) | U8();
    return static_cast<std::int64_t>(v);
  }
  std::int32_t I32() {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v = (v << 8) | U8();
    return static_cast<std::int32_t>(v);
  }
};

template <typename Msg>
std::vector<std::uint8_t> Encode(const Msg& m) {
  std::vector<std::uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

const char* const kChannels[] = {uavm::lcmio::kOdometry, uavm::lcmio::kLaserScan, uavm::lcmio::kRangefinders,
                                 uavm::lcmio::kDepthImage, uavm::lcmio::kDepthDetections};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace uavm::lcmio;
  LcmDriver driver(LcmDriverConfig{}, nullptr);
  Sink sink;
  Bytes in{data, size};
  std::int64_t last_odom = 1'700'000'000'000'000;
  std::int32_t odom_seq = 0;
  double last_tick = -INFINITY;
  int messages = 0;
  auto drain = [&] {
    std::int64_t ticks = 0;
    for (;;) {
      const uavm::DriverStep step = driver.Advance(&sink);
      if (step.kind != uavm::DriverStep::kTick) break;
      Check(std::isfinite(step.t) && step.t >= last_tick);
      last_tick = step.t;
      Check(++ticks <= 60);  // max_backlog_s (1 s) of ticks and a few more, per message
    }
  };
  while (in.n > 0 && messages < 2000) {
    const int kind = in.U8() % 5;
    ++messages;
    if (kind == 0) {
      const char* channel = kChannels[in.U8() % 5];
      std::size_t len = in.U8();
      if (len > in.n) len = in.n;
      driver.Push(channel, in.p, static_cast<int>(len));
      in.p += len;
      in.n -= len;
    } else if (kind == 1 || kind == 4) {
      uavm_lcm::odometry_t o{};
      if (kind == 1) {
        o.utime = in.I64();
        o.seq = in.I32();
      } else {
        last_odom += 20000LL * in.U8();
        o.utime = last_odom;
        o.seq = ++odom_seq;
      }
      o.pose.position[2] = 1.5;
      driver.Push(kOdometry, Encode(o).data(), o.getEncodedSize());
    } else if (kind == 2) {
      uavm_lcm::laser_scan_t s{};
      s.utime = in.I64();
      s.seq = in.I32();
      s.angle_min = -M_PI;
      s.range_min = 0.1;
      s.range_max = 20;
      s.nranges = 1 + in.U8();
      s.angle_increment = 2 * M_PI / s.nranges;
      s.ranges.assign(static_cast<std::size_t>(s.nranges), 3.0f);
      driver.Push(kLaserScan, Encode(s).data(), s.getEncodedSize());
    } else {
      uavm_lcm::rangefinders_t r{};
      r.utime = in.I64();
      r.seq = in.I32();
      r.lower = 1.5;
      r.upper = NAN;
      driver.Push(kRangefinders, Encode(r).data(), r.getEncodedSize());
    }
    drain();
  }
  return 0;
}
