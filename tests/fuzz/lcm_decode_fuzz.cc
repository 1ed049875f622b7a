// lcm_decode_fuzz.cc — libFuzzer: any bytes into every LCM input decoder. The first byte
// picks the decoder and whether the message's own type hash is written over the first
// eight bytes of the rest (so the fuzzer gets past the hash at once). Decoders return a
// checked value or nothing; what they return is finite where the engine needs numbers.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "drivers/lcm/lcm_inputs.h"
#include "uavm_lcm/depth_detections_t.hpp"
#include "uavm_lcm/depth_image_t.hpp"
#include "uavm_lcm/laser_scan_t.hpp"
#include "uavm_lcm/odometry_t.hpp"
#include "uavm_lcm/rangefinders_t.hpp"
#include "uavm_lcm/window_estimates_t.hpp"

namespace {

void PutHash(std::int64_t hash, std::vector<std::uint8_t>* b) {
  if (b->size() < 8) return;
  const auto u = static_cast<std::uint64_t>(hash);
  for (int k = 0; k < 8; ++k) (*b)[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(u >> (56 - 8 * k));
}

void Check(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace uavm;
  using namespace uavm::lcmio;
  if (size < 1) return 0;
  const int which = data[0] % 6;
  const bool hash = (data[0] & 0x80) != 0;
  std::vector<std::uint8_t> b(data + 1, data + size);
  const int n = static_cast<int>(b.size());
  const InputLimits limits;
  FaultCounts f;
  std::int32_t seq = 0;
  switch (which) {
    case 0: {
      if (hash) PutHash(uavm_lcm::laser_scan_t::getHash(), &b);
      if (auto s = DecodeScan(b.data(), n, limits, &f, &seq)) {
        Check(!s->scan.ranges.empty() && static_cast<int>(s->scan.ranges.size()) <= limits.max_beams);
        Check(std::isfinite(s->scan.angle_min) && std::isfinite(s->scan.angle_increment));
      }
      break;
    }
    case 1: {
      if (hash) PutHash(uavm_lcm::odometry_t::getHash(), &b);
      if (auto o = DecodeOdometry(b.data(), n, &f, &seq)) Check(o->pose.position.allFinite() && o->velocity.allFinite());
      break;
    }
    case 2: {
      if (hash) PutHash(uavm_lcm::rangefinders_t::getHash(), &b);
      if (auto r = DecodeRangefinders(b.data(), n, &f, &seq)) Check(!std::isinf(r->lower) && !std::isinf(r->upper));
      break;
    }
    case 3: {
      if (hash) PutHash(uavm_lcm::depth_image_t::getHash(), &b);
      if (auto d = DecodeDepthImage(b.data(), n, limits, &f, &seq)) {
        Check(static_cast<int>(d->image.depth.size()) == d->image.width * d->image.height);
        Check(static_cast<int>(d->image.depth.size()) <= limits.max_pixels);
      }
      break;
    }
    case 4: {
      if (hash) PutHash(uavm_lcm::depth_detections_t::getHash(), &b);
      if (auto d = DecodeDepthDetections(b.data(), n, limits, &f, &seq))
        Check(static_cast<int>(d->detections.size()) <= limits.max_detections);
      break;
    }
    default: {
      if (hash) PutHash(uavm_lcm::window_estimates_t::getHash(), &b);
      uavm_lcm::window_estimates_t m{};
      if (DecodeRecordedEstimates(b.data(), n, &m)) Check(m.nestimates == static_cast<int>(m.estimates.size()));
      break;
    }
  }
  return 0;
}
