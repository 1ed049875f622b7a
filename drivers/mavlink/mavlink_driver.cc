// mavlink_driver.cc — A MAVLink autopilot behind the driver interface (see mavlink_driver.h).
#include "drivers/mavlink/mavlink_driver.h"

#include <poll.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

namespace uavm::mavlink {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Waits until `fd` is readable or `seconds` passed.
void WaitReadable(int fd, double seconds) {
  if (fd < 0 || seconds <= 0) return;
  pollfd p{fd, POLLIN, 0};
  ::poll(&p, 1, std::max(1, static_cast<int>(std::lround(seconds * 1000))));
}

}  // namespace

double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

MavlinkDriver::MavlinkDriver(const MavlinkDriverConfig& config, ByteStream* link)
    : config_(config), link_(link), core_(config.bridge), lower_(kNaN), upper_(kNaN) {
  wall0_ = last_input_wall_ = WallSeconds();
}

double MavlinkDriver::LiveNow() const { return WallSeconds() - wall0_; }

void MavlinkDriver::Hand(SensorSink* sink) {
  if (auto o = core_.TakeOdometry()) {
    have_odometry_ = true;
    last_input_wall_ = WallSeconds();
    sink->OnOdometry({o->time_s, o->pose, o->velocity});
  }
  const Rangefinders r = core_.TakeRangefinders();
  if (!r.lower && !r.upper) return;
  double t = -std::numeric_limits<double>::infinity();
  if (r.lower) {
    lower_ = r.lower->range_m;
    t = r.lower->time_s;
  }
  if (r.upper) {
    upper_ = r.upper->range_m;
    t = std::max(t, r.upper->time_s);
  }
  const std::optional<OdometrySample>& o = core_.last_odometry();
  sink->OnRangefinders(t, lower_, upper_, o ? o->pose.roll : 0.0, o ? o->pose.pitch : 0.0);
}

void MavlinkDriver::Exchange(SensorSink* sink, double now_s, std::uint64_t expect_bytes_in, double wait_s) {
  now_ = now_s;
  // A lockstep peer has written `expect_bytes_in` in all: read until they are here (the
  // kernel hands loopback datagrams over at once, but is not obliged to).
  const double deadline = WallSeconds() + wait_s;
  std::uint8_t buf[2048];
  while (stats_.bytes_in < expect_bytes_in) {
    const long n = link_->Read(buf, sizeof(buf));
    if (n < 0) {
      ++stats_.errors;
      stats_.last_error = link_->error();
      break;
    }
    if (n > 0) {
      ++stats_.reads;
      stats_.bytes_in += static_cast<std::uint64_t>(n);
      core_.Receive(buf, static_cast<std::size_t>(n), now_s);
      if (link_->datagrams()) core_.EndOfDatagram(now_s);
      continue;
    }
    const double left = deadline - WallSeconds();
    if (left <= 0) break;
    WaitReadable(link_->fd(), left);
  }
  Pump(*link_, core_, now_s, &stats_);  // the rest, the tick, what it wrote
  Hand(sink);
}

void MavlinkDriver::Start(SensorSink* sink) {
  // Our heartbeat first (a UDP autopilot answers whoever spoke), then the first pose.
  const double until = WallSeconds() + config_.wait_s;
  do {
    Exchange(sink, LiveNow());
    if (have_odometry_) break;
    WaitReadable(link_->fd(), until - WallSeconds());
  } while (WallSeconds() < until);
  next_tick_ = now_;
}

DriverStep MavlinkDriver::Advance(SensorSink* sink) {
  DriverStep step;
  const double now = LiveNow();
  if (now < next_tick_) WaitReadable(link_->fd(), std::min(config_.wait_s, next_tick_ - now));
  Exchange(sink, LiveNow());
  if (have_odometry_ && now_ >= next_tick_) {
    step.kind = DriverStep::kTick;
    step.t = now_;
    next_tick_ += config_.tick_s;
    if (next_tick_ <= now_) next_tick_ = now_ + config_.tick_s;  // fell behind: no burst of ticks
    return step;
  }
  step.kind = DriverStep::kIdle;
  step.quiet_s = WallSeconds() - last_input_wall_;
  return step;
}

