// engine_runner.h — The 50 Hz loop: a driver's data into the engine, its command out.
//
// The one place where a driver (engine/driver.h: the simulator, LCM live or from a log, a
// MAVLink autopilot) meets the engine loop. The runner is the driver's SensorSink: scans,
// depth frames and detections go to the pipeline, rangefinder readings to the altitude
// filter (whose output goes straight back to the driver, at the rangefinders' rate),
// odometry is kept as the UAV state of the next tick. On every tick the driver says is
// due, the runner checks what every driver needs checked the same way —
//
//   - odometry older than `stale_odometry_s` on the driver's clock: failsafe hover, the
//     mission is not asked (its plan rests on a pose that is no longer true);
//   - no input at all for that long on the wall clock (a live link gone quiet): the same;
//   - a LiDAR or depth stream silent for `silent_sensor_s` while others talk: a warning
//     and a counted fault, once per silence;
//   - the driver's HoldReason (an autopilot lost or not flying our set-points): a hover,
//     the mission paused (not ticked) until it clears, the reason in the status;
//
// — runs the mission's tick (EngineLoop), and sends the checked command, the estimates,
// the altitude and, at `status_every_ticks`, the mission status to the driver.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/driver.h"
#include "runtime/engine_loop.h"

namespace uavm::runtime {

struct EngineRunnerConfig {
  double stale_odometry_s = 0.2;   // [s] older odometry: failsafe hover
  double silent_sensor_s = 1.0;    // [s] a sensor quiet this long while others talk
  int status_every_ticks = 10;     // mission status at 5 Hz; 0 = only when it matters
  bool echo_log = true;            // mission log lines and engine warnings also to stderr
};

struct EngineRunnerSummary {
  std::int64_t inputs = 0, ticks = 0;  // inputs handed over; ticks run
  double data_seconds = 0.0;           // the driver's clock at the last tick
  bool started = false, finished = false, success = false;
  std::string message;                 // why the mission finished
  std::string start_error;             // why the mission could not start (file:line)
  FaultCounts faults;
  int failsafe_ticks = 0;
  int held_ticks = 0;                  // ticks the mission was paused for the driver's HoldReason
};

class EngineRunner : public SensorSink {
 public:
  EngineRunner(EngineLoop* loop, Driver* driver, const EngineRunnerConfig& config = {});

  // The driver's data at the start, then the mission loaded when the UAV's state is
  // known (else at the first tick). False with file:line when the mission cannot start.
  bool Start(std::string* error);
  // One call of the driver's Advance, and the tick when one was due.
  DriverStep Step();
  // Steps until the driver has nothing due (kIdle) or no more data (kEnd).
  DriverStep Drain();

  const EngineRunnerSummary& summary() const { return summary_; }
  EngineLoop& loop() { return *loop_; }
  const EngineLoop& loop() const { return *loop_; }
  // The UAV state the next tick will fly on (the latest odometry), if any.
  const std::optional<Odometry>& odometry() const { return odometry_; }
  bool lidar_sensitivity() const { return lidar_sensitivity_; }
  const MissionStatus& status() const { return status_; }
  const EngineOutput& last_output() const { return output_; }
  // When the last output left (the driver's Send returned): the tick's latency is measured
  // to here (the collector's step and the rest of the tick come after it).
  std::chrono::steady_clock::time_point last_sent_at() const { return sent_at_; }

  // SensorSink.
  void OnOdometry(const Odometry& odometry) override;
  void OnScan(double t, const LaserScan& scan, const Pose& pose, bool sensitivity) override;
  void OnDepthFrame(double t, const DepthImage& image, const CameraIntrinsics& k, const CameraPose& camera) override;
  void OnDepthDetections(double t, const std::vector<DepthWindowDetection>& detections) override;
  void OnRangefinders(double t, double lower, double upper, double roll, double pitch) override;
  void OnLidarMode(bool sensitivity) override { lidar_sensitivity_ = sensitivity; }
  void CountFault(InputFault fault, std::int64_t n) override { summary_.faults[fault] += n; }

 private:
  void Tick(double t);
  void OnQuiet(double quiet_s);
  TickInput Now(double t) const;
  bool StartMission(std::string* error);
  // The status as of now, for the driver (runs the mission's M.state()).
  const MissionStatus& UpdateStatus(bool failsafe);
  void Send(double t, const MissionCommand& command, bool failsafe, bool status_due);
  // An engine warning or error: into the next output's log, and to stderr.
  void Warn(double t, int level, const std::string& text);

  EngineLoop* loop_;
  Driver* driver_;
  std::chrono::steady_clock::time_point sent_at_{};
  EngineRunnerConfig config_;
  EngineRunnerSummary summary_;
  std::optional<Odometry> odometry_;
  bool lidar_sensitivity_ = false;
  double last_t_ = 0.0;
  std::optional<double> last_scan_t_, last_image_t_;
  bool scan_silent_ = false, image_silent_ = false, stale_ = false, start_failed_ = false;
  std::string hold_;  // the driver's HoldReason at the last tick
  MissionCommand failsafe_command_;
  MissionStatus status_;
  EngineOutput output_;
  std::vector<EngineOutput::LogLine> log_;
  std::size_t log_seen_ = 0;
  int errors_seen_ = 0;
};

}  // namespace uavm::runtime
