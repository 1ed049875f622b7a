// autopilot_endpoint.cc — A PX4-like (or ArduPilot-Copter-like) autopilot endpoint (see autopilot_endpoint.h).
#include "drivers/mavlink/autopilot_endpoint.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "drivers/mavlink/frames.h"
#include "drivers/mavlink/modes.h"

namespace uavm::mavlink {

const char* ToString(EndpointMode m) {
  switch (m) {
    case EndpointMode::kHold: return "hold";
    case EndpointMode::kOffboard: return "offboard";
    case EndpointMode::kManual: return "manual";
    case EndpointMode::kLand: return "land";
    case EndpointMode::kReturn: return "return";
  }
  return "?";
}

AutopilotEndpoint::AutopilotEndpoint(const EndpointConfig& config, Vehicle* vehicle)
    : config_(config), vehicle_(vehicle), writer_(config.system_id, config.component_id),
      armed_(config.start_armed), mode_(config.start_mode) {}

std::uint32_t AutopilotEndpoint::BootMs(double now_s) const {
  return static_cast<std::uint32_t>(std::max(0.0, (now_s - start_s_) * 1000.0));
}

Heartbeat AutopilotEndpoint::CurrentHeartbeat() const {
  Heartbeat hb;
  hb.type = mav::kTypeQuadrotor;
  hb.system_status = armed_ ? mav::kStateActive : mav::kStateStandby;
  hb.base_mode = mav::kModeFlagCustomModeEnabled | mav::kModeFlagStabilizeEnabled;
  if (armed_) hb.base_mode |= mav::kModeFlagSafetyArmed;
  if (mode_ != EndpointMode::kManual) hb.base_mode |= mav::kModeFlagGuidedEnabled;
  if (config_.flavor == EndpointFlavor::kPx4) {
    hb.autopilot = mav::kAutopilotPx4;
    switch (mode_) {
      case EndpointMode::kHold: hb.custom_mode = px4::CustomMode(px4::kMainAuto, px4::kAutoLoiter); break;
      case EndpointMode::kOffboard: hb.custom_mode = px4::CustomMode(px4::kMainOffboard); break;
      case EndpointMode::kManual: hb.custom_mode = px4::CustomMode(px4::kMainPosctl); break;
      case EndpointMode::kLand: hb.custom_mode = px4::CustomMode(px4::kMainAuto, px4::kAutoLand); break;
      case EndpointMode::kReturn: hb.custom_mode = px4::CustomMode(px4::kMainAuto, px4::kAutoRtl); break;
    }
  } else {
    hb.autopilot = mav::kAutopilotArduPilotMega;
    switch (mode_) {
      case EndpointMode::kHold: hb.custom_mode = copter::kLoiter; break;
      case EndpointMode::kOffboard: hb.custom_mode = copter::kGuided; break;
      case EndpointMode::kManual: hb.custom_mode = copter::kAltHold; break;
      case EndpointMode::kLand: hb.custom_mode = copter::kLand; break;
      case EndpointMode::kReturn: hb.custom_mode = copter::kRtl; break;
    }
  }
  return hb;
}

std::string AutopilotEndpoint::ModeName() const { return DecodeMode(CurrentHeartbeat()).name; }

void AutopilotEndpoint::Say(std::uint8_t severity, const std::string& text) {
  StatusText m;
  m.severity = severity;
  std::memcpy(m.text.data(), text.data(), std::min(text.size(), m.text.size()));
  if (!silent_) writer_.Write(m, &out_);
}

void AutopilotEndpoint::HoldHere() {
  const VehicleState s = vehicle_->State();
  hold_.position = s.pose.position;
  hold_.yaw = s.pose.yaw;
  hold_.velocity.reset();
  vehicle_->SetPositionTarget(hold_);
}

void AutopilotEndpoint::EnterMode(EndpointMode m, double, const char* why) {
  if (m == mode_) return;
  mode_ = m;
  HoldHere();  // until a set-point comes (OFFBOARD / GUIDED), or for good (the others)
  Say(mav::kSeverityInfo, std::string("mode ") + ModeName() + ": " + why);
}

void AutopilotEndpoint::PilotSetsMode(EndpointMode m, double now_s) { EnterMode(m, now_s, "pilot"); }

void AutopilotEndpoint::Receive(const std::uint8_t* data, std::size_t n, double now_s) {
  parser_.Push(data, n);
  Frame f;
  while (parser_.Next(&f)) Handle(f, now_s);
}

void AutopilotEndpoint::EndOfDatagram(double now_s) {
  parser_.EndOfDatagram();
  Frame f;
  while (parser_.Next(&f)) Handle(f, now_s);
}

void AutopilotEndpoint::Handle(const Frame& f, double now_s) {
  SetPositionTargetLocalNed sp;
  CommandLong cmd;
  StatusText text;
  if (Decode(f, &sp)) {
    OnSetpoint(sp, now_s);
  } else if (Decode(f, &cmd)) {
    OnCommand(f, cmd, now_s);
  } else if (Decode(f, &text)) {
    received_text_.assign(text.text.begin(), std::find(text.text.begin(), text.text.end(), '\0'));
  }
}

void AutopilotEndpoint::OnSetpoint(const SetPositionTargetLocalNed& m, double now_s) {
  const bool for_us = (m.target_system == 0 || m.target_system == config_.system_id) &&
                      (m.target_component == 0 || m.target_component == config_.component_id);
  if (!for_us) return;
  const bool position = !(m.type_mask & (mav::kIgnoreX | mav::kIgnoreY | mav::kIgnoreZ));
  const bool finite = std::isfinite(m.x) && std::isfinite(m.y) && std::isfinite(m.z) &&
                      ((m.type_mask & mav::kIgnoreYaw) || std::isfinite(m.yaw));
  if (m.coordinate_frame != mav::kFrameLocalNed || !position || !finite) {
    ++setpoints_refused_;  // this endpoint flies local NED positions only
    return;
  }
  ++setpoints_received_;
  if (now_s - last_setpoint_s_ > config_.offboard_timeout_s) stream_start_s_ = now_s;
  last_setpoint_s_ = now_s;
  target_ = m;
  if (mode_ == EndpointMode::kOffboard) Fly(m);  // PX4 and ArduPilot fly them only in OFFBOARD / GUIDED
}

void AutopilotEndpoint::Fly(const SetPositionTargetLocalNed& m) {
  PositionTarget t;
  t.position = NedToEnu(Eigen::Vector3d(m.x, m.y, m.z));
  t.yaw = (m.type_mask & mav::kIgnoreYaw) ? vehicle_->State().pose.yaw : NedYawToEnu(m.yaw);
  const bool velocity = !(m.type_mask & (mav::kIgnoreVx | mav::kIgnoreVy | mav::kIgnoreVz));
  if (velocity && std::isfinite(m.vx) && std::isfinite(m.vy) && std::isfinite(m.vz))
    t.velocity = NedToEnu(Eigen::Vector3d(m.vx, m.vy, m.vz));
  vehicle_->SetPositionTarget(t);
}

bool AutopilotEndpoint::ModeFromCommand(const CommandLong& c, EndpointMode* out) const {
  if (!(static_cast<int>(c.param1) & mav::kModeFlagCustomModeEnabled)) return false;
  const int p2 = static_cast<int>(c.param2), p3 = static_cast<int>(c.param3);
  struct Entry {
    int param2, param3;  // param3 -1: any
    EndpointMode mode;
  };
  static const Entry kPx4[] = {{px4::kMainOffboard, -1, EndpointMode::kOffboard},
                               {px4::kMainPosctl, -1, EndpointMode::kManual},
                               {px4::kMainAuto, px4::kAutoLoiter, EndpointMode::kHold},
                               {px4::kMainAuto, px4::kAutoLand, EndpointMode::kLand},
                               {px4::kMainAuto, px4::kAutoRtl, EndpointMode::kReturn}};
  static const Entry kCopter[] = {{copter::kGuided, -1, EndpointMode::kOffboard},
                                  {copter::kAltHold, -1, EndpointMode::kManual},
                                  {copter::kLoiter, -1, EndpointMode::kHold},
                                  {copter::kLand, -1, EndpointMode::kLand},
                                  {copter::kRtl, -1, EndpointMode::kReturn}};
  const bool is_px4 = config_.flavor == EndpointFlavor::kPx4;
  const Entry* begin = is_px4 ? std::begin(kPx4) : std::begin(kCopter);
  const Entry* end = is_px4 ? std::end(kPx4) : std::end(kCopter);
  for (const Entry* e = begin; e != end; ++e) {
    if (e->param2 == p2 && (e->param3 < 0 || e->param3 == p3)) {
      *out = e->mode;
      return true;
    }
  }
  return false;
}

void AutopilotEndpoint::Ack(const Frame& f, const CommandLong& c, std::uint8_t result) {
  CommandAck a;
  a.command = c.command;
  a.result = result;
  a.target_system = f.sysid;
  a.target_component = f.compid;
  if (!silent_) writer_.Write(a, &out_);
}

void AutopilotEndpoint::OnCommand(const Frame& f, const CommandLong& c, double now_s) {
  const bool for_us = (c.target_system == 0 || c.target_system == config_.system_id) &&
                      (c.target_component == 0 || c.target_component == config_.component_id);
  if (!for_us) return;
  ++commands_received_;
  if (c.command == mav::kCmdComponentArmDisarm) {
    armed_ = c.param1 > 0.5f;
    Say(mav::kSeverityInfo, armed_ ? "armed" : "disarmed");
    Ack(f, c, mav::kResultAccepted);
    return;
  }
  if (c.command != mav::kCmdDoSetMode) {
    Ack(f, c, mav::kResultUnsupported);
    return;
  }
  EndpointMode m;
  if (!ModeFromCommand(c, &m)) {
    Ack(f, c, mav::kResultUnsupported);
    return;
  }
  if (m == EndpointMode::kOffboard && config_.flavor == EndpointFlavor::kPx4 &&
      (now_s - last_setpoint_s_ > config_.offboard_timeout_s || now_s - stream_start_s_ < config_.offboard_stream_s)) {
    Say(mav::kSeverityWarning, "offboard refused: no set-points");
    Ack(f, c, mav::kResultTemporarilyRejected);
    return;
  }
  EnterMode(m, now_s, "commanded");
  if (m == EndpointMode::kOffboard && target_) Fly(*target_);  // the newest set-point at once
  Ack(f, c, mav::kResultAccepted);
}

void AutopilotEndpoint::Tick(double now_s) {
  if (!started_) {
    started_ = true;
    start_s_ = now_s;
    next_heartbeat_s_ = next_odometry_s_ = next_range_s_ = next_target_s_ = now_s;
    HoldHere();
  }
  // PX4's offboard loss: set-points stopped, hold where it is.
  if (config_.flavor == EndpointFlavor::kPx4 && mode_ == EndpointMode::kOffboard &&
      now_s - last_setpoint_s_ > config_.offboard_timeout_s) {
    ++offboard_timeouts_;
    EnterMode(EndpointMode::kHold, now_s, "offboard lost");
  }
  auto due = [now_s](double* next, double period) {
    if (now_s < *next) return false;
    *next += period;
    if (*next <= now_s) *next = now_s + period;
    return true;
  };
  const bool heartbeat = due(&next_heartbeat_s_, config_.heartbeat_period_s);
  const bool odometry = due(&next_odometry_s_, config_.odometry_period_s);
  const bool ranges = due(&next_range_s_, config_.rangefinder_period_s);
  const bool target = due(&next_target_s_, config_.target_period_s);
  if (silent_) return;
  const std::uint32_t ms = BootMs(now_s);
  if (heartbeat) {
    writer_.Write(CurrentHeartbeat(), &out_);
    SysStatus sys;
    sys.voltage_battery = static_cast<std::uint16_t>(std::lround(config_.battery_voltage_v * 1000));
    sys.battery_remaining = static_cast<std::int8_t>(config_.battery_remaining_pct);
    writer_.Write(sys, &out_);
  }
  if (odometry && !odometry_silent_) {
    const VehicleState s = vehicle_->State();
    const NedPose ned = ToNed(s.pose);
    const Eigen::Vector3d v_ned = EnuToNed(s.velocity);
    const Eigen::Vector3d w_frd = FluToFrd(s.angular_velocity);
    if (config_.flavor == EndpointFlavor::kPx4) {
      Odometry o;
      o.time_usec = static_cast<std::uint64_t>(std::max(0.0, (now_s - start_s_) * 1e6));
      o.frame_id = mav::kFrameLocalNed;
      o.child_frame_id = mav::kFrameBodyFrd;
      o.x = static_cast<float>(ned.position.x());
      o.y = static_cast<float>(ned.position.y());
      o.z = static_cast<float>(ned.position.z());
      const Eigen::Quaterniond q = NedFrdQuaternion({s.pose.roll, s.pose.pitch, s.pose.yaw});
      o.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
             static_cast<float>(q.z())};
      const Eigen::Vector3d v_body = q.toRotationMatrix().transpose() * v_ned;  // PX4: velocity in body FRD
      o.vx = static_cast<float>(v_body.x());
      o.vy = static_cast<float>(v_body.y());
      o.vz = static_cast<float>(v_body.z());
      o.rollspeed = static_cast<float>(w_frd.x());
      o.pitchspeed = static_cast<float>(w_frd.y());
      o.yawspeed = static_cast<float>(w_frd.z());
      o.pose_covariance[0] = std::numeric_limits<float>::quiet_NaN();
      o.velocity_covariance[0] = std::numeric_limits<float>::quiet_NaN();
      o.estimator_type = mav::kEstimatorUnknown;
      o.quality = 100;
      writer_.Write(o, &out_);
    } else {
      Attitude a;
      a.time_boot_ms = ms;
      a.roll = static_cast<float>(ned.attitude.roll);
      a.pitch = static_cast<float>(ned.attitude.pitch);
      a.yaw = static_cast<float>(ned.attitude.yaw);
      a.rollspeed = static_cast<float>(w_frd.x());
      a.pitchspeed = static_cast<float>(w_frd.y());
      a.yawspeed = static_cast<float>(w_frd.z());
      writer_.Write(a, &out_);
      LocalPositionNed p;
      p.time_boot_ms = ms;
      p.x = static_cast<float>(ned.position.x());
      p.y = static_cast<float>(ned.position.y());
      p.z = static_cast<float>(ned.position.z());
      p.vx = static_cast<float>(v_ned.x());
      p.vy = static_cast<float>(v_ned.y());
      p.vz = static_cast<float>(v_ned.z());
      writer_.Write(p, &out_);
    }
  }
  if (ranges) {
    const VehicleRanges r = vehicle_->Ranges();
    const auto min_cm = static_cast<std::uint16_t>(std::lround(config_.range_min_m * 100));
    const auto max_cm = static_cast<std::uint16_t>(std::lround(config_.range_max_m * 100));
    for (int i = 0; i < 2; ++i) {
      const double range = i == 0 ? r.lower : r.upper;
      DistanceSensor d;
      d.time_boot_ms = ms;
      d.min_distance = min_cm;
      d.max_distance = max_cm;
      d.current_distance = std::isfinite(range) ? static_cast<std::uint16_t>(std::clamp(
                                                      std::lround(range * 100), 0L, static_cast<long>(max_cm)))
                                                : static_cast<std::uint16_t>(max_cm + 1);  // no return
      d.type = mav::kDistanceSensorLaser;
      d.id = static_cast<std::uint8_t>(i);
      d.orientation = i == 0 ? mav::kSensorRotationPitch270 : mav::kSensorRotationPitch90;
      writer_.Write(d, &out_);
    }
  }
  if (target && mode_ == EndpointMode::kOffboard && target_) {
    PositionTargetLocalNed t;
    t.time_boot_ms = ms;
    t.coordinate_frame = mav::kFrameLocalNed;
    t.type_mask = target_->type_mask;
    t.x = target_->x;
    t.y = target_->y;
    t.z = target_->z;
    t.vx = target_->vx;
    t.vy = target_->vy;
    t.vz = target_->vz;
    t.yaw = target_->yaw;
    writer_.Write(t, &out_);
  }
}

void AutopilotEndpoint::TakeOutput(std::vector<std::uint8_t>* out) {
  out->insert(out->end(), out_.begin(), out_.end());
  out_.clear();
}

}  // namespace uavm::mavlink
