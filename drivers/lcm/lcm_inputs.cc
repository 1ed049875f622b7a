// lcm_inputs.cc — Decoding and checking the sensor messages (see lcm_inputs.h).
#include "drivers/lcm/lcm_inputs.h"

#include <cmath>
#include <limits>

#include "uavm_lcm/depth_detections_t.hpp"
#include "uavm_lcm/depth_image_t.hpp"
#include "uavm_lcm/laser_scan_t.hpp"
#include "uavm_lcm/odometry_t.hpp"
#include "uavm_lcm/rangefinders_t.hpp"
#include "uavm_lcm/window_estimates_t.hpp"

namespace uavm::lcmio {

StreamCheck::Verdict StreamCheck::Check(std::int64_t utime, std::int32_t seq, const ClockWindow& window,
                                        FaultCounts* faults) {
  // Not a time at all (INT64_MAX, -2^62): refused before it can touch any state.
  if (utime < 0) {
    ++(*faults)[InputFault::kOutOfOrder];
    return Verdict::kRefused;
  }
  if (utime >= kMaxPlausibleUtime) {
    ++(*faults)[InputFault::kFuture];
    return Verdict::kRefused;
  }
  // Sequence numbers count up by one: numbers skipped (by every message received, even
  // those refused below) are messages lost on the way. A restarted sender starts again
  // from a smaller number: no loss counted. (64-bit: a jump across the whole int32 range
  // cannot overflow.)
  if (seen_any_ && seq > max_seq_ + std::int64_t{1})
    (*faults)[InputFault::kDropped] += std::int64_t{seq} - max_seq_ - 1;
  if (!seen_any_ || seq > max_seq_) max_seq_ = seq;
  if (!seen_any_ || std::int64_t{seq} < std::int64_t{max_seq_} - 1000) max_seq_ = seq;  // restarted
  seen_any_ = true;
  if (seen_) {
    if (seq == last_seq_ && utime == last_utime_) {
      ++(*faults)[InputFault::kDuplicate];
      return Verdict::kRefused;
    }
  }
  // Outside the data clock's window before the channel's own order: a run of these may
  // mean the clock (or this channel's last stamp) was the bogus one.
  if (window.started && utime > window.latest_us) {
    ++(*faults)[InputFault::kFuture];
    return Verdict::kOutside;
  }
  if (window.started && utime < window.earliest_us) {
    ++(*faults)[InputFault::kOutOfOrder];
    return Verdict::kOutside;
  }
  if (seen_ && utime < last_utime_) {
    ++(*faults)[InputFault::kOutOfOrder];
    return Verdict::kRefused;
  }
  seen_ = true;
  last_utime_ = utime;
  last_seq_ = seq;
  return Verdict::kAccepted;
}

namespace {

std::uint32_t BigEndian32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}

// Where a message's one variable-length array sits on the wire: `header` bytes (type hash
// and the fixed fields, the count last among them), then `count` elements of `element`
// bytes. Measured from lcm-gen's own encoder (sizes of the message with 0 and 1 element),
// so a changed .lcm type cannot make this disagree with the decoder.
struct ArrayLayout {
  int header = 0, element = 0;
};

template <typename Msg, typename SetCount>
ArrayLayout Measure(SetCount set_count) {
  Msg m{};
  set_count(&m, 0);
  ArrayLayout a;
  a.header = m.getEncodedSize();
  set_count(&m, 1);
  a.element = m.getEncodedSize() - a.header;
  return a;
}

// Before anything is allocated: the type hash, the count within [0, max_count] (else
// bad_size), and the buffer exactly as long as the count says (else malformed).
template <typename Msg>
bool PrecheckArray(const void* data, int size, const ArrayLayout& layout, std::int64_t max_count, FaultCounts* faults) {
  if (!data || size < layout.header) {
    ++(*faults)[InputFault::kMalformed];
    return false;
  }
  const auto* b = static_cast<const std::uint8_t*>(data);
  const std::uint64_t hash = (std::uint64_t{BigEndian32(b)} << 32) | BigEndian32(b + 4);
  if (hash != static_cast<std::uint64_t>(Msg::getHash())) {
    ++(*faults)[InputFault::kMalformed];
    return false;
  }
  const auto count = static_cast<std::int32_t>(BigEndian32(b + layout.header - 4));
  if (count < 0 || count > max_count) {
    ++(*faults)[InputFault::kBadSize];
    return false;
  }
  if (std::int64_t{size} != std::int64_t{layout.header} + std::int64_t{count} * layout.element) {
    ++(*faults)[InputFault::kMalformed];
    return false;
  }
  return true;
}

const ArrayLayout& ScanLayout() {
  static const ArrayLayout a = Measure<uavm_lcm::laser_scan_t>([](uavm_lcm::laser_scan_t* m, int n) {
    m->nranges = n;
    m->ranges.assign(static_cast<std::size_t>(n), 0.0f);
  });
  return a;
}
const ArrayLayout& ImageLayout() {
  static const ArrayLayout a = Measure<uavm_lcm::depth_image_t>([](uavm_lcm::depth_image_t* m, int n) {
    m->ndepth = n;
    m->depth.assign(static_cast<std::size_t>(n), 0.0f);
  });
  return a;
}
const ArrayLayout& DetectionsLayout() {
  static const ArrayLayout a = Measure<uavm_lcm::depth_detections_t>([](uavm_lcm::depth_detections_t* m, int n) {
    m->ndetections = n;
    m->detections.assign(static_cast<std::size_t>(n), uavm_lcm::depth_detection_t{});
  });
  return a;
}
const ArrayLayout& EstimatesLayout() {
  static const ArrayLayout a = Measure<uavm_lcm::window_estimates_t>([](uavm_lcm::window_estimates_t* m, int n) {
    m->nestimates = n;
    m->estimates.assign(static_cast<std::size_t>(n), uavm_lcm::window_estimate_t{});
  });
  return a;
}

// lcm-gen's decode, with whatever it throws (bad_alloc, length_error) a malformed message.
template <typename Msg>
bool Decode(Msg* msg, const void* data, int size, FaultCounts* faults) {
  bool ok = false;
  try {
    ok = data && size > 0 && msg->decode(data, 0, size) == size;
  } catch (...) {
    ok = false;
  }
  if (!ok) ++(*faults)[InputFault::kMalformed];
  return ok;
}

bool Finite(std::initializer_list<double> values) {
  for (double v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

bool PoseFinite(const uavm_lcm::pose_t& p) {
  return Finite({p.position[0], p.position[1], p.position[2], p.roll, p.pitch, p.yaw});
}

}  // namespace

std::optional<ScanInput> DecodeScan(const void* data, int size, const InputLimits& limits, FaultCounts* faults,
                                    std::int32_t* seq) {
  uavm_lcm::laser_scan_t m;
  if (!PrecheckArray<uavm_lcm::laser_scan_t>(data, size, ScanLayout(), limits.max_beams, faults)) return std::nullopt;
  if (!Decode(&m, data, size, faults)) return std::nullopt;
  if (m.nranges < 1 || m.nranges > limits.max_beams || static_cast<int>(m.ranges.size()) != m.nranges) {
    ++(*faults)[InputFault::kBadSize];
    return std::nullopt;
  }
  if (!Finite({m.angle_min, m.angle_increment, m.range_min}) || !(m.angle_increment > 0) || std::isnan(m.range_max)) {
    ++(*faults)[InputFault::kNotFinite];
    return std::nullopt;
  }
  ScanInput s;
  s.utime = m.utime;
  s.sensitivity = m.mode == 1;
  s.scan.angle_min = m.angle_min;
  s.scan.angle_increment = m.angle_increment;
  s.scan.range_min = m.range_min;
  s.scan.range_max = m.range_max;
  s.scan.ranges.resize(m.ranges.size());
  // NaN and +inf both mean "no return" on the wire; the engine's scan check counts them.
  for (std::size_t i = 0; i < m.ranges.size(); ++i)
    s.scan.ranges[i] = std::isnan(m.ranges[i]) ? std::numeric_limits<double>::infinity() : m.ranges[i];
  *seq = m.seq;
  return s;
}

std::optional<OdometryInput> DecodeOdometry(const void* data, int size, FaultCounts* faults, std::int32_t* seq) {
  uavm_lcm::odometry_t m;
  if (!Decode(&m, data, size, faults)) return std::nullopt;
  if (!PoseFinite(m.pose) || !Finite({m.velocity[0], m.velocity[1], m.velocity[2]})) {
    ++(*faults)[InputFault::kNotFinite];
    return std::nullopt;
  }
  OdometryInput o;
  o.utime = m.utime;
  o.pose.position = {m.pose.position[0], m.pose.position[1], m.pose.position[2]};
  o.pose.roll = m.pose.roll;
  o.pose.pitch = m.pose.pitch;
  o.pose.yaw = m.pose.yaw;
  o.velocity = {m.velocity[0], m.velocity[1], m.velocity[2]};
  o.source = m.source;
  *seq = m.seq;
  return o;
}

std::optional<RangefinderInput> DecodeRangefinders(const void* data, int size, FaultCounts* faults, std::int32_t* seq) {
  uavm_lcm::rangefinders_t m;
  if (!Decode(&m, data, size, faults)) return std::nullopt;
  if (std::isinf(m.lower) || std::isinf(m.upper)) {  // NaN = no return; inf is no number
    ++(*faults)[InputFault::kNotFinite];
    return std::nullopt;
  }
  *seq = m.seq;
  return RangefinderInput{m.utime, m.lower, m.upper};
}

std::optional<DepthImageInput> DecodeDepthImage(const void* data, int size, const InputLimits& limits,
                                                FaultCounts* faults, std::int32_t* seq) {
  uavm_lcm::depth_image_t m;
  if (!PrecheckArray<uavm_lcm::depth_image_t>(data, size, ImageLayout(), limits.max_pixels, faults)) return std::nullopt;
  if (!Decode(&m, data, size, faults)) return std::nullopt;
  if (m.width < 1 || m.height < 1 || m.ndepth != static_cast<int>(m.width) * m.height || m.ndepth > limits.max_pixels ||
      static_cast<int>(m.depth.size()) != m.ndepth) {
    ++(*faults)[InputFault::kBadSize];
    return std::nullopt;
  }
  if (!Finite({m.fx, m.fy, m.cx, m.cy, m.camera_offset[0], m.camera_offset[1], m.camera_offset[2]}) || !(m.fx > 0) ||
      !(m.fy > 0)) {
    ++(*faults)[InputFault::kNotFinite];
    return std::nullopt;
  }
  DepthImageInput d;
  d.utime = m.utime;
  d.image.width = m.width;
  d.image.height = m.height;
  d.image.depth.assign(m.depth.begin(), m.depth.end());
  for (float& v : d.image.depth)
    if (!std::isfinite(v)) v = 0.0f;  // no data
  d.intrinsics.fx = m.fx, d.intrinsics.fy = m.fy, d.intrinsics.cx = m.cx, d.intrinsics.cy = m.cy;
  d.camera_offset = {m.camera_offset[0], m.camera_offset[1], m.camera_offset[2]};
  *seq = m.seq;
  return d;
}

std::optional<DepthDetectionsInput> DecodeDepthDetections(const void* data, int size, const InputLimits& limits,
                                                          FaultCounts* faults, std::int32_t* seq) {
  uavm_lcm::depth_detections_t m;
  if (!PrecheckArray<uavm_lcm::depth_detections_t>(data, size, DetectionsLayout(), limits.max_detections, faults))
    return std::nullopt;
  if (!Decode(&m, data, size, faults)) return std::nullopt;
  if (m.ndetections < 0 || m.ndetections > limits.max_detections ||
      static_cast<int>(m.detections.size()) != m.ndetections) {
    ++(*faults)[InputFault::kBadSize];
    return std::nullopt;
  }
  DepthDetectionsInput out;
  out.utime = m.utime;
  for (const auto& d : m.detections) {
    DepthWindowDetection w;
    w.center = {d.center[0], d.center[1], d.center[2]};
    w.normal = {d.normal[0], d.normal[1], d.normal[2]};
    for (int k = 0; k < 4; ++k) w.corners[k] = {d.corners[k][0], d.corners[k][1], d.corners[k][2]};
    w.width = d.width, w.height = d.height, w.distance = d.distance;
    w.valid = {d.valid_top != 0, d.valid_left != 0, d.valid_right != 0, d.valid_bottom != 0};
    bool finite = w.center.allFinite() && w.normal.allFinite() && Finite({w.width, w.height, w.distance});
    for (const auto& c : w.corners) finite = finite && c.allFinite();
    if (!finite || w.normal.norm() < 1e-6) {
      ++(*faults)[InputFault::kNotFinite];
      return std::nullopt;
    }
    w.normal.normalize();
    out.detections.push_back(w);
  }
  *seq = m.seq;
  return out;
}

bool DecodeRecordedEstimates(const void* data, int size, uavm_lcm::window_estimates_t* out) {
  FaultCounts ignored;
  constexpr std::int64_t kMaxEstimates = 4096;
  return PrecheckArray<uavm_lcm::window_estimates_t>(data, size, EstimatesLayout(), kMaxEstimates, &ignored) &&
         Decode(out, data, size, &ignored);
}

}  // namespace uavm::lcmio
