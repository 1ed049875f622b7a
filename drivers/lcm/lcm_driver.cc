// lcm_driver.cc — The engine's inputs and outputs on LCM (see lcm_driver.h).
#include "drivers/lcm/lcm_driver.h"

#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "engine/estimation/window_estimator.h"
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

double MonotonicSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

LcmDriver::LcmDriver(const LcmDriverConfig& config, lcm::LCM* out) : config_(config), out_(out) {
  last_odometry_wall_ = clock_wall_ = MonotonicSeconds();
}

LcmDriver::~LcmDriver() = default;

void LcmDriver::Listen(lcm::LCM* in) {
  in_ = in;
  for (const char* ch : {kLaserScan, kDepthImage, kDepthDetections, kRangefinders, kOdometry})
    in_->subscribe(ch, &LcmDriver::OnLive, this);
}

void LcmDriver::Push(const std::string& channel, const void* data, int size) {
  Queued q;
  q.channel = channel;
  if (data && size > 0) q.bytes.assign(static_cast<const std::uint8_t*>(data), static_cast<const std::uint8_t*>(data) + size);
  queue_.push_back(std::move(q));
}

void LcmDriver::OnLive(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  // Dispatched by our own Advance: straight in. By someone else's handle() on a shared
  // instance (memq://, or an LCM handled by another loop): in order with the rest.
  if (sink_) Process(channel, rbuf->data, static_cast<int>(rbuf->data_size));
  else Push(channel, rbuf->data, static_cast<int>(rbuf->data_size));
}

DriverStep LcmDriver::Advance(SensorSink* sink) {
  sink_ = sink;
  DriverStep step;
  // Live, one call returns within its slice even while messages keep coming (a flood of
  // junk must not keep the runner from its watchdog or the REPL).
  const double slice_end = in_ ? MonotonicSeconds() + config_.wait_s : 0.0;
  for (;;) {
    // The ticks the data clock has passed, each at its own time, before the next message.
    if (!odometry_.empty() && next_tick_us_ <= clock_us_) {
      SkipBacklog();
      step.kind = DriverStep::kTick;
      step.t = Seconds(next_tick_us_);
      next_tick_us_ += kTickUs;
      break;
    }
    if (!queue_.empty()) {
      const Queued q = std::move(queue_.front());
      queue_.pop_front();
      Process(q.channel, q.bytes.empty() ? nullptr : q.bytes.data(), static_cast<int>(q.bytes.size()));
      continue;
    }
    step.kind = DriverStep::kIdle;
    if (in_) {
      const double left = slice_end - MonotonicSeconds();
      if (left > 0 && in_->handleTimeout(std::max(1, static_cast<int>(left * 1000))) > 0) continue;
    }
    step.quiet_s = in_ ? MonotonicSeconds() - last_odometry_wall_ : 0.0;
    break;
  }
  sink_ = nullptr;
  return step;
}

ClockWindow LcmDriver::Window() const {
  ClockWindow w;
  w.started = clock_started_;
  if (!clock_started_) return w;
  double ahead_s = config_.limits.future_s;
  if (in_) ahead_s += config_.limits.live_rate * std::max(0.0, MonotonicSeconds() - clock_wall_);
  // Every bound below 2^53 us: no overflow whatever the limits.
  const double ahead_us = std::min(1e6 * ahead_s, static_cast<double>(kMaxPlausibleUtime));
  w.latest_us = std::min(kMaxPlausibleUtime, clock_us_ + static_cast<std::int64_t>(ahead_us));
  w.earliest_us = clock_us_ - static_cast<std::int64_t>(1e6 * std::clamp(config_.limits.past_s, 0.0, 1e9));
  return w;
}

bool LcmDriver::Believe(StreamCheck* check, std::int64_t utime, std::int32_t seq, FaultCounts* f) {
  const StreamCheck::Verdict v = check->Check(utime, seq, Window(), f);
  if (v == StreamCheck::Verdict::kAccepted) {
    outside_run_ = 0;
    return true;
  }
  if (v != StreamCheck::Verdict::kOutside) return false;
  // Stamps that agree with one another but not with the clock: after enough of them in a
  // row, the clock is what is wrong.
  const std::int64_t agree_us = static_cast<std::int64_t>(1e6 * config_.limits.future_s);
  if (outside_run_ > 0 && std::abs(utime - outside_last_us_) <= agree_us) {
    ++outside_run_;
    outside_last_us_ = std::max(outside_last_us_, utime);
  } else {
    outside_run_ = 1;
    outside_last_us_ = utime;
  }
  if (outside_run_ < std::max(1, config_.limits.rebase_after)) return false;
  Rebase(outside_last_us_);
  return false;
}

