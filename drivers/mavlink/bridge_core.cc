// bridge_core.cc — Engine values <-> MAVLink messages, and the autopilot's state (see bridge_core.h).
#include "drivers/mavlink/bridge_core.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "drivers/mavlink/frames.h"
#include "engine/common/angles.h"

namespace uavm::mavlink {

const char* ToString(BridgeFault f) {
  switch (f) {
    case BridgeFault::kCrcError: return "crc_error";
    case BridgeFault::kTruncated: return "truncated_frame";
    case BridgeFault::kSequenceGap: return "sequence_gap";
    case BridgeFault::kUnsupportedFlags: return "unsupported_frame_flags";
    case BridgeFault::kNotFinite: return "not_finite";
    case BridgeFault::kBadValue: return "bad_value";
    case BridgeFault::kUnsupportedFrame: return "unsupported_mav_frame";
    case BridgeFault::kOutOfOrder: return "out_of_order";
    case BridgeFault::kHeartbeatLost: return "heartbeat_lost";
    case BridgeFault::kStaleOdometry: return "stale_odometry";
    case BridgeFault::kLeftControl: return "left_offboard";
    case BridgeFault::kCommandFailed: return "command_failed";
    case BridgeFault::kBadReference: return "bad_reference";
    case BridgeFault::kCount: break;
  }
  return "?";
}

const char* ToString(BridgeCondition c) {
  switch (c) {
    case BridgeCondition::kNoAutopilot: return "no_autopilot";
    case BridgeCondition::kHeartbeatLost: return "heartbeat_lost";
    case BridgeCondition::kStaleOdometry: return "stale_odometry";
    case BridgeCondition::kLeftControl: return "left_offboard";
    case BridgeCondition::kNotInControl: return "not_in_control";
    case BridgeCondition::kInControl: return "in_control";
  }
  return "?";
}

const char* ToString(CommandState::Phase p) {
  switch (p) {
    case CommandState::Phase::kNone: return "none";
    case CommandState::Phase::kPending: return "pending";
    case CommandState::Phase::kAccepted: return "accepted";
    case CommandState::Phase::kRejected: return "rejected";
    case CommandState::Phase::kNoAnswer: return "no_answer";
  }
  return "?";
}

std::int64_t BridgeFaultCounts::total() const {
  std::int64_t n = 0;
  for (std::int64_t c : count) n += c;
  return n;
}

std::string Validate(const BridgeConfig& c) {
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  if (c.system_id == 0) return "system_id must be 1..255";
  if (!in(c.setpoint_rate_hz, 20.0, 100.0)) return "setpoint_rate_hz must be in 20..100 Hz";
  if (!in(c.heartbeat_period_s, 0.2, 5.0)) return "heartbeat_period_s must be in 0.2..5 s";
  if (!in(c.heartbeat_timeout_s, 1.0, 30.0)) return "heartbeat_timeout_s must be in 1..30 s";
  if (!in(c.odometry_timeout_s, 0.05, 2.0)) return "odometry_timeout_s must be in 0.05..2 s";
  if (!in(c.obstacle_period_s, 0.02, 1.0)) return "obstacle_period_s must be in 0.02..1 s";
  if (!in(c.command_timeout_s, 0.1, 10.0)) return "command_timeout_s must be in 0.1..10 s";
  if (c.command_attempts < 1 || c.command_attempts > 10) return "command_attempts must be in 1..10";
  if (!in(c.odometry_pair_window_s, 0.0, 1.0)) return "odometry_pair_window_s must be in 0..1 s";
  return "";
}

bool SampleReference(const TrajectoryReference& ref, double t, Eigen::Vector3d* p, Eigen::Vector3d* v,
                     double* heading) {
  if (ref.size <= 0) return false;
  auto at = [&](int k) {
    const TrajectoryPoint& q = ref.points[std::clamp(k, 0, ref.size - 1)];
    return Eigen::Vector3d(q.x, q.y, q.z);
  };
  const double s = (ref.dt > 0 && std::isfinite(t)) ? std::max(0.0, t / ref.dt) : 0.0;
  const double fi = std::floor(s);
  if (fi + 1 >= ref.size) {
    *p = at(ref.size - 1);
    v->setZero();
    *heading = ref.back().heading;
    return true;
  }
  const int i = static_cast<int>(fi);
  const double f = s - fi;
  const Eigen::Vector3d a = at(i), b = at(i + 1);
  *p = a + f * (b - a);
  *v = (b - a) / ref.dt;
  const double ha = ref.points[i].heading, hb = ref.points[i + 1].heading;
  *heading = WrapAngle(ha + f * AngleDifference(hb, ha));
  return true;
}

ObstacleDistance ScanToObstacleDistance(const LaserScan& scan, std::uint64_t time_usec) {
  constexpr int kSectors = ObstacleDistance::kSectors;
  constexpr double kSectorDeg = 360.0 / kSectors;  // 5
  ObstacleDistance m;
  m.time_usec = time_usec;
  m.sensor_type = mav::kDistanceSensorLaser;
  m.increment = static_cast<std::uint8_t>(kSectorDeg);
  m.increment_f = static_cast<float>(kSectorDeg);
  m.angle_offset = 0.0f;
  m.frame = mav::kFrameBodyFrd;
  const double range_min = std::isfinite(scan.range_min) ? std::max(0.0, scan.range_min) : 0.0;
  const double range_max = std::isfinite(scan.range_max) ? scan.range_max : 655.33;
  const auto min_cm = static_cast<std::uint16_t>(std::clamp(std::lround(range_min * 100.0), 0L, 65532L));
  const auto max_cm = static_cast<std::uint16_t>(
      std::clamp(std::lround(range_max * 100.0), static_cast<long>(min_cm) + 1, 65533L));
  m.min_distance = min_cm;
  m.max_distance = max_cm;
  std::array<bool, kSectors> covered{};
  std::array<double, kSectors> nearest;
  nearest.fill(std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double bearing = scan.angle_min + scan.angle_increment * static_cast<double>(i);  // CCW from the nose
    if (!std::isfinite(bearing)) continue;
    double cw = std::fmod(-RadToDeg(bearing), 360.0);  // clockwise from the nose, [0, 360)
    if (cw < 0) cw += 360.0;
    const int s = static_cast<int>(std::floor((cw + kSectorDeg / 2) / kSectorDeg)) % kSectors;
    covered[s] = true;
    const double r = scan.ranges[i];
    if (std::isfinite(r) && r >= range_min && r <= range_max) nearest[s] = std::min(nearest[s], r);
  }
  for (int s = 0; s < kSectors; ++s) {
    if (!covered[s]) {
      m.distances[s] = 65535;  // UINT16_MAX: not covered by the sensor
    } else if (std::isfinite(nearest[s])) {
      m.distances[s] = static_cast<std::uint16_t>(
          std::clamp(std::lround(nearest[s] * 100.0), static_cast<long>(min_cm), static_cast<long>(max_cm)));
    } else {
      m.distances[s] = static_cast<std::uint16_t>(max_cm + 1);  // looked, nothing there
    }
  }
  return m;
}

double ClockMap::ToLocal(double remote_s, double arrival_s) {
  constexpr double kRestartS = 1.0;     // a stamp this far back: the other side restarted
  constexpr double kRelaxPerS = 1e-3;   // [s/s] the offset may grow by this (drift, a slower route)
  if (!valid_ || remote_s < last_remote_ - kRestartS) {
    offset_ = arrival_s - remote_s;
    valid_ = true;
  } else {
    offset_ += kRelaxPerS * std::max(0.0, arrival_s - last_arrival_);
    offset_ = std::min(offset_, arrival_s - remote_s);
  }
  last_remote_ = remote_s;
  last_arrival_ = arrival_s;
  return remote_s + offset_;
}

BridgeCore::BridgeCore(const BridgeConfig& config) : config_(config), writer_(config.system_id, config.component_id) {}

std::uint32_t BridgeCore::BootMs(double now_s) const {
  return static_cast<std::uint32_t>(std::max(0.0, (now_s - start_s_) * 1000.0));
}

void BridgeCore::Start(double now_s) {
  if (started_) return;
  started_ = true;
  start_s_ = now_s;
  next_heartbeat_s_ = now_s;
  next_setpoint_s_ = now_s;
}

void BridgeCore::Receive(const std::uint8_t* data, std::size_t n, double now_s) {
  Start(now_s);
  parser_.Push(data, n);
  Frame f;
  while (parser_.Next(&f)) Handle(f, now_s);
  SyncParserFaults();
}

void BridgeCore::EndOfDatagram(double now_s) {
  parser_.EndOfDatagram();
  Frame f;
  while (parser_.Next(&f)) Handle(f, now_s);
  SyncParserFaults();
}

void BridgeCore::SyncParserFaults() {
  const ParserStats& s = parser_.stats();
  faults_[BridgeFault::kCrcError] += static_cast<std::int64_t>(s.crc_errors - counted_.crc_errors);
  faults_[BridgeFault::kTruncated] += static_cast<std::int64_t>(s.truncated - counted_.truncated);
  faults_[BridgeFault::kSequenceGap] += static_cast<std::int64_t>(s.sequence_gaps - counted_.sequence_gaps);
  faults_[BridgeFault::kUnsupportedFlags] +=
      static_cast<std::int64_t>(s.unsupported_flags - counted_.unsupported_flags);
  counted_ = s;
}

void BridgeCore::Handle(const Frame& f, double now_s) {
  if (f.msgid == Heartbeat::kId) {
    OnHeartbeat(f, now_s);
    return;
  }
  if (!heartbeat_seen_) return;  // who the autopilot is, its heartbeat says
  if (f.sysid != ap_sysid_) {
    ++other_systems_;
    return;
  }
  const bool from_autopilot = f.compid == ap_compid_;
  Odometry odom;
  LocalPositionNed lpn;
  Attitude att;
  DistanceSensor ds;
  CommandAck ack;
  StatusText text;
  PositionTargetLocalNed target;
  SysStatus sys;
  if (from_autopilot && Decode(f, &odom)) {
    OnOdometry(odom, now_s);
  } else if (from_autopilot && Decode(f, &lpn)) {
    OnLocalPosition(lpn, now_s);
  } else if (from_autopilot && Decode(f, &att)) {
    OnAttitude(att, now_s);
  } else if (from_autopilot && Decode(f, &ack)) {
    OnCommandAck(ack);
  } else if (from_autopilot && Decode(f, &target)) {
    autopilot_target_ = target;
  } else if (from_autopilot && Decode(f, &sys)) {
    battery_v_ = sys.voltage_battery == 65535 ? -1.0 : sys.voltage_battery * 1e-3;
    battery_pct_ = sys.battery_remaining;
  } else if (Decode(f, &ds)) {  // rangefinders may be components of their own
    OnDistanceSensor(ds, now_s);
  } else if (Decode(f, &text)) {
    const auto end = std::find(text.text.begin(), text.text.end(), '\0');
    statustext_.assign(text.text.begin(), end);
    statustext_severity_ = text.severity;
  }
}

void BridgeCore::OnHeartbeat(const Frame& f, double now_s) {
  Heartbeat hb;
  Decode(f, &hb);
  if (hb.autopilot == mav::kAutopilotInvalid || hb.type == mav::kTypeGcs) return;  // a GCS, a companion
  if (config_.autopilot_system_id != 0 && f.sysid != config_.autopilot_system_id) {
    ++other_systems_;
    return;
  }
  if (config_.autopilot_component_id != 0 && f.compid != config_.autopilot_component_id) return;
  if (!heartbeat_seen_) {
    heartbeat_seen_ = true;
    ap_sysid_ = f.sysid;
    ap_compid_ = f.compid;
  } else if (f.sysid != ap_sysid_ || f.compid != ap_compid_) {
    ++other_systems_;
    return;
  }
  last_heartbeat_s_ = now_s;
  heartbeat_lost_ = false;
  mode_ = DecodeMode(hb);
  const bool control = mode_.in_control && mode_.armed;
  if (was_in_control_ && !control) {
    left_control_ = true;
    ++faults_[BridgeFault::kLeftControl];
  }
  was_in_control_ = control;
}

namespace {
bool AllFinite(std::initializer_list<float> v) {
  for (float x : v)
    if (!std::isfinite(x)) return false;
  return true;
}
}  // namespace

void BridgeCore::OnOdometry(const Odometry& m, double now_s) {
  if (!AllFinite({m.x, m.y, m.z, m.q[0], m.q[1], m.q[2], m.q[3], m.vx, m.vy, m.vz, m.rollspeed, m.pitchspeed,
                  m.yawspeed})) {
    ++faults_[BridgeFault::kNotFinite];
    return;
  }
  const Eigen::Quaterniond q(m.q[0], m.q[1], m.q[2], m.q[3]);
  if (std::abs(q.norm() - 1.0) > 0.1) {
    ++faults_[BridgeFault::kBadValue];
    return;
  }
  // The pose's frame: local NED, or local FRD (a world frame whose x is the heading at
  // start instead of north; converted the same way, the engine's world turns with it).
  if (m.frame_id != mav::kFrameLocalNed && m.frame_id != mav::kFrameLocalFrd) {
    ++faults_[BridgeFault::kUnsupportedFrame];
    return;
  }
  const Eigen::Matrix3d r_world_body = q.normalized().toRotationMatrix();  // FRD -> NED
  Eigen::Vector3d v_ned(m.vx, m.vy, m.vz);
  if (m.child_frame_id == mav::kFrameBodyFrd) {
    v_ned = r_world_body * v_ned;  // PX4 sends the velocity in the body frame
  } else if (m.child_frame_id != mav::kFrameLocalNed && m.child_frame_id != mav::kFrameBodyNed &&
             m.child_frame_id != mav::kFrameLocalFrd) {
    ++faults_[BridgeFault::kUnsupportedFrame];
    return;
  }
  if (have_odometry_time_ && m.time_usec < last_odometry_us_) {
    if (last_odometry_us_ - m.time_usec < 1000000) {  // a reboot sends stamps far back: accepted
      ++faults_[BridgeFault::kOutOfOrder];
      return;
    }
  }
  have_odometry_time_ = true;
  last_odometry_us_ = m.time_usec;
  last_odometry_msg_s_ = now_s;
  OdometrySample s;
  s.received_s = now_s;
  s.autopilot_time_us = m.time_usec;
  s.time_s = odom_clock_.ToLocal(static_cast<double>(m.time_usec) * 1e-6, now_s);
  s.pose.position = NedToEnu(Eigen::Vector3d(m.x, m.y, m.z));
  const EulerAngles e = EnuFluFromNedFrdQuaternion(q);
  s.pose.roll = e.roll;
  s.pose.pitch = e.pitch;
  s.pose.yaw = e.yaw;
  s.velocity = NedToEnu(v_ned);
  s.angular_velocity = FrdToFlu(Eigen::Vector3d(m.rollspeed, m.pitchspeed, m.yawspeed));
  s.from_odometry = true;
  s.reset_counter = m.reset_counter;
  Deliver(s);
}

void BridgeCore::OnAttitude(const Attitude& m, double) {
  if (!AllFinite({m.roll, m.pitch, m.yaw, m.rollspeed, m.pitchspeed, m.yawspeed})) {
    ++faults_[BridgeFault::kNotFinite];
    return;
  }
  if (have_attitude_time_ && m.time_boot_ms < last_attitude_ms_ && last_attitude_ms_ - m.time_boot_ms < 1000) {
    ++faults_[BridgeFault::kOutOfOrder];
    return;
  }
  have_attitude_time_ = true;
  last_attitude_ms_ = m.time_boot_ms;
  attitude_ = m;
}

void BridgeCore::OnLocalPosition(const LocalPositionNed& m, double now_s) {
  if (!AllFinite({m.x, m.y, m.z, m.vx, m.vy, m.vz})) {
    ++faults_[BridgeFault::kNotFinite];
    return;
  }
  if (have_position_time_ && m.time_boot_ms < last_position_ms_ && last_position_ms_ - m.time_boot_ms < 1000) {
    ++faults_[BridgeFault::kOutOfOrder];
    return;
  }
  have_position_time_ = true;
  last_position_ms_ = m.time_boot_ms;
  if (now_s - last_odometry_msg_s_ < 1.0) return;  // ODOMETRY flows: it has both in one message
  if (!attitude_) return;
  const double gap_s = std::abs(static_cast<double>(m.time_boot_ms) - static_cast<double>(attitude_->time_boot_ms)) *
                       1e-3;
  if (gap_s > config_.odometry_pair_window_s) return;
  OdometrySample s;
  s.received_s = now_s;
  s.autopilot_time_us = static_cast<std::uint64_t>(m.time_boot_ms) * 1000;
  s.time_s = boot_clock_.ToLocal(m.time_boot_ms * 1e-3, now_s);
  s.pose.position = NedToEnu(Eigen::Vector3d(m.x, m.y, m.z));
  const EulerAngles e = NedFrdToEnuFlu({attitude_->roll, attitude_->pitch, attitude_->yaw});
  s.pose.roll = e.roll;
  s.pose.pitch = e.pitch;
  s.pose.yaw = e.yaw;
  s.velocity = NedToEnu(Eigen::Vector3d(m.vx, m.vy, m.vz));
  s.angular_velocity = FrdToFlu(Eigen::Vector3d(attitude_->rollspeed, attitude_->pitchspeed, attitude_->yawspeed));
  s.from_odometry = false;
  Deliver(s);
}

void BridgeCore::Deliver(const OdometrySample& s) {
  pending_odometry_ = s;
  last_odometry_ = s;
  odometry_stale_ = false;
}

void BridgeCore::OnDistanceSensor(const DistanceSensor& m, double now_s) {
  const bool down = m.orientation == mav::kSensorRotationPitch270;
  const bool up = m.orientation == mav::kSensorRotationPitch90;
  if (!down && !up) return;  // other directions: not the altitude filter's
  if (m.max_distance != 0 && m.min_distance > m.max_distance) {
    ++faults_[BridgeFault::kBadValue];
    return;
  }
  std::uint32_t& last_ms = down ? last_lower_ms_ : last_upper_ms_;
  std::optional<RangeReading>& slot = down ? rangefinders_.lower : rangefinders_.upper;
  bool& seen = down ? have_lower_time_ : have_upper_time_;
  if (seen && m.time_boot_ms < last_ms && last_ms - m.time_boot_ms < 1000) {
    ++faults_[BridgeFault::kOutOfOrder];
    return;
  }
  seen = true;
  RangeReading r;
  r.time_s = boot_clock_.ToLocal(m.time_boot_ms * 1e-3, now_s);
  const bool below = m.current_distance < m.min_distance;
  const bool beyond = m.max_distance != 0 && m.current_distance > m.max_distance;
  r.range_m = (m.current_distance == 65535 || below || beyond) ? std::numeric_limits<double>::quiet_NaN()
                                                               : m.current_distance * 0.01;
  last_ms = m.time_boot_ms;
  slot = r;
}

void BridgeCore::OnCommandAck(const CommandAck& m) {
  if (command_.phase != CommandState::Phase::kPending || m.command != command_.command) return;
  if (m.target_system != 0 && m.target_system != config_.system_id) return;  // someone else's
  command_.result = m.result;
  if (m.result == mav::kResultInProgress) return;  // keep waiting
  if (m.result == mav::kResultAccepted) {
    command_.phase = CommandState::Phase::kAccepted;
  } else {
    command_.phase = CommandState::Phase::kRejected;
    ++faults_[BridgeFault::kCommandFailed];
  }
}

bool BridgeCore::SetReference(const TrajectoryReference& ref, double now_s) {
  bool ok = ref.size > 0 && ref.size <= TrajectoryReference::kMaxPoints && std::isfinite(ref.dt) && ref.dt > 0;
  for (int i = 0; ok && i < ref.size; ++i) {
    const TrajectoryPoint& p = ref.points[i];
    ok = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.heading);
  }
  if (!ok) {
    ++faults_[BridgeFault::kBadReference];
    return false;
  }
  reference_ = ref;
  reference_s_ = now_s;
  have_reference_ = true;
  if (config_.setpoint_at_once) next_setpoint_s_ = now_s;  // the stream restarts from it
  return true;
}

