// engine_runner.cc — A driver's data into the engine loop, its command out (see engine_runner.h).
#include "runtime/engine_runner.h"

#include <cmath>
#include <cstdio>

namespace uavm::runtime {

namespace {
constexpr double kClockSlack = 1e-9;  // [s] time stamps that are equal up to rounding
}

EngineRunner::EngineRunner(EngineLoop* loop, Driver* driver, const EngineRunnerConfig& config)
    : loop_(loop), driver_(driver), config_(config) {
  loop_->host().DeferCollection(true);  // after the output: Send
  failsafe_command_.SetFailsafeHover();
  status_.mission = loop_->config().mission;
}

bool EngineRunner::Start(std::string* error) {
  driver_->Start(this);
  if (!odometry_) return true;  // loaded at the first tick, once the UAV's state is known
  if (StartMission(error)) return true;
  start_failed_ = true;
  summary_.start_error = *error;
  return false;
}

bool EngineRunner::StartMission(std::string* error) {
  if (!loop_->Start(Now(odometry_->t), error)) return false;
  summary_.started = true;
  return true;
}

DriverStep EngineRunner::Step() {
  const DriverStep step = driver_->Advance(this);
  if (step.kind == DriverStep::kTick) Tick(step.t);
  else if (step.kind == DriverStep::kIdle) OnQuiet(step.quiet_s);
  return step;
}

DriverStep EngineRunner::Drain() {
  DriverStep step;
  do {
    step = Step();
  } while (step.kind == DriverStep::kTick);
  return step;
}

TickInput EngineRunner::Now(double t) const {
  TickInput u;
  u.t = t;
  u.pose = odometry_->pose;
  u.velocity = odometry_->velocity;
  const double altitude = loop_->pipeline().altitude();
  u.altitude = std::isnan(altitude) ? odometry_->pose.position.z() : altitude;
  u.range_down = loop_->pipeline().altitude_filter().lower_reading();
  u.lidar_mode = lidar_sensitivity_ ? "sensitivity" : "stability";
  return u;
}

void EngineRunner::OnOdometry(const Odometry& odometry) {
  ++summary_.inputs;
  odometry_ = odometry;
}

void EngineRunner::OnScan(double t, const LaserScan& scan, const Pose& pose, bool sensitivity) {
  ++summary_.inputs;
  loop_->OnScan(scan, pose, sensitivity);
  last_scan_t_ = t;
  scan_silent_ = false;
}

void EngineRunner::OnDepthFrame(double t, const DepthImage& image, const CameraIntrinsics& k, const CameraPose& camera) {
  ++summary_.inputs;
  loop_->OnDepthFrame(image, k, camera);
  last_image_t_ = t;
  image_silent_ = false;
}

void EngineRunner::OnDepthDetections(double, const std::vector<DepthWindowDetection>& detections) {
  ++summary_.inputs;
  for (const DepthWindowDetection& d : detections) loop_->pipeline().estimator().AddDepthDetection(d);
}

void EngineRunner::OnRangefinders(double t, double lower, double upper, double roll, double pitch) {
  ++summary_.inputs;
  driver_->OnAltitude(t, loop_->OnRangefinders(lower, upper, roll, pitch));
}

void EngineRunner::Tick(double t) {
  if (!odometry_) return;  // a driver ticks only once it has a pose; nothing to fly on
  ++summary_.ticks;
  summary_.data_seconds = t;
  last_t_ = t;
  if (!summary_.started) {
    if (start_failed_) return;
    std::string error;
    if (!StartMission(&error)) {
      start_failed_ = true;
      summary_.start_error = error;
      Warn(t, 2, "mission could not start: " + error);
      return;
    }
  }
  // Sensors that went quiet while the clock goes on: once per silence.
  if (last_scan_t_ && !scan_silent_ && t - *last_scan_t_ > config_.silent_sensor_s + kClockSlack) {
    scan_silent_ = true;
    ++summary_.faults[InputFault::kSilentSensor];
    Warn(t, 1, "no LiDAR scan for " + std::to_string(config_.silent_sensor_s) + " s");
  }
  if (last_image_t_ && !image_silent_ && t - *last_image_t_ > config_.silent_sensor_s + kClockSlack) {
    image_silent_ = true;
    ++summary_.faults[InputFault::kSilentSensor];
    Warn(t, 1, "no depth image for " + std::to_string(config_.silent_sensor_s) + " s");
  }
  // The driver says the vehicle is not ours to fly now: hover, the mission paused.
  const std::string hold = driver_->HoldReason();
  const bool hold_changed = hold != hold_;
  if (hold_changed) Warn(t, 1, hold.empty() ? "mission resumed (paused: " + hold_ + ")" : "mission paused: " + hold);
  hold_ = hold;
  const bool stale = t - odometry_->t > config_.stale_odometry_s + kClockSlack;
  if (stale && !stale_) {
    ++summary_.faults[InputFault::kStaleOdometry];
    Warn(t, 2, "odometry is stale: hovering");
  }
  stale_ = stale;
  if (stale) {
    ++summary_.failsafe_ticks;
    Send(t, failsafe_command_, true, true);
    return;
  }
  if (!hold_.empty()) {
    ++summary_.held_ticks;
    Send(t, failsafe_command_, false,
         hold_changed || (config_.status_every_ticks > 0 && summary_.ticks % config_.status_every_ticks == 0));
    return;
  }
  const MissionCommand& command = loop_->Tick(Now(t));
  if (command.finished && !summary_.finished) {
    summary_.finished = true;
    summary_.success = command.success;
    summary_.message = command.message;
  }
  const bool status_due =
      command.finished || (config_.status_every_ticks > 0 && summary_.ticks % config_.status_every_ticks == 0);
  Send(t, command, false, status_due);
}

void EngineRunner::OnQuiet(double quiet_s) {
  if (!summary_.started || quiet_s < config_.stale_odometry_s || stale_) return;
  // No data at all: the driver's clock stands still, so no tick is due. Hold position.
  stale_ = true;
  ++summary_.faults[InputFault::kStaleOdometry];
  Warn(last_t_, 2, "no input for " + std::to_string(quiet_s) + " s: hovering");
  ++summary_.failsafe_ticks;
  Send(last_t_, failsafe_command_, true, true);
}

const MissionStatus& EngineRunner::UpdateStatus(bool failsafe) {
  lua::MissionHost& host = loop_->host();
  status_.started = summary_.started;
  status_.state = summary_.started ? host.StateName() : "";
  status_.finished = summary_.finished;
  status_.success = summary_.success;
  status_.message = summary_.message;
  status_.mission_errors = host.errors();
  status_.last_error = host.last_error();
  status_.commands_refused = loop_->stats().commands_refused;
  status_.trajectories_cut = loop_->stats().trajectories_cut;
  status_.failsafe_hover = failsafe;
  status_.faults = summary_.faults;
  status_.vehicle = driver_->VehicleStatus();
  status_.hold = hold_;
  return status_;
}

void EngineRunner::Send(double t, const MissionCommand& command, bool failsafe, bool status_due) {
  // The mission's log lines and new errors go out with the output.
  const lua::MissionHost& host = loop_->host();
  for (; log_seen_ < host.log().size(); ++log_seen_) {
    log_.push_back({0, host.log()[log_seen_]});
    if (config_.echo_log) std::fprintf(stderr, "[mission]: %s\n", host.log()[log_seen_].c_str());  // stamped by the host
  }
  if (host.errors() > errors_seen_) {  // (the host has printed it already)
    errors_seen_ = host.errors();
    log_.push_back({2, host.last_error()});
  }
  output_ = EngineOutput{};
  output_.t = t;
  output_.command = &command;
  output_.failsafe = failsafe;
  output_.estimator = &loop_->pipeline().estimator();
  const AltitudeFilter& altitude = loop_->pipeline().altitude_filter();
  output_.altitude = altitude.output();
  output_.altitude_inside = altitude.inside();
  output_.altitude_using_upper = altitude.using_upper();
  output_.inside = loop_->inside();
  output_.status = status_due ? &UpdateStatus(failsafe) : nullptr;
  output_.log = &log_;
  driver_->Send(output_);
  sent_at_ = std::chrono::steady_clock::now();
  log_.clear();
  // The output is out: the mission's collector step no longer delays it.
  loop_->host().CollectStep();
}

void EngineRunner::Warn(double t, int level, const std::string& text) {
  log_.push_back({level, text});
  if (config_.echo_log) std::fprintf(stderr, "[Engine]: t=%.2f s: %s\n", t, text.c_str());
}

}  // namespace uavm::runtime
