// bridge_core.h — The MAVLink bridge between the engine and an autopilot, without I/O.
//
// It turns the engine's values into MAVLink and the autopilot's MAVLink into the engine's
// values, on a clock the caller gives (seconds, monotonic): nothing here reads a clock,
// sleeps or touches a socket, so the runtime decides when it ticks and the tests run it on
// a simulated clock. Bytes come in through Receive() and go out through TakeOutput(); a
// transport (transport.h) or BridgeLink (link.h) carries them.
//
// Engine -> autopilot:
//   - the trajectory reference, sampled at the stream rate (>= 20 Hz) on the caller's
//     clock (point 0 at the time it was set, linear in between, the last point held: as
//     the MRS tracker and the simulator fly it), as SET_POSITION_TARGET_LOCAL_NED in NED:
//     position + yaw (+ the velocity of the segment when velocity_feedforward is on);
//   - the LiDAR scan (UAV frame, the engine's convention) as OBSTACLE_DISTANCE: 72 sectors
//     of 5 deg, clockwise from the nose (frame BODY_FRD, angle_offset 0: element i is
//     centred i*5 deg to the right of forward), the nearest return of the sector in cm;
//   - our HEARTBEAT at 1 Hz (MAV_TYPE_ONBOARD_CONTROLLER), the operator's requests
//     (offboard/guided, hold, land, return, arm, disarm) as COMMAND_LONG, retried until
//     acknowledged; never sent unless asked for.
// Autopilot -> engine:
//   - pose and velocity from ODOMETRY (preferred) or LOCAL_POSITION_NED + ATTITUDE, in the
//     engine's ENU/FLU with time stamps mapped onto the caller's clock;
//   - rangefinders from DISTANCE_SENSOR, orientation 25 (down) and 24 (up);
//   - the mode and arming from its HEARTBEAT (PX4, ArduPilot Copter: modes.h), its
//     STATUSTEXT, COMMAND_ACK and the battery from SYS_STATUS;
//   - conditions the runtime acts on (Condition()): no autopilot yet, heartbeat lost
//     (> 3 s: hold), odometry stale (> 0.2 s: failsafe as on LCM), the autopilot left
//     offboard/guided (latched: the mission pauses and never fights the pilot), not in
//     control (not offboard/guided or not armed), in control.
// Every input is checked (finite, frames it knows, time stamps in order); what fails is
// dropped and counted by name (BridgeFault), as drivers/lcm does for its inputs.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "drivers/mavlink/framing.h"
#include "drivers/mavlink/messages.h"
#include "drivers/mavlink/modes.h"
#include "engine/common/pose.h"
#include "engine/perception/laser_scan.h"
#include "engine/planning/trajectory.h"