void MavlinkDriver::Flush() {
  core_.Tick(now_);
  std::vector<std::uint8_t> out;
  core_.TakeOutput(&out);
  if (out.empty()) return;
  const long w = link_->Write(out.data(), out.size());
  last_setpoint_wall_s_ = WallSeconds();
  if (w < 0) {
    ++stats_.errors;
    stats_.last_error = link_->error();
    stats_.write_shortfall += out.size();
  } else {
    stats_.bytes_out += static_cast<std::uint64_t>(w);
    stats_.write_shortfall += out.size() - static_cast<std::size_t>(w);
  }
}

void MavlinkDriver::Send(const EngineOutput& out) {
  const MissionCommand& cmd = *out.command;
  if (cmd.kind == MissionCommand::Kind::kTrajectory) {
    core_.SetReference(cmd.trajectory, now_);
  } else if (cmd.kind == MissionCommand::Kind::kHover && cmd.hold) {
    TrajectoryReference hold;  // the engine's point for this run of hover ticks
    hold.Push({cmd.hold->x, cmd.hold->y, cmd.hold->z, cmd.hold->yaw});
    core_.SetReference(hold, now_);
  } else if (cmd.kind == MissionCommand::Kind::kHover) {
    // Hold the latest odometry (as the LCM driver and the simulator do); nothing before one.
    if (const std::optional<OdometrySample>& o = core_.last_odometry()) {
      TrajectoryReference hold;
      hold.Push({o->pose.position.x(), o->pose.position.y(), o->pose.position.z(), o->pose.yaw});
      core_.SetReference(hold, now_);
    }
  }
  if (config_.status_text) {
    const std::string hold = HoldReason();  // as the runner sees it at this tick
    if (hold != hold_sent_) {
      core_.SendStatusText(hold.empty() ? mav::kSeverityInfo : mav::kSeverityWarning,
                           hold.empty() ? "uavm: mission resumed" : "uavm: paused: " + hold);
      hold_sent_ = hold;
    }
    for (const EngineOutput::LogLine& line : *out.log)
      if (line.level >= 2) core_.SendStatusText(mav::kSeverityCritical, "uavm: " + line.text);
  }
  Flush();  // the set-point leaves now, not at the next Advance
}

std::string MavlinkDriver::HoldReason() const {
  const BridgeStatus s = core_.Status(now_);
  switch (s.condition) {
    case BridgeCondition::kNoAutopilot:
      return "no autopilot heard yet (no HEARTBEAT)";
    case BridgeCondition::kHeartbeatLost:
      return "autopilot heartbeat lost";
    case BridgeCondition::kStaleOdometry:
      return "";  // the runner's stale-odometry failsafe
    case BridgeCondition::kLeftControl:
      return "the autopilot left OFFBOARD/GUIDED (now " + s.mode.name + "): the pilot has it";
    case BridgeCondition::kNotInControl:
      return !s.mode.armed ? "the autopilot is disarmed"
                           : "the autopilot is in " + s.mode.name + ", not OFFBOARD/GUIDED: waiting for the operator";
    case BridgeCondition::kInControl:
      return "";
  }
  return "";
}

std::string MavlinkDriver::VehicleStatus() const {
  const BridgeStatus s = core_.Status(now_);
  if (!s.heartbeat_seen) return "autopilot: none heard";
  std::string v = std::string("autopilot: ") + ToString(s.mode.kind) + " " + s.mode.name + (s.mode.armed ? " armed" : " disarmed");
  if (s.condition == BridgeCondition::kHeartbeatLost) v += ", heartbeat lost";
  if (s.battery_voltage_v >= 0) {
    char b[32];
    std::snprintf(b, sizeof(b), ", %.1f V", s.battery_voltage_v);
    v += b;
  }
  return v;
}

}  // namespace uavm::mavlink
