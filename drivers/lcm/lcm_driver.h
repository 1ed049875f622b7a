// lcm_driver.h — LCM as a driver: sensor messages in, estimates and references out.
//
// Messages come live from an LCM instance (`uavm run --lcm URL`) or are pushed in order
// (the events of a log, `uavm replay`; a simulator in the same process; tests). Either
// way the driver's clock is the data: the newest accepted time stamp (the "data clock")
// says which 50 Hz ticks are due, so a log replayed gives the estimates the live run
// gave, and a simulation sped up (`uavm sim --lcm --speed 20`) is flown at its own pace.
// Every input is decoded and checked (lcm_inputs.h) before the engine sees it; refusals
// are counted as faults through the sink. The pose of a scan or frame is the odometry at
// (or just before) its time stamp. Outputs: the trajectory reference (a hover is one
// point at the latest odometry), the sensor modes when they change, the estimates, the
// best one, the altitude, log lines, and the mission status when the runner says it is due.
//
// The data clock believes a time stamp only inside a window around it (InputLimits:
// future_s ahead, widened live by the wall time since it last moved; past_s behind), so a
// single absurd stamp (INT64_MAX, -2^62, `1` first) is a counted fault, never a jump of
// the clock; a run of consistent stamps outside the window moves the clock to them
// (Rebase) without a jump of the engine's time. However far the clock moves, at most
// max_backlog of ticks is replayed. A live Advance returns within its slice however much
// traffic arrives, with `quiet_s` the wall time since the last accepted odometry: junk,
// duplicates and other channels do not hide odometry silence from the runner's failsafe.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "drivers/lcm/lcm_inputs.h"
#include "engine/driver.h"

namespace lcm {
class LCM;
class ReceiveBuffer;
}  // namespace lcm

namespace uavm::lcmio {

struct LcmDriverConfig {
  InputLimits limits;
  double wait_s = 0.02;  // [s] live: how long one Advance waits for a message
  // [s] the most ticks replayed at once after the data clock moved: older ones are
  // skipped (counted in skipped_ticks), as a paced clock skips missed deadlines.
  double max_backlog_s = 1.0;
};

class LcmDriver : public Driver {
 public:
  // `out` publishes the outputs; null for none (a replay without --lcm).
  LcmDriver(const LcmDriverConfig& config, lcm::LCM* out);
  ~LcmDriver() override;

  // Live input: subscribes to the input channels of `in` (may be `out`'s instance), which
  // Advance handles (waiting up to wait_s). Messages that someone else's handle() of the
  // same instance dispatches are queued for the next Advance.
  void Listen(lcm::LCM* in);
  // One message as it came out of a log or another component, copied; handed over by
  // the next Advance, in order.
  void Push(const std::string& channel, const void* data, int size);

  DriverStep Advance(SensorSink* sink) override;
  void Send(const EngineOutput& output) override;

  // Seconds on the driver's clock of a wire time stamp (the first message is t = 0).
  double Seconds(std::int64_t utime) const { return 1e-6 * static_cast<double>(utime - first_us_); }
  std::int64_t first_utime() const { return first_us_; }
  // Input messages that passed every check (handed over, or waiting for a pose).
  std::int64_t accepted() const { return accepted_; }
  // How often the data clock was moved to a run of consistent stamps outside its window,
  // and the ticks skipped because the clock moved more than max_backlog_s at once.
  std::int64_t rebases() const { return rebases_; }
  std::int64_t skipped_ticks() const { return skipped_ticks_; }

 private:
  struct Queued {
    std::string channel;
    std::vector<std::uint8_t> bytes;
  };
  void OnLive(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void Process(const std::string& channel, const void* data, int size);
  void Forward(const FaultCounts& faults);
  // The window the next time stamp must be in (lcm_driver.h header comment).
  ClockWindow Window() const;
  // What a stream check said about a decoded message's stamp: true when it may be used.
  bool Believe(StreamCheck* check, std::int64_t utime, std::int32_t seq, FaultCounts* f);
  void Rebase(std::int64_t utime);
  void SkipBacklog();
  const OdometryInput* OdometryAt(std::int64_t utime) const;
  void PublishReference(std::int64_t t_us, const TrajectoryReference& trajectory);
  // A one-point reference: `at` (the engine's hover point), else the latest odometry.
  void PublishHover(std::int64_t t_us, const std::optional<HoldPoint>& at);
  void PublishStatus(std::int64_t t_us, const MissionStatus& status);
  std::int64_t Micros(double t) const { return first_us_ + static_cast<std::int64_t>(t * 1e6 + (t >= 0 ? 0.5 : -0.5)); }

  LcmDriverConfig config_;
  lcm::LCM* out_;
  lcm::LCM* in_ = nullptr;
  SensorSink* sink_ = nullptr;  // during Advance
  std::deque<Queued> queue_;
  StreamCheck scan_check_, odom_check_, range_check_, image_check_, det_check_;
  std::deque<OdometryInput> odometry_;  // the last second, for poses at scan times
  bool clock_started_ = false;
  std::int64_t clock_us_ = 0, first_us_ = 0, next_tick_us_ = 0;
  double clock_wall_ = 0.0;          // wall time [s] the data clock last moved
  double last_odometry_wall_ = 0.0;  // wall time [s] of the last accepted odometry
  // The current run of stamps outside the window (Rebase after rebase_after of them).
  int outside_run_ = 0;
  std::int64_t outside_last_us_ = 0;
  std::int64_t rebases_ = 0, skipped_ticks_ = 0;
  bool lidar_sensitivity_ = false;  // the mode last asked for (published with the modes)
  std::int32_t trajectory_id_ = 0;
  std::int64_t accepted_ = 0;
};

// Wall-clock seconds (monotonic), for the quiet time of a live link.
double MonotonicSeconds();

}  // namespace uavm::lcmio
