// autopilot_endpoint.h — A PX4-like autopilot at the other end of the MAVLink link.
//
// The simulator flies behind it (`uavm sim --autopilot mavlink`) and the tests fly the
// bridge against it, so the bridge meets an autopilot's behaviour and not only its bytes:
// heartbeats at 1 Hz with its mode and arming in PX4's (or ArduPilot Copter's) encoding
// (and SYS_STATUS with a battery);
// ODOMETRY at 50 Hz (PX4: local NED, velocity in body FRD) or LOCAL_POSITION_NED +
// ATTITUDE (ArduPilot); DISTANCE_SENSOR down (25) and up (24); the set-point it flies as
// POSITION_TARGET_LOCAL_NED; SET_POSITION_TARGET_LOCAL_NED flown only in OFFBOARD / GUIDED;
// COMMAND_LONG DO_SET_MODE and COMPONENT_ARM_DISARM answered by COMMAND_ACK. Like PX4 it
// enters OFFBOARD only once set-points have streamed for a second, and leaves it for hold (AUTO.LOITER) when
// they stop for longer than its offboard timeout (COM_OF_LOSS_T; 0.5 s here); like
// ArduPilot, GUIDED keeps the last target when they stop. HOLD, LAND, RETURN and the
// pilot's mode all hold the position where the mode began: this endpoint does not fly
// landings or returns.
//
// It knows nothing of drivers/sim: it reads and commands the vehicle through Vehicle, in
// the engine's frames (ENU world, FLU body), and converts with frames.h like the bridge.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "drivers/mavlink/framing.h"
#include "drivers/mavlink/messages.h"
#include "engine/common/pose.h"

namespace uavm::mavlink {

struct VehicleState {
  Pose pose;                                               // ENU world, FLU body
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // [m/s] ENU world
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // [rad/s] body FLU
};
struct VehicleRanges {
  double lower = std::numeric_limits<double>::quiet_NaN();  // [m] down, NaN = no return
  double upper = std::numeric_limits<double>::quiet_NaN();  // [m] up
};
struct PositionTarget {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m] ENU world
  double yaw = 0.0;                                    // [rad] ENU
  std::optional<Eigen::Vector3d> velocity;             // [m/s] ENU feed-forward, when sent
};

// What the endpoint needs of a vehicle (the simulator's UAV, a test double).
class Vehicle {
 public:
  virtual ~Vehicle() = default;
  virtual VehicleState State() const = 0;
  virtual VehicleRanges Ranges() const = 0;
  // The set-point to fly from now on (held until the next).
  virtual void SetPositionTarget(const PositionTarget& target) = 0;
};

enum class EndpointFlavor { kPx4, kArduPilotCopter };
enum class EndpointMode { kHold, kOffboard, kManual, kLand, kReturn };
const char* ToString(EndpointMode m);

struct EndpointConfig {
  EndpointFlavor flavor = EndpointFlavor::kPx4;  // PX4 (OFFBOARD, ODOMETRY) or ArduPilot Copter (GUIDED, LPN + ATTITUDE)
  std::uint8_t system_id = 1;                     // 1..255
  std::uint8_t component_id = mav::kCompAutopilot1;  // 1..255
  double offboard_timeout_s = 0.5;     // [s] 0.1..10: PX4 leaves OFFBOARD for hold after set-points stop this long
  double offboard_stream_s = 1.0;      // [s] 0..10: set-points streamed this long before OFFBOARD is accepted
  double heartbeat_period_s = 1.0;     // [s] 0.2..5: HEARTBEAT and SYS_STATUS
  double odometry_period_s = 0.02;     // [s] 0.005..1: ODOMETRY / LOCAL_POSITION_NED+ATTITUDE
  double rangefinder_period_s = 0.05;  // [s] 0.01..1: DISTANCE_SENSOR (each)
  double target_period_s = 0.1;        // [s] 0.02..1: POSITION_TARGET_LOCAL_NED
  bool start_armed = true;             // a simulated vehicle starts in the air, armed
  EndpointMode start_mode = EndpointMode::kHold;  // hold: the operator asks for OFFBOARD
  double range_min_m = 0.05;           // [m] 0..range_max_m: the rangefinders' limits (LIDAR-Lite v3: 0.05..40)
  double range_max_m = 40.0;           // [m] up to 655
  double battery_voltage_v = 16.2;     // [V] 0..65: sent in SYS_STATUS with the heartbeat
  int battery_remaining_pct = 80;      // [%] -1..100 (-1 unknown)
};

class AutopilotEndpoint {
 public:
  AutopilotEndpoint(const EndpointConfig& config, Vehicle* vehicle);

  void Receive(const std::uint8_t* data, std::size_t n, double now_s);
  void EndOfDatagram(double now_s);
  // Streams its messages, runs the offboard timeout.
  void Tick(double now_s);
  void TakeOutput(std::vector<std::uint8_t>* out);

  // What a pilot (RC switch) or the vehicle side does.
  void PilotSetsMode(EndpointMode mode, double now_s);
  void SetArmed(bool armed) { armed_ = armed; }
  // A cut link: nothing is sent while silent (what arrives is still handled).
  void SetSilent(bool silent) { silent_ = silent; }
  // Its estimator stops: no more ODOMETRY / LOCAL_POSITION_NED + ATTITUDE, the rest goes on.
  void SetOdometrySilent(bool silent) { odometry_silent_ = silent; }

  EndpointMode mode() const { return mode_; }
  bool armed() const { return armed_; }
  std::string ModeName() const;
  Heartbeat CurrentHeartbeat() const;
  std::uint64_t setpoints_received() const { return setpoints_received_; }
  std::uint64_t setpoints_refused() const { return setpoints_refused_; }
  std::uint64_t offboard_timeouts() const { return offboard_timeouts_; }
  std::uint64_t commands_received() const { return commands_received_; }
  const ParserStats& link() const { return parser_.stats(); }
  // The last STATUSTEXT the bridge sent, if any.
  const std::string& received_statustext() const { return received_text_; }

 private:
  void Handle(const Frame& f, double now_s);
  void OnSetpoint(const SetPositionTargetLocalNed& m, double now_s);
  void Fly(const SetPositionTargetLocalNed& m);
  void OnCommand(const Frame& f, const CommandLong& c, double now_s);
  void Ack(const Frame& f, const CommandLong& c, std::uint8_t result);
  void EnterMode(EndpointMode m, double now_s, const char* why);
  void HoldHere();
  void Say(std::uint8_t severity, const std::string& text);
  std::uint32_t BootMs(double now_s) const;
  bool ModeFromCommand(const CommandLong& c, EndpointMode* out) const;

  EndpointConfig config_;
  Vehicle* vehicle_;
  FrameWriter writer_;
  FrameParser parser_;
  std::vector<std::uint8_t> out_;
  bool started_ = false, silent_ = false, odometry_silent_ = false, armed_ = true;
  double start_s_ = 0.0;
  EndpointMode mode_ = EndpointMode::kHold;
  double last_setpoint_s_ = -1e9, stream_start_s_ = 0.0;
  std::optional<SetPositionTargetLocalNed> target_;  // flown in OFFBOARD / GUIDED
  PositionTarget hold_;                              // flown in the other modes
  double next_heartbeat_s_ = 0, next_odometry_s_ = 0, next_range_s_ = 0, next_target_s_ = 0;
  std::uint64_t setpoints_received_ = 0, setpoints_refused_ = 0, offboard_timeouts_ = 0, commands_received_ = 0;
  std::string received_text_;
};

}  // namespace uavm::mavlink