void BridgeCore::ClearReference() { have_reference_ = false; }

void BridgeCore::ShareScan(const LaserScan& scan, double now_s) {
  if (!heartbeat_seen_ || now_s - last_obstacle_s_ < config_.obstacle_period_s) return;
  if (scan.ranges.empty() || !std::isfinite(scan.angle_min) || !std::isfinite(scan.angle_increment) ||
      scan.angle_increment <= 0)
    return;
  last_obstacle_s_ = now_s;
  const ObstacleDistance m =
      ScanToObstacleDistance(scan, static_cast<std::uint64_t>(std::max(0.0, (now_s - start_s_) * 1e6)));
  writer_.Write(m, &out_);
  ++obstacles_sent_;
}

void BridgeCore::SendSetpoint(double now_s) {
  Eigen::Vector3d p, v;
  double heading = 0.0;
  if (!SampleReference(reference_, now_s - reference_s_, &p, &v, &heading)) return;
  const Eigen::Vector3d p_ned = EnuToNed(p), v_ned = EnuToNed(v);
  SetPositionTargetLocalNed m;
  m.time_boot_ms = BootMs(now_s);
  m.target_system = ap_sysid_;
  m.target_component = ap_compid_;
  m.coordinate_frame = mav::kFrameLocalNed;
  m.type_mask = mav::kIgnoreAx | mav::kIgnoreAy | mav::kIgnoreAz | mav::kIgnoreYawRate;
  if (!config_.velocity_feedforward) m.type_mask |= mav::kIgnoreVx | mav::kIgnoreVy | mav::kIgnoreVz;
  m.x = static_cast<float>(p_ned.x());
  m.y = static_cast<float>(p_ned.y());
  m.z = static_cast<float>(p_ned.z());
  if (config_.velocity_feedforward) {
    m.vx = static_cast<float>(v_ned.x());
    m.vy = static_cast<float>(v_ned.y());
    m.vz = static_cast<float>(v_ned.z());
  }
  m.yaw = static_cast<float>(EnuYawToNed(heading));
  writer_.Write(m, &out_);
  ++setpoints_sent_;
  if (now_s - last_setpoint_s_ > 0.5) stream_start_s_ = now_s;  // a new stream
  last_setpoint_s_ = now_s;
}

