// lcm_engine.cc — The engine ticking on LCM data (see lcm_engine.h).
#include "drivers/lcm/lcm_engine.h"

#include <lcm/lcm-cpp.hpp>

#include <cmath>
#include <cstdio>

#include "uavm_lcm/altitude_t.hpp"
#include "uavm_lcm/best_window_t.hpp"
#include "uavm_lcm/log_line_t.hpp"
#include "uavm_lcm/mission_status_t.hpp"
#include "uavm_lcm/sensor_modes_t.hpp"
#include "uavm_lcm/trajectory_reference_t.hpp"
#include "uavm_lcm/window_estimates_t.hpp"

namespace uavm::lcmio {

namespace {

constexpr std::int64_t kTickUs = 20000;

void Fill(const WindowEstimate& e, uavm_lcm::window_estimate_t* m) {
  m->id = e.id;
  for (int k = 0; k < 6; ++k) {
    m->x[k] = e.x[k];
    m->variance[k] = e.P(k, k);
  }
  m->safe = e.safe;
  m->detections = e.detections;
  m->updated = e.last_correction_time;
}

}  // namespace

LcmEngine::LcmEngine(const LcmEngineConfig& config, lcm::LCM* out)
    : config_(config), out_(out), loop_(std::make_unique<EngineLoop>(config.loop)), altitude_(config.altitude) {}

LcmEngine::~LcmEngine() = default;

const OdometryInput* LcmEngine::OdometryAt(std::int64_t utime) const {
  const OdometryInput* best = nullptr;
  for (const OdometryInput& o : odometry_) {
    if (o.utime <= utime) best = &o;
    else break;
  }
  return best ? best : (odometry_.empty() ? nullptr : &odometry_.front());
}

void LcmEngine::OnMessage(const std::string& channel, const void* data, int size) {
  FaultCounts& f = summary_.faults;
  std::int32_t seq = 0;
  std::int64_t stamp = 0;
  if (channel == kOdometry) {
    auto o = DecodeOdometry(data, size, &f, &seq);
    if (!o || !odom_check_.Accept(o->utime, seq, clock_us_, config_.limits, &f)) return;
    odometry_.push_back(*o);
    while (odometry_.size() > 2 && odometry_.back().utime - odometry_.front().utime > 1000000) odometry_.pop_front();
    stamp = o->utime;
  } else if (channel == kLaserScan) {
    auto s = DecodeScan(data, size, config_.limits, &f, &seq);
    if (!s || !scan_check_.Accept(s->utime, seq, clock_us_, config_.limits, &f)) return;
    if (const OdometryInput* o = OdometryAt(s->utime)) {
      loop_->OnScan(s->scan, o->pose, s->sensitivity);
      lidar_sensitivity_ = s->sensitivity;
      if (recorder_ && first_us_ != 0) {
        recorder_->OnScan(loop_->pipeline().lidar().scan(), o->pose);
        recorder_->OnLidarDetections(Seconds(s->utime), loop_->pipeline().last_lidar_detections());
      }
    }
    last_scan_us_ = s->utime;
    scan_silent_ = false;
    stamp = s->utime;
  } else if (channel == kRangefinders) {
    auto r = DecodeRangefinders(data, size, &f, &seq);
    if (!r || !range_check_.Accept(r->utime, seq, clock_us_, config_.limits, &f)) return;
    const OdometryInput* o = OdometryAt(r->utime);
    altitude_.Update(r->lower, r->upper, o ? o->pose.roll : 0.0, o ? o->pose.pitch : 0.0);
    if (recorder_ && o && first_us_ != 0)
      recorder_->OnAltitude(Seconds(r->utime), r->lower, r->upper, altitude_.output(), o->pose.position.z());
    stamp = r->utime;
  } else if (channel == kDepthImage) {
    auto d = DecodeDepthImage(data, size, config_.limits, &f, &seq);
    if (!d || !image_check_.Accept(d->utime, seq, clock_us_, config_.limits, &f)) return;
    if (const OdometryInput* o = OdometryAt(d->utime)) {
      loop_->OnDepthFrame(d->image, d->intrinsics, CameraPose::FromUav(o->pose, d->camera_offset));
      if (recorder_ && first_us_ != 0) recorder_->OnDepthDetections(Seconds(d->utime), loop_->pipeline().last_depth_detections());
    }
    last_image_us_ = d->utime;
    image_silent_ = false;
    stamp = d->utime;
  } else if (channel == kDepthDetections) {
    auto d = DecodeDepthDetections(data, size, config_.limits, &f, &seq);
    if (!d || !det_check_.Accept(d->utime, seq, clock_us_, config_.limits, &f)) return;
    for (const DepthWindowDetection& det : d->detections) loop_->pipeline().estimator().AddDepthDetection(det);
    if (recorder_ && first_us_ != 0) recorder_->OnDepthDetections(Seconds(d->utime), d->detections);
    stamp = d->utime;
  } else {
    return;  // not an input (our own outputs, other traffic)
  }
  ++summary_.messages;
  if (first_us_ == 0) first_us_ = next_tick_us_ = stamp;
  if (stamp > clock_us_) clock_us_ = stamp;
  // The ticks the data clock has passed, each at its own time.
  while (next_tick_us_ <= clock_us_ && !odometry_.empty()) {
    Tick(next_tick_us_);
    next_tick_us_ += kTickUs;
  }
}

TickInput LcmEngine::Now(std::int64_t t_us) const {
  TickInput u;
  u.t = 1e-6 * static_cast<double>(t_us - first_us_);
  const OdometryInput& o = odometry_.back();
  u.pose = o.pose;
  u.velocity = o.velocity;
  u.altitude = std::isnan(altitude_.output()) ? o.pose.position.z() : altitude_.output();
  u.lidar_mode = lidar_sensitivity_ ? "sensitivity" : "stability";
  return u;
}

void LcmEngine::Tick(std::int64_t t_us) {
  ++summary_.ticks;
  summary_.data_seconds = 1e-6 * static_cast<double>(t_us - first_us_);
  FaultCounts& f = summary_.faults;
  if (!started_) {
    if (start_failed_) return;
    if (!loop_->Start(Now(t_us), &start_error_)) {
      start_failed_ = true;
      Log(t_us, 2, "mission could not start: " + start_error_);
      return;
    }
    started_ = true;
  }
  // Sensors that went quiet while the data clock goes on.
  if (scan_check_.seen() && !scan_silent_ && t_us - last_scan_us_ > config_.silent_sensor_s * 1e6) {
    scan_silent_ = true;
    ++f[Fault::kSilentSensor];
    Log(t_us, 1, "no LiDAR scan for " + std::to_string(config_.silent_sensor_s) + " s");
  }
  if (image_check_.seen() && !image_silent_ && t_us - last_image_us_ > config_.silent_sensor_s * 1e6) {
    image_silent_ = true;
    ++f[Fault::kSilentSensor];
    Log(t_us, 1, "no depth image for " + std::to_string(config_.silent_sensor_s) + " s");
  }
  const bool stale = t_us - odometry_.back().utime > config_.stale_odometry_s * 1e6;
  if (stale && !stale_) {
    ++f[Fault::kStaleOdometry];
    Log(t_us, 2, "odometry is stale: hovering");
  }
  stale_ = stale;
  if (stale) {
    ++summary_.failsafe_ticks;
    PublishHover(t_us);
    PublishStatus(t_us, true);
    return;
  }
  const MissionCommand& cmd = loop_->Tick(Now(t_us));
  if (cmd.inside) altitude_.SetInside(*cmd.inside);
  if (recorder_) {
    const double t = Seconds(t_us);
    recorder_->UsedWindow(cmd.used_window);
    recorder_->OnLidarMode(t, lidar_sensitivity_ ? "sensitivity" : "stability");
    for (int k = 0; k < static_cast<int>(Fault::kCount); ++k) {
      if (f.count[k] > faults_recorded_.count[k])
        recorder_->Event(t, "fault", std::string(ToString(static_cast<Fault>(k))) + ": " +
                                          std::to_string(f.count[k]) + " so far");
    }
    faults_recorded_ = f;
    if (recorder_->SampleDue(t)) {
      const Eigen::Vector3d p = odometry_.back().pose.position;  // no truth here: the estimate
      recorder_->OnSample(t, p, p, loop_->host().StateName(), loop_->pipeline().estimator());
    }
    if (cmd.finished) recorder_->Event(t, "finish", (cmd.success ? "success: " : "failure: ") + cmd.message);
  }
  if (cmd.finished && !summary_.finished) {
    summary_.finished = true;
    summary_.success = cmd.success;
    summary_.message = cmd.message;
  }
  Publish(cmd, t_us, false);
}

void LcmEngine::OnQuiet(double wall_seconds) {
  if (!started_ || wall_seconds < config_.stale_odometry_s || stale_) return;
  // No data at all: the data clock stands still, so the ticks do too. Hold position.
  stale_ = true;
  ++summary_.faults[Fault::kStaleOdometry];
  Log(clock_us_, 2, "no messages for " + std::to_string(wall_seconds) + " s: hovering");
  PublishHover(clock_us_);
  PublishStatus(clock_us_, true);
}

void LcmEngine::PublishReference(std::int64_t t_us, const TrajectoryReference& trajectory) {
  uavm_lcm::trajectory_reference_t ref{};
  ref.utime = t_us;
  ref.input_id = ++trajectory_id_;
  ref.use_heading = true;
  ref.fly_now = true;
  ref.loop = false;
  ref.dt = trajectory.dt;
  for (int i = 0; i < trajectory.size; ++i) {
    const TrajectoryPoint& q = trajectory.points[i];
    ref.points.push_back({q.x, q.y, q.z, q.heading});
  }
  ref.npoints = static_cast<int>(ref.points.size());
  out_->publish(kTrajectory, &ref);
}

void LcmEngine::PublishHover(std::int64_t t_us) {
  if (!out_ || odometry_.empty()) return;
  TrajectoryReference hold;  // one point: hold there
  const Pose& p = odometry_.back().pose;
  hold.Push({p.position.x(), p.position.y(), p.position.z(), p.yaw});
  PublishReference(t_us, hold);
}

void LcmEngine::Publish(const MissionCommand& cmd, std::int64_t t_us, bool failsafe) {
  // The mission's log lines and new errors go out whether or not anyone publishes.
  const lua::MissionHost& host = loop_->host();
  for (; logged_ < host.log().size(); ++logged_) Log(t_us, 0, host.log()[logged_]);
  if (host.errors() > errors_logged_) {  // (the host has printed it already)
    errors_logged_ = host.errors();
    Log(t_us, 2, host.last_error(), false);
  }
  if (!out_) return;
  if (cmd.kind == MissionCommand::Kind::kTrajectory) {
    PublishReference(t_us, cmd.trajectory);
  } else if (cmd.kind == MissionCommand::Kind::kHover) {
    PublishHover(t_us);
  }
  if (cmd.lidar_indoor || cmd.inside) {
    uavm_lcm::sensor_modes_t m{};
    m.utime = t_us;
    if (cmd.lidar_indoor) lidar_sensitivity_ = *cmd.lidar_indoor;
    m.lidar_mode = lidar_sensitivity_ ? 1 : 0;
    m.inside = loop_->inside();
    out_->publish(kSensorModes, &m);
  }
  const WindowEstimator& est = loop_->pipeline().estimator();
  uavm_lcm::window_estimates_t all{};
  all.utime = t_us;
  all.best_id = est.best_id();
  for (const WindowEstimate& e : est.estimates()) {
    uavm_lcm::window_estimate_t m{};
    Fill(e, &m);
    all.estimates.push_back(m);
  }
  all.nestimates = static_cast<int>(all.estimates.size());
  out_->publish(kWindowEstimates, &all);
  uavm_lcm::best_window_t best{};
  best.utime = t_us;
  best.valid = est.Best() != nullptr;
  if (best.valid) Fill(*est.Best(), &best.window);
  out_->publish(kBestWindow, &best);
  uavm_lcm::altitude_t alt{};
  alt.utime = t_us;
  alt.altitude = altitude_.output();
  alt.inside = altitude_.inside();
  alt.using_upper = altitude_.using_upper();
  out_->publish(kAltitude, &alt);
  if (summary_.ticks % config_.status_every_ticks == 0 || cmd.finished) PublishStatus(t_us, failsafe);
}

void LcmEngine::PublishStatus(std::int64_t t_us, bool failsafe) {
  if (!out_) return;
  lua::MissionHost& host = loop_->host();
  uavm_lcm::mission_status_t s{};
  s.utime = t_us;
  s.mission = config_.loop.mission;
  s.state = started_ ? host.StateName() : "";
  s.finished = summary_.finished;
  s.success = summary_.success;
  s.message = summary_.message;
  s.mission_errors = host.errors();
  s.last_error = host.last_error();
  s.commands_refused = loop_->stats().commands_refused;
  s.trajectories_cut = loop_->stats().trajectories_cut;
  s.failsafe_hover = failsafe;
  for (int k = 0; k < static_cast<int>(Fault::kCount); ++k) {
    s.fault_names.push_back(ToString(static_cast<Fault>(k)));
    s.fault_counts.push_back(static_cast<std::int32_t>(summary_.faults.count[k]));
  }
  s.nfaults = static_cast<int>(s.fault_names.size());
  out_->publish(kMissionStatus, &s);
}

void LcmEngine::Log(std::int64_t t_us, int level, const std::string& text, bool echo) {
  if (recorder_) recorder_->Event(Seconds(t_us), level == 0 ? "log" : level == 1 ? "warning" : "error", text);
  if (echo)
    level == 0 ? std::fprintf(stderr, "[mission]: %s\n", text.c_str())  // stamped by the host already
               : std::fprintf(stderr, "[LcmEngine]: t=%.2f s: %s\n", 1e-6 * static_cast<double>(t_us - first_us_), text.c_str());
  if (!out_) return;
  uavm_lcm::log_line_t l{};
  l.utime = t_us;
  l.level = static_cast<int8_t>(level);
  l.source = level == 0 ? "mission" : "engine";
  l.text = text;
  out_->publish(kLog, &l);
}

}  // namespace uavm::lcmio