void LcmDriver::Rebase(std::int64_t utime) {
  // The engine's time goes on from where it was: the epoch moves with the clock, so the
  // next stamps are a few milliseconds after the last tick, not hours.
  const std::int64_t shift = utime - clock_us_;
  std::fprintf(stderr, "[LcmDriver]: %d consecutive time stamps %+.3f s from the data clock: the clock follows them\n",
               outside_run_, 1e-6 * static_cast<double>(shift));
  first_us_ += shift;
  next_tick_us_ += shift;
  clock_us_ = utime;
  clock_wall_ = MonotonicSeconds();
  outside_run_ = 0;
  ++rebases_;
  odometry_.clear();  // poses on the old clock cannot be matched to stamps on the new one
  for (StreamCheck* c : {&scan_check_, &odom_check_, &range_check_, &image_check_, &det_check_}) c->Rebase();
}

void LcmDriver::SkipBacklog() {
  const std::int64_t backlog_us = clock_us_ - next_tick_us_;
  const auto max_us = static_cast<std::int64_t>(1e6 * std::clamp(config_.max_backlog_s, 0.0, 3600.0));
  if (backlog_us <= max_us) return;
  // Keep the tick grid; go to its last boundary at or before the clock.
  const std::int64_t skip = (backlog_us / kTickUs) * kTickUs;
  next_tick_us_ += skip;
  skipped_ticks_ += skip / kTickUs;
}

void LcmDriver::Forward(const FaultCounts& faults) {
  for (int k = 0; k < static_cast<int>(InputFault::kCount); ++k)
    if (faults.count[k] > 0) sink_->CountFault(static_cast<InputFault>(k), faults.count[k]);
}

const OdometryInput* LcmDriver::OdometryAt(std::int64_t utime) const {
  const OdometryInput* best = nullptr;
  for (const OdometryInput& o : odometry_) {
    if (o.utime <= utime) best = &o;
    else break;
  }
  return best ? best : (odometry_.empty() ? nullptr : &odometry_.front());
}

void LcmDriver::Process(const std::string& channel, const void* data, int size) {
  FaultCounts f;
  std::int32_t seq = 0;
  std::int64_t stamp = 0;
  // Accepted: the data clock and its epoch move before the data is handed over.
  auto accept = [&](std::int64_t utime) {
    stamp = utime;
    ++accepted_;
    if (!clock_started_) {
      clock_started_ = true;
      first_us_ = next_tick_us_ = clock_us_ = stamp;
    }
    if (stamp > clock_us_) {
      clock_us_ = stamp;
      clock_wall_ = MonotonicSeconds();
    }
  };
  if (channel == kOdometry) {
    auto o = DecodeOdometry(data, size, &f, &seq);
    if (o && Believe(&odom_check_, o->utime, seq, &f)) {
      accept(o->utime);
      last_odometry_wall_ = MonotonicSeconds();
      odometry_.push_back(*o);
      while (odometry_.size() > 2 && odometry_.back().utime - odometry_.front().utime > 1000000) odometry_.pop_front();
      sink_->OnOdometry({Seconds(o->utime), o->pose, o->velocity});
    }
  } else if (channel == kLaserScan) {
    auto s = DecodeScan(data, size, config_.limits, &f, &seq);
    if (s && Believe(&scan_check_, s->utime, seq, &f)) {
      accept(s->utime);
      sink_->OnLidarMode(s->sensitivity);
      if (const OdometryInput* o = OdometryAt(s->utime)) sink_->OnScan(Seconds(s->utime), s->scan, o->pose, s->sensitivity);
    }
  } else if (channel == kRangefinders) {
    auto r = DecodeRangefinders(data, size, &f, &seq);
    if (r && Believe(&range_check_, r->utime, seq, &f)) {
      accept(r->utime);
      const OdometryInput* o = OdometryAt(r->utime);
      sink_->OnRangefinders(Seconds(r->utime), r->lower, r->upper, o ? o->pose.roll : 0.0, o ? o->pose.pitch : 0.0);
    }
  } else if (channel == kDepthImage) {
    auto d = DecodeDepthImage(data, size, config_.limits, &f, &seq);
    if (d && Believe(&image_check_, d->utime, seq, &f)) {
      accept(d->utime);
      if (const OdometryInput* o = OdometryAt(d->utime))
        sink_->OnDepthFrame(Seconds(d->utime), d->image, d->intrinsics, CameraPose::FromUav(o->pose, d->camera_offset));
    }
  } else if (channel == kDepthDetections) {
    auto d = DecodeDepthDetections(data, size, config_.limits, &f, &seq);
    if (d && Believe(&det_check_, d->utime, seq, &f)) {
      accept(d->utime);
      sink_->OnDepthDetections(Seconds(d->utime), d->detections);
    }
  }
  // (other channels: our own outputs, other traffic)
  Forward(f);
}

