// lcm_engine.h — The engine on LCM: sensor messages in, estimates and references out.
//
// `uavm run --lcm URL` feeds it live messages; `uavm replay LOG` feeds it the events of an
// LCM log in order, as fast as they can be read. Either way its clock is the data: the
// newest accepted time stamp (the "data clock") drives the 50 Hz ticks, so a log replayed
// gives the estimates the live run gave, and a simulation sped up (`uavm sim --lcm
// --speed 20`) is flown at its own pace. Inputs are checked (lcm_inputs.h); faults are
// counted and sent in the mission status. The pose of a scan or frame is the odometry at
// (or just before) its time stamp. Odometry older than `stale_odometry_s` on the data clock,
// or no message at all for that long on the wall clock (live), makes the engine hover.
#pragma once

#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "bindings/engine_loop.h"
#include "drivers/lcm/lcm_inputs.h"
#include "drivers/report/flight_recorder.h"
#include "engine/estimation/altitude_filter.h"

namespace lcm {
class LCM;
}

namespace uavm::lcmio {

struct LcmEngineConfig {
  EngineLoopConfig loop;             // mission, estimation mode, a-priori windows, limits
  AltitudeFilterParams altitude;
  InputLimits limits;
  double stale_odometry_s = 0.2;     // [s] older odometry: failsafe hover
  double silent_sensor_s = 1.0;      // [s] a sensor quiet this long while others talk
  int status_every_ticks = 10;       // mission status at 5 Hz
};

struct LcmEngineSummary {
  std::int64_t messages = 0, ticks = 0;  // input messages accepted; ticks run
  double data_seconds = 0.0;         // data clock span
  bool finished = false, success = false;
  std::string message;
  FaultCounts faults;
  int failsafe_ticks = 0;
};

class LcmEngine {
 public:
  // `out` publishes the outputs; null for none (a replay without --lcm).
  LcmEngine(const LcmEngineConfig& config, lcm::LCM* out);
  ~LcmEngine();

  // One message as it came off the wire or out of a log. Input channels are checked and
  // fed to the engine; the tick boundaries the data clock passed are run.
  void OnMessage(const std::string& channel, const void* data, int size);
  // Live only: the wall time since the last message. Past the odometry limit the engine
  // hovers (and says so) even though no data clock moves.
  void OnQuiet(double wall_seconds);

  const LcmEngineSummary& summary() const { return summary_; }
  EngineLoop& loop() { return *loop_; }
  bool started() const { return started_; }
  const std::string& start_error() const { return start_error_; }
  const AltitudeFilter& altitude_filter() const { return altitude_; }
  // Records the flight for a report as it goes (null: none). The recorder must outlive it.
  void SetRecorder(report::FlightRecorder* recorder) { recorder_ = recorder; }
  double Seconds(std::int64_t utime) const { return 1e-6 * static_cast<double>(utime - first_us_); }

 private:
  void Tick(std::int64_t t_us);
  const OdometryInput* OdometryAt(std::int64_t utime) const;
  TickInput Now(std::int64_t t_us) const;
  void Publish(const MissionCommand& cmd, std::int64_t t_us, bool failsafe);
  void PublishReference(std::int64_t t_us, const TrajectoryReference& trajectory);
  void PublishHover(std::int64_t t_us);
  void PublishStatus(std::int64_t t_us, bool failsafe);
  // Publishes a log line; warnings and errors also go to stderr when `echo`.
  void Log(std::int64_t t_us, int level, const std::string& text, bool echo = true);

  LcmEngineConfig config_;
  lcm::LCM* out_;
  std::unique_ptr<EngineLoop> loop_;
  AltitudeFilter altitude_;
  LcmEngineSummary summary_;
  StreamCheck scan_check_, odom_check_, range_check_, image_check_, det_check_;
  std::deque<OdometryInput> odometry_;  // the last second, for poses at scan times
  std::int64_t clock_us_ = 0, first_us_ = 0, next_tick_us_ = 0;
  std::int64_t last_scan_us_ = 0, last_image_us_ = 0;
  bool scan_silent_ = false, image_silent_ = false, stale_ = false;
  bool started_ = false, start_failed_ = false;
  std::string start_error_;
  bool lidar_sensitivity_ = false;
  std::int32_t trajectory_id_ = 0;
  std::size_t logged_ = 0;
  report::FlightRecorder* recorder_ = nullptr;
  FaultCounts faults_recorded_;
  int errors_logged_ = 0;
};

}  // namespace uavm::lcmio
