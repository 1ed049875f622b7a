// lcm_test_messages.h — What the LCM driver tests send: messages on the wire, a clean
// odometry and scan, and a mission that only hovers (named per process: ctest runs the
// tests of one binary in parallel processes).
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "runtime/engine_loop.h"
#include "uavm_lcm/laser_scan_t.hpp"
#include "uavm_lcm/odometry_t.hpp"

namespace uavm::lcmio::testing {

template <typename Msg>
std::vector<std::uint8_t> Bytes(const Msg& m) {
  std::vector<std::uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

inline uavm_lcm::odometry_t Odom(std::int64_t utime, std::int32_t seq) {
  uavm_lcm::odometry_t o{};
  o.utime = utime;
  o.seq = seq;
  o.pose.position[2] = 1.5;
  return o;
}

// A full circle of 360 beams, every one a return at 3 m.
inline uavm_lcm::laser_scan_t Scan(std::int64_t utime, std::int32_t seq) {
  uavm_lcm::laser_scan_t s{};
  s.utime = utime;
  s.seq = seq;
  s.angle_min = -M_PI;
  s.angle_increment = 2 * M_PI / 360;
  s.range_min = 0.1;
  s.range_max = 20;
  s.ranges.assign(360, 3.0f);
  s.nranges = 360;
  return s;
}

inline runtime::EngineLoopConfig HoverMission(const std::string& name) {
  const std::string path = ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path) << "local M = {}\nfunction M.tick(ctx, cmd) cmd:hover() end\nreturn M\n";
  runtime::EngineLoopConfig c;
  c.mission = path;
  return c;
}

}  // namespace uavm::lcmio::testing