namespace uavm::mavlink {

struct BridgeConfig {
  std::uint8_t system_id = 1;         // ours: a companion computer shares its autopilot's system id
  std::uint8_t component_id = mav::kCompOnboardComputer;  // 191
  std::uint8_t autopilot_system_id = 0;     // 0: the first autopilot heard (1..255 to insist on one)
  std::uint8_t autopilot_component_id = mav::kCompAutopilot1;  // 1
  double setpoint_rate_hz = 20.0;     // [Hz] 20..100: PX4 needs > 2 Hz, leaves offboard after COM_OF_LOSS_T
  bool velocity_feedforward = false;  // also send the reference's segment velocity (otherwise position + yaw)
  bool setpoint_at_once = false;      // a new reference's first set-point goes at the next Tick, not on the stream's grid (MavlinkDriver: on)
  double heartbeat_period_s = 1.0;    // [s] 0.2..5: our heartbeat
  double heartbeat_timeout_s = 3.0;   // [s] 1..30: the autopilot's heartbeat is lost after this silence
  double odometry_timeout_s = 0.2;    // [s] 0.05..2: odometry older than this is stale (failsafe)
  double obstacle_period_s = 0.1;     // [s] 0.02..1: at most one OBSTACLE_DISTANCE per period
  double command_timeout_s = 1.0;     // [s] 0.1..10: a command without COMMAND_ACK is sent again
  int command_attempts = 3;           // 1..10: sends of a command before it counts as unanswered
  double odometry_pair_window_s = 0.1;  // [s] 0..1: LOCAL_POSITION_NED and ATTITUDE this close belong together
};
// An error naming the parameter, or empty when the configuration is usable.
std::string Validate(const BridgeConfig& c);

enum class BridgeFault : int {
  kCrcError = 0,        // a frame's checksum failed (corrupt bytes, or another CRC_EXTRA)
  kTruncated,           // a frame cut off (datagram end) or a MAVLink 1 payload too short
  kSequenceGap,         // frames lost on the way (by sequence number)
  kUnsupportedFlags,    // signed frames / unknown incompatibility flags
  kNotFinite,           // NaN or inf in a pose, velocity, quaternion
  kBadValue,            // a quaternion far from unit length, a distance limit pair upside down
  kUnsupportedFrame,    // ODOMETRY in a MAV_FRAME we do not convert
  kOutOfOrder,          // a time stamp earlier than the previous one of its message
  kHeartbeatLost,       // the autopilot went silent (once per silence)
  kStaleOdometry,       // odometry went stale (once per staleness)
  kLeftControl,         // the autopilot left OFFBOARD/GUIDED while we were in control
  kCommandFailed,       // a request refused by the autopilot or never acknowledged
  kBadReference,        // a trajectory reference with non-finite points, refused
  kCount
};
const char* ToString(BridgeFault f);

struct BridgeFaultCounts {
  std::array<std::int64_t, static_cast<int>(BridgeFault::kCount)> count{};
  std::int64_t& operator[](BridgeFault f) { return count[static_cast<int>(f)]; }
  std::int64_t operator[](BridgeFault f) const { return count[static_cast<int>(f)]; }
  std::int64_t total() const;
};

struct OdometrySample {
  double time_s = 0.0;       // the autopilot's time stamp on the caller's clock
  double received_s = 0.0;   // when it arrived
  std::uint64_t autopilot_time_us = 0;
  Pose pose;                                               // ENU world, FLU body
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // [m/s] ENU world
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // [rad/s] body FLU
  bool from_odometry = true; // ODOMETRY, or LOCAL_POSITION_NED + ATTITUDE
  int reset_counter = 0;     // ODOMETRY's: changes when the estimate jumped
};

struct RangeReading {
  double range_m = 0.0;  // [m], NaN = no return (beyond the sensor's limits)
  double time_s = 0.0;   // on the caller's clock
};
struct Rangefinders {
  std::optional<RangeReading> lower, upper;  // the newest since the last TakeRangefinders()
};

// What the runtime acts on, most severe first.
enum class BridgeCondition {
  kNoAutopilot,    // no heartbeat yet: nothing to fly
  kHeartbeatLost,  // the mission holds; the status says so
  kStaleOdometry,  // failsafe hover, as on LCM
  kLeftControl,    // the autopilot left offboard/guided: the mission pauses (latched)
  kNotInControl,   // not (yet) in offboard/guided, or disarmed: the references go nowhere
  kInControl,      // our set-points are flown
};
const char* ToString(BridgeCondition c);

struct CommandState {
  enum class Phase { kNone, kPending, kAccepted, kRejected, kNoAnswer } phase = Phase::kNone;
  std::uint16_t command = 0;   // MAV_CMD
  std::string what;            // "offboard/guided", "arm", ...
  std::uint8_t result = 0;     // MAV_RESULT of the answer
  int attempts = 0;
};
const char* ToString(CommandState::Phase p);

struct BridgeStatus {
  BridgeCondition condition = BridgeCondition::kNoAutopilot;
  bool heartbeat_seen = false;
  double heartbeat_age_s = -1.0;  // -1 before the first
  FlightMode mode;                // from the last heartbeat (not in control when lost)
  std::uint8_t autopilot_system_id = 0, autopilot_component_id = 0;
  bool odometry_fresh = false;
  double odometry_age_s = -1.0;
  bool left_control = false;      // latched until Request(kInControl) or ClearLeftControl()
  CommandState last_command;
  double battery_voltage_v = -1.0;  // SYS_STATUS; -1 unknown
  int battery_remaining_pct = -1;   // SYS_STATUS; -1 unknown
  std::string last_statustext;    // the autopilot's newest STATUSTEXT
  std::uint8_t last_statustext_severity = 0;
  std::uint64_t setpoints_sent = 0, obstacle_messages_sent = 0, heartbeats_sent = 0;
  std::uint64_t messages_from_other_systems = 0;
  ParserStats link;
  BridgeFaultCounts faults;
};

// The reference at `t` seconds after it was set: position [m], segment velocity [m/s] and
// heading [rad], interpolated linearly, the last point held. False for an empty reference.
bool SampleReference(const TrajectoryReference& ref, double t, Eigen::Vector3d* position, Eigen::Vector3d* velocity,
                     double* heading);

// A scan in the UAV frame (bearings counter-clockwise from the nose, +inf = no return) as
// OBSTACLE_DISTANCE (see the header comment). Sectors without any beam are 65535 (not
// covered), sectors whose beams all had no return are max_distance + 1.
ObstacleDistance ScanToObstacleDistance(const LaserScan& scan, std::uint64_t time_usec);

// Maps another clock's time stamps onto ours: the offset is the smallest (arrival -
// stamp) seen, i.e. the least-delayed message, relaxed slowly to follow drift; a stamp
// going back by more than `restart_s` (a reboot) starts over.
class ClockMap {
 public:
  double ToLocal(double remote_s, double arrival_s);
  void Reset() { valid_ = false; }

 private:
  bool valid_ = false;
  double offset_ = 0.0, last_remote_ = 0.0, last_arrival_ = 0.0;
};

class BridgeCore {
 public:
  explicit BridgeCore(const BridgeConfig& config = {});