bool BridgeCore::HeartbeatAlive(double now_s) const {
  return heartbeat_seen_ && now_s - last_heartbeat_s_ <= config_.heartbeat_timeout_s;
}

bool BridgeCore::OdometryFresh(double now_s) const {
  return last_odometry_ && now_s - last_odometry_->received_s <= config_.odometry_timeout_s;
}

void BridgeCore::Tick(double now_s) {
  Start(now_s);
  if (now_s >= next_heartbeat_s_) {
    Heartbeat hb;
    hb.type = mav::kTypeOnboardController;
    hb.autopilot = mav::kAutopilotInvalid;
    hb.system_status = mav::kStateActive;
    writer_.Write(hb, &out_);
    ++heartbeats_sent_;
    next_heartbeat_s_ += config_.heartbeat_period_s;
    if (next_heartbeat_s_ <= now_s) next_heartbeat_s_ = now_s + config_.heartbeat_period_s;
  }
  if (heartbeat_seen_ && !heartbeat_lost_ && !HeartbeatAlive(now_s)) {
    heartbeat_lost_ = true;
    mode_.in_control = false;  // unknown now; was_in_control_ remembers what it was
    ++faults_[BridgeFault::kHeartbeatLost];
  }
  if (!odometry_stale_ && !OdometryFresh(now_s)) {
    odometry_stale_ = true;
    ++faults_[BridgeFault::kStaleOdometry];
  }
  const double period = 1.0 / config_.setpoint_rate_hz;
  if (have_reference_ && heartbeat_seen_ && now_s >= next_setpoint_s_) {
    SendSetpoint(now_s);
    next_setpoint_s_ += period;
    if (next_setpoint_s_ <= now_s) next_setpoint_s_ = now_s + period;  // fell behind: no burst
  }
  if (command_.phase == CommandState::Phase::kPending && now_s - command_sent_s_ >= config_.command_timeout_s) {
    if (command_.attempts < config_.command_attempts) {
      SendCommand(now_s);
    } else {
      command_.phase = CommandState::Phase::kNoAnswer;
      ++faults_[BridgeFault::kCommandFailed];
    }
  }
}

