// seeds.cc — writes the small seed corpora of the LCM fuzz targets (tests/fuzz/corpus/):
//   uavm_fuzz_seeds DIR   (DIR/lcm_decode, DIR/lcm_driver must exist)
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "uavm_lcm/depth_detections_t.hpp"
#include "uavm_lcm/depth_image_t.hpp"
#include "uavm_lcm/laser_scan_t.hpp"
#include "uavm_lcm/odometry_t.hpp"
#include "uavm_lcm/rangefinders_t.hpp"
#include "uavm_lcm/window_estimates_t.hpp"

namespace {

template <typename Msg>
std::vector<std::uint8_t> Encode(const Msg& m) {
  std::vector<std::uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

void Write(const std::string& path, std::uint8_t selector, const std::vector<std::uint8_t>& b) {
  std::ofstream out(path, std::ios::binary);
  out.put(static_cast<char>(selector));
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

void Put64(std::vector<std::uint8_t>* b, std::int64_t v) {
  for (int k = 0; k < 8; ++k) b->push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(v) >> (56 - 8 * k)));
}
void Put32(std::vector<std::uint8_t>* b, std::int32_t v) {
  for (int k = 0; k < 4; ++k) b->push_back(static_cast<std::uint8_t>(static_cast<std::uint32_t>(v) >> (24 - 8 * k)));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const std::string dir = argv[1];
  uavm_lcm::laser_scan_t s{};
  s.utime = 1000;
  s.angle_min = -3.14159;
  s.angle_increment = 0.0174533;
  s.range_min = 0.1;
  s.range_max = 20;
  s.ranges.assign(8, 3.0f);
  s.nranges = 8;
  Write(dir + "/lcm_decode/scan", 0, Encode(s));
  uavm_lcm::odometry_t o{};
  o.utime = 1000;
  o.pose.position[2] = 1.5;
  Write(dir + "/lcm_decode/odometry", 1, Encode(o));
  uavm_lcm::rangefinders_t r{};
  r.utime = 1000;
  r.lower = 1.5;
  r.upper = 2.0;
  Write(dir + "/lcm_decode/rangefinders", 2, Encode(r));
  uavm_lcm::depth_image_t d{};
  d.width = d.height = 2;
  d.fx = d.fy = 2;
  d.depth.assign(4, 1.0f);
  d.ndepth = 4;
  Write(dir + "/lcm_decode/depth_image", 3, Encode(d));
  uavm_lcm::depth_detections_t det{};
  det.detections.resize(1);
  det.detections[0].normal[1] = 1;
  det.ndetections = 1;
  Write(dir + "/lcm_decode/depth_detections", 4, Encode(det));
  uavm_lcm::window_estimates_t e{};
  e.estimates.resize(1);
  e.nestimates = 1;
  Write(dir + "/lcm_decode/window_estimates", 5, Encode(e));
  // A plausible stream, then the absurd stamps of issue 10 (INT64_MAX, -2^62, 1).
  std::vector<std::uint8_t> stream;
  for (int k = 0; k < 30; ++k) {
    stream.push_back(4);
    stream.push_back(1);
    if (k % 3 == 0) {
      stream.push_back(2);
      Put64(&stream, 1'700'000'000'000'000 + 20000LL * k);
      Put32(&stream, k);
      stream.push_back(90);
    }
  }
  for (std::int64_t bad : {INT64_MAX, -(std::int64_t{1} << 62), std::int64_t{1}}) {
    stream.push_back(1);
    Put64(&stream, bad);
    Put32(&stream, 99);
    stream.push_back(3);
    Put64(&stream, bad);
    Put32(&stream, 7);
  }
  std::ofstream(dir + "/lcm_driver/stream", std::ios::binary)
      .write(reinterpret_cast<const char*>(stream.data()), static_cast<std::streamsize>(stream.size()));
  return 0;
}