  // Bytes from the autopilot, as they came; EndOfDatagram after each UDP datagram.
  void Receive(const std::uint8_t* data, std::size_t n, double now_s);
  void EndOfDatagram(double now_s);

  // The engine's newest command. False (and counted) for an empty reference or one with
  // non-finite points: the previous reference stays.
  bool SetReference(const TrajectoryReference& ref, double now_s);
  void ClearReference();  // stop streaming set-points
  // The newest LiDAR scan, in the UAV frame; shared as OBSTACLE_DISTANCE (rate-limited).
  void ShareScan(const LaserScan& scan, double now_s);

  // Streams set-points, heartbeats, retries commands, updates the conditions.
  void Tick(double now_s);

  // The operator's explicit requests (never made by the bridge itself). False with a
  // reason when it cannot be sent now (no autopilot, an unknown kind of autopilot, PX4
  // without a second of set-points streamed to switch to).
  bool Request(ModeRequest request, double now_s, std::string* why);
  bool RequestArm(bool arm, double now_s, std::string* why);
  void ClearLeftControl() { left_control_ = false; }
  // A line for the ground station (STATUSTEXT), cut to 50 characters.
  void SendStatusText(std::uint8_t severity, const std::string& text);

  std::optional<OdometrySample> TakeOdometry();
  const std::optional<OdometrySample>& last_odometry() const { return last_odometry_; }
  Rangefinders TakeRangefinders();
  BridgeStatus Status(double now_s) const;
  BridgeCondition Condition(double now_s) const;
  // The set-point the autopilot says it is flying (POSITION_TARGET_LOCAL_NED), if any.
  const std::optional<PositionTargetLocalNed>& autopilot_target() const { return autopilot_target_; }

  // Bytes to send, appended since the last call.
  void TakeOutput(std::vector<std::uint8_t>* out);
  const BridgeConfig& config() const { return config_; }

 private:
  void Start(double now_s);
  void Handle(const Frame& f, double now_s);
  void OnHeartbeat(const Frame& f, double now_s);
  void OnOdometry(const Odometry& m, double now_s);
  void OnLocalPosition(const LocalPositionNed& m, double now_s);
  void OnAttitude(const Attitude& m, double now_s);
  void OnDistanceSensor(const DistanceSensor& m, double now_s);
  void OnCommandAck(const CommandAck& m);
  void Deliver(const OdometrySample& s);
  void SendSetpoint(double now_s);
  void SendCommand(double now_s);
  bool StartCommand(const CommandLong& c, const std::string& what, double now_s);
  bool HeartbeatAlive(double now_s) const;
  bool OdometryFresh(double now_s) const;
  std::uint32_t BootMs(double now_s) const;
  void SyncParserFaults();

  BridgeConfig config_;
  FrameWriter writer_;
  FrameParser parser_;
  std::vector<std::uint8_t> out_;
  double start_s_ = 0.0;
  bool started_ = false;

  // The autopilot.
  bool heartbeat_seen_ = false;
  double last_heartbeat_s_ = 0.0;
  bool heartbeat_lost_ = false;
  std::uint8_t ap_sysid_ = 0, ap_compid_ = 0;
  FlightMode mode_;
  bool was_in_control_ = false;
  bool left_control_ = false;
  std::string statustext_;
  std::uint8_t statustext_severity_ = 0;
  std::optional<PositionTargetLocalNed> autopilot_target_;
  std::uint64_t other_systems_ = 0;
  double battery_v_ = -1.0;
  int battery_pct_ = -1;

  // Odometry.
  ClockMap odom_clock_, boot_clock_;
  std::optional<OdometrySample> pending_odometry_, last_odometry_;
  bool have_odometry_time_ = false;
  std::uint64_t last_odometry_us_ = 0;
  double last_odometry_msg_s_ = -1e9;  // when the last ODOMETRY was accepted (pairs yield to it)
  std::optional<Attitude> attitude_;
  std::uint32_t last_attitude_ms_ = 0, last_position_ms_ = 0;
  bool have_attitude_time_ = false, have_position_time_ = false;
  bool odometry_stale_ = true;
  Rangefinders rangefinders_;
  std::uint32_t last_lower_ms_ = 0, last_upper_ms_ = 0;
  bool have_lower_time_ = false, have_upper_time_ = false;

  // Set-points and scans.
  bool have_reference_ = false;
  TrajectoryReference reference_;
  double reference_s_ = 0.0;
  double next_setpoint_s_ = 0.0, last_setpoint_s_ = -1e9, stream_start_s_ = 0.0;
  double next_heartbeat_s_ = 0.0;
  double last_obstacle_s_ = -1e9;
  std::uint64_t setpoints_sent_ = 0, obstacles_sent_ = 0, heartbeats_sent_ = 0;

  // Commands.
  CommandState command_;
  CommandLong command_msg_;
  double command_sent_s_ = 0.0;

  BridgeFaultCounts faults_;
  ParserStats counted_;  // parser counts already turned into faults
};

}  // namespace uavm::mavlink