void BridgeCore::SendCommand(double now_s) {
  command_msg_.confirmation = static_cast<std::uint8_t>(std::min(command_.attempts, 255));
  writer_.Write(command_msg_, &out_);
  ++command_.attempts;
  command_sent_s_ = now_s;
}

bool BridgeCore::StartCommand(const CommandLong& c, const std::string& what, double now_s) {
  command_msg_ = c;
  command_msg_.target_system = ap_sysid_;
  command_msg_.target_component = ap_compid_;
  command_ = CommandState();
  command_.phase = CommandState::Phase::kPending;
  command_.command = c.command;
  command_.what = what;
  SendCommand(now_s);
  return true;
}

bool BridgeCore::Request(ModeRequest request, double now_s, std::string* why) {
  if (!HeartbeatAlive(now_s)) {
    *why = heartbeat_seen_ ? "the autopilot's heartbeat is lost" : "no autopilot heard yet";
    return false;
  }
  CommandLong c;
  if (!ModeCommand(mode_.kind, request, &c)) {
    *why = std::string("no ") + ToString(request) + " mode known for a " + ToString(mode_.kind) + " autopilot";
    return false;
  }
  // PX4 switches to OFFBOARD only after the set-points have streamed for more than a second.
  if (request == ModeRequest::kInControl && mode_.kind == AutopilotKind::kPx4 &&
      (!have_reference_ || now_s - last_setpoint_s_ > 0.5 || now_s - stream_start_s_ < 1.0)) {
    *why = "PX4 enters OFFBOARD only after set-points have streamed for a second: send a reference (hover) first";
    return false;
  }
  if (request == ModeRequest::kInControl) left_control_ = false;
  return StartCommand(c, ToString(request), now_s);
}

