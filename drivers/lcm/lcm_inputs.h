// lcm_inputs.h — Sensor messages off LCM, checked before the engine sees them.
//
// Every input message is decoded from its bytes here (so a truncated or corrupt message
// is a counted fault, not a crash), then checked: array sizes against their counts,
// finite fields, time stamps in order and not from the future, sequence numbers without
// duplicates or gaps. A message that fails is dropped and counted under its fault's name;
// the counts go out in the mission status. What passes is handed over as engine types.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/common/pose.h"
#include "engine/driver.h"
#include "engine/perception/depth_window_detector.h"
#include "engine/perception/laser_scan.h"
#include "engine/perception/window_detections.h"

namespace uavm_lcm {
class window_estimates_t;
}

namespace uavm::lcmio {

// The input channels and what goes on them (docs/lcm.md).
inline constexpr const char* kLaserScan = "UAVM_LASER_SCAN";          // laser_scan_t
inline constexpr const char* kDepthImage = "UAVM_DEPTH_IMAGE";        // depth_image_t
inline constexpr const char* kDepthDetections = "UAVM_DEPTH_DETECTIONS";  // depth_detections_t
inline constexpr const char* kRangefinders = "UAVM_RANGEFINDERS";     // rangefinders_t
inline constexpr const char* kOdometry = "UAVM_ODOMETRY";             // odometry_t
// The outputs.
inline constexpr const char* kWindowEstimates = "UAVM_WINDOW_ESTIMATES";  // window_estimates_t
inline constexpr const char* kBestWindow = "UAVM_BEST_WINDOW";        // best_window_t
inline constexpr const char* kAltitude = "UAVM_ALTITUDE";             // altitude_t
inline constexpr const char* kTrajectory = "UAVM_TRAJECTORY_REFERENCE";  // trajectory_reference_t
inline constexpr const char* kSensorModes = "UAVM_SENSOR_MODES";      // sensor_modes_t
inline constexpr const char* kMissionStatus = "UAVM_MISSION_STATUS";  // mission_status_t
inline constexpr const char* kLog = "UAVM_LOG";                       // log_line_t

struct InputLimits {
  double future_s = 1.0;            // [s] ahead of the data clock that is still believed
  double past_s = 1.0;              // [s] behind the data clock that is still believed
  // Live: the data clock may run this many times faster than the wall clock (a simulator
  // sped up); the window for the next time stamp widens with the wall time since the
  // clock last moved, so a link that was silent for a while is believed again.
  double live_rate = 100.0;
  // This many consecutive time stamps outside the window that agree with one another
  // (each within future_s of the last), with nothing accepted in between, mean the data
  // clock itself was wrong (a bogus first stamp, a sender restarted on another clock):
  // the clock is moved to them, the engine's time going on without a jump.
  int rebase_after = 25;
  int max_beams = 16384;
  int max_pixels = 1280 * 720;
  int max_detections = 64;
};

// Time stamps [us] that can be a time at all: not negative, and below 2^53 (the year
// 2255 on the Unix epoch; doubles of seconds stay exact to the microsecond below it).
inline constexpr std::int64_t kMaxPlausibleUtime = std::int64_t{1} << 53;

// Where a time stamp must lie to be believed: [earliest_us, latest_us]; before the data
// clock has started, anywhere plausible.
struct ClockWindow {
  bool started = false;
  std::int64_t earliest_us = 0, latest_us = kMaxPlausibleUtime;
};

// Checks one channel's stream: order, duplicates and gaps by sequence number, and the
// time stamp against the data clock's window.
class StreamCheck {
 public:
  enum class Verdict {
    kAccepted,
    kRefused,   // duplicate, out of order on its channel, or not a time at all
    kOutside,   // a time, but outside the data clock's window (counted as future or out of order)
  };
  // Counts why when the message must be dropped.
  Verdict Check(std::int64_t utime, std::int32_t seq, const ClockWindow& window, FaultCounts* faults);
  // The data clock was moved: the order on this channel starts again.
  void Rebase() { seen_ = false; }
  std::int64_t last_utime() const { return last_utime_; }
  bool seen() const { return seen_; }

 private:
  bool seen_ = false, seen_any_ = false;
  std::int64_t last_utime_ = 0;   // of the last message accepted
  std::int32_t last_seq_ = 0;
  std::int32_t max_seq_ = 0;      // the highest sequence number received
};

struct ScanInput {
  std::int64_t utime = 0;
  bool sensitivity = false;  // the LiDAR's indoor mode
  LaserScan scan;
};
struct OdometryInput {
  std::int64_t utime = 0;
  Pose pose;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  int source = 0;
};
struct RangefinderInput {
  std::int64_t utime = 0;
  double lower = 0.0, upper = 0.0;  // NaN = no return
};
struct DepthImageInput {
  std::int64_t utime = 0;
  DepthImage image;
  CameraIntrinsics intrinsics;
  Eigen::Vector3d camera_offset = Eigen::Vector3d::Zero();
};
struct DepthDetectionsInput {
  std::int64_t utime = 0;
  std::vector<DepthWindowDetection> detections;
};

// Decoders with checks: nullopt when the message is dropped (the fault counted). The
// sequence and time checks are the caller's (StreamCheck), after decoding. Array counts
// are checked against the buffer's length before lcm-gen's decoder sees it (it allocates
// from the count first), and whatever the decoder throws is caught: a corrupt message is
// `malformed` (a wrong length or type hash) or `bad_size` (a count out of range), never an
// abort.
std::optional<ScanInput> DecodeScan(const void* data, int size, const InputLimits& limits, FaultCounts* faults,
                                    std::int32_t* seq);
std::optional<OdometryInput> DecodeOdometry(const void* data, int size, FaultCounts* faults, std::int32_t* seq);
std::optional<RangefinderInput> DecodeRangefinders(const void* data, int size, FaultCounts* faults, std::int32_t* seq);
std::optional<DepthImageInput> DecodeDepthImage(const void* data, int size, const InputLimits& limits,
                                                FaultCounts* faults, std::int32_t* seq);
std::optional<DepthDetectionsInput> DecodeDepthDetections(const void* data, int size, const InputLimits& limits,
                                                          FaultCounts* faults, std::int32_t* seq);

// The estimates recorded in a log (uavm replay compares them): checked as the inputs are.
bool DecodeRecordedEstimates(const void* data, int size, uavm_lcm::window_estimates_t* out);

// Any other lcm-gen type (the replay's recorded estimates): the type hash, and every
// exception from the decoder caught. False when `msg` must not be used.
template <typename Msg>
bool DecodeAny(Msg* msg, const void* data, int size) noexcept {
  if (!data || size < 8) return false;
  try {
    return msg->decode(data, 0, size) == size;
  } catch (...) {
    return false;
  }
}

}  // namespace uavm::lcmio