void LcmDriver::PublishReference(std::int64_t t_us, const TrajectoryReference& trajectory) {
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

void LcmDriver::PublishHover(std::int64_t t_us, const std::optional<HoldPoint>& at) {
  TrajectoryReference hold;  // one point: hold there (the engine's, else the latest odometry)
  if (at) {
    hold.Push({at->x, at->y, at->z, at->yaw});
  } else {
    if (odometry_.empty()) return;
    const Pose& p = odometry_.back().pose;
    hold.Push({p.position.x(), p.position.y(), p.position.z(), p.yaw});
  }
  PublishReference(t_us, hold);
}

void LcmDriver::Send(const EngineOutput& out) {
  const std::int64_t t_us = Micros(out.t);
  const MissionCommand& cmd = *out.command;
  if (cmd.lidar_indoor) lidar_sensitivity_ = *cmd.lidar_indoor;
  if (!out_) return;
  for (const EngineOutput::LogLine& line : *out.log) {
    uavm_lcm::log_line_t l{};
    l.utime = t_us;
    l.level = static_cast<int8_t>(line.level);
    l.source = line.level == 0 ? "mission" : "engine";
    l.text = line.text;
    out_->publish(kLog, &l);
  }
  if (cmd.kind == MissionCommand::Kind::kTrajectory) {
    PublishReference(t_us, cmd.trajectory);
  } else if (cmd.kind == MissionCommand::Kind::kHover) {
    PublishHover(t_us, cmd.hold);
  }
  if (cmd.lidar_indoor || cmd.inside) {
    uavm_lcm::sensor_modes_t m{};
    m.utime = t_us;
    m.lidar_mode = lidar_sensitivity_ ? 1 : 0;
    m.inside = out.inside;
    out_->publish(kSensorModes, &m);
  }
  const WindowEstimator& est = *out.estimator;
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
  alt.altitude = out.altitude;
  alt.inside = out.altitude_inside;
  alt.using_upper = out.altitude_using_upper;
  out_->publish(kAltitude, &alt);
  if (out.status) PublishStatus(t_us, *out.status);
}

void LcmDriver::PublishStatus(std::int64_t t_us, const MissionStatus& st) {
  uavm_lcm::mission_status_t s{};
  s.utime = t_us;
  s.mission = st.mission;
  s.state = st.state;
  s.finished = st.finished;
  s.success = st.success;
  s.message = st.message;
  s.mission_errors = st.mission_errors;
  s.last_error = st.last_error;
  s.commands_refused = st.commands_refused;
  s.trajectories_cut = st.trajectories_cut;
  s.failsafe_hover = st.failsafe_hover;
  for (int k = 0; k < static_cast<int>(InputFault::kCount); ++k) {
    s.fault_names.push_back(ToString(static_cast<InputFault>(k)));
    s.fault_counts.push_back(static_cast<std::int32_t>(st.faults.count[k]));
  }
  s.nfaults = static_cast<int>(s.fault_names.size());
  out_->publish(kMissionStatus, &s);
}

}  // namespace uavm::lcmio