bool BridgeCore::RequestArm(bool arm, double now_s, std::string* why) {
  if (!HeartbeatAlive(now_s)) {
    *why = heartbeat_seen_ ? "the autopilot's heartbeat is lost" : "no autopilot heard yet";
    return false;
  }
  return StartCommand(ArmCommand(arm), arm ? "arm" : "disarm", now_s);
}

void BridgeCore::SendStatusText(std::uint8_t severity, const std::string& text) {
  StatusText m;
  m.severity = severity;
  std::memcpy(m.text.data(), text.data(), std::min(text.size(), m.text.size()));
  writer_.Write(m, &out_);
}

std::optional<OdometrySample> BridgeCore::TakeOdometry() {
  std::optional<OdometrySample> s;
  s.swap(pending_odometry_);
  return s;
}

Rangefinders BridgeCore::TakeRangefinders() {
  Rangefinders r = rangefinders_;
  rangefinders_ = Rangefinders();
  return r;
}

BridgeCondition BridgeCore::Condition(double now_s) const {
  if (!heartbeat_seen_) return BridgeCondition::kNoAutopilot;
  if (!HeartbeatAlive(now_s)) return BridgeCondition::kHeartbeatLost;
  if (!OdometryFresh(now_s)) return BridgeCondition::kStaleOdometry;
  if (left_control_) return BridgeCondition::kLeftControl;
  if (!(mode_.in_control && mode_.armed)) return BridgeCondition::kNotInControl;
  return BridgeCondition::kInControl;
}

BridgeStatus BridgeCore::Status(double now_s) const {
  BridgeStatus s;
  s.condition = Condition(now_s);
  s.heartbeat_seen = heartbeat_seen_;
  s.heartbeat_age_s = heartbeat_seen_ ? now_s - last_heartbeat_s_ : -1.0;
  s.mode = mode_;
  if (!HeartbeatAlive(now_s)) s.mode.in_control = false;
  s.autopilot_system_id = ap_sysid_;
  s.autopilot_component_id = ap_compid_;
  s.odometry_fresh = OdometryFresh(now_s);
  s.odometry_age_s = last_odometry_ ? now_s - last_odometry_->received_s : -1.0;
  s.left_control = left_control_;
  s.last_command = command_;
  s.battery_voltage_v = battery_v_;
  s.battery_remaining_pct = battery_pct_;
  s.last_statustext = statustext_;
  s.last_statustext_severity = statustext_severity_;
  s.setpoints_sent = setpoints_sent_;
  s.obstacle_messages_sent = obstacles_sent_;
  s.heartbeats_sent = heartbeats_sent_;
  s.messages_from_other_systems = other_systems_;
  s.link = parser_.stats();
  s.faults = faults_;
  return s;
}

void BridgeCore::TakeOutput(std::vector<std::uint8_t>* out) {
  out->insert(out->end(), out_.begin(), out_.end());
  out_.clear();
}

}  // namespace uavm::mavlink
