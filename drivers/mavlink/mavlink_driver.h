// mavlink_driver.h — A MAVLink autopilot (PX4, ArduPilot) as a driver: its odometry and
// rangefinders in, the engine's references out as set-points.
//
// The BridgeCore (bridge_core.h) over a transport (transport.h), ticked like the LCM driver:
//   in:  ODOMETRY (or LOCAL_POSITION_NED + ATTITUDE) as the engine's odometry, on our clock;
//        DISTANCE_SENSOR down/up as the rangefinders (the tilt from the latest odometry);
//   out: the trajectory reference as SET_POSITION_TARGET_LOCAL_NED, sampled at the stream
//        rate (>= 20 Hz) and at once when a new reference arrives (the latency from a scan
//        to the set-point is then the engine's tick, not the stream's period); a hover is
//        one point at the latest odometry; our HEARTBEAT; the LiDAR scan of an in-process
//        LiDAR (ShareScan) as OBSTACLE_DISTANCE; the mission's log lines and pauses as
//        STATUSTEXT.
// The LiDAR, the depth camera and the altitude filter's output are not carried here: a
// real drone has the RPLIDAR driver (drivers/rplidar) and its camera in the same process,
// the simulator its sensors (programs/sim_autopilot.h).
//
// What the runner does about the autopilot (HoldReason): no heartbeat yet, heartbeat lost,
// the autopilot not in OFFBOARD/GUIDED or disarmed, or left it while we flew (latched until
// the operator asks for OFFBOARD/GUIDED again) — the mission is paused and the status says
// why; the set-points keep streaming a hover (PX4 needs the stream to switch back), and the
// mode is never changed unless the operator asks (Request). Odometry that stops is the
// runner's stale-odometry failsafe, as on LCM.
//
// Clock: the driver's seconds. Live (Advance), the monotonic wall clock from construction;
// ticks every 20 ms once odometry came. A caller that owns the clock (the simulator in
// lockstep) calls Exchange with its own time instead of Advance.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "drivers/mavlink/bridge_core.h"
#include "drivers/mavlink/link.h"
#include "drivers/mavlink/transport.h"
#include "engine/driver.h"

namespace uavm::mavlink {

struct MavlinkDriverConfig {
  // The bridge; here a new reference goes out at once, with its velocity as feed-forward
  // (PX4 and ArduPilot track a moving position set-point with it without lagging behind).
  BridgeConfig bridge = [] {
    BridgeConfig c;
    c.setpoint_at_once = true;
    c.velocity_feedforward = true;
    return c;
  }();
  double tick_s = 0.02;   // [s] the engine's tick
  double wait_s = 0.005;  // [s] live: how long one Advance waits for bytes at most
  bool status_text = true;  // the mission's pauses and log lines to the autopilot as STATUSTEXT
};

class MavlinkDriver : public Driver {
 public:
  // `link` carries the bytes (not owned; must outlive the driver).
  MavlinkDriver(const MavlinkDriverConfig& config, ByteStream* link);

  // Live: waits for the autopilot's first odometry up to `wait_s`, handing it over.
  void Start(SensorSink* sink) override;
  DriverStep Advance(SensorSink* sink) override;
  void Send(const EngineOutput& output) override;
  std::string HoldReason() const override;
  std::string VehicleStatus() const override;

  // One exchange at `now_s` on the caller's clock: reads what came (first waiting up to
  // `wait_s` until `expect_bytes_in` bytes have arrived in all — a lockstep peer's
  // count), hands odometry and rangefinders to `sink`, ticks the bridge, writes.
  void Exchange(SensorSink* sink, double now_s, std::uint64_t expect_bytes_in = 0, double wait_s = 0.0);
  // The scan of a LiDAR in this process, shared with the autopilot (rate-limited).
  void ShareScan(const LaserScan& scan) { core_.ShareScan(scan, now_); }
  // The operator's requests (never made by the driver itself); false with the reason.
  bool Request(ModeRequest request, std::string* why) { return core_.Request(request, now_, why); }
  bool RequestArm(bool arm, std::string* why) { return core_.RequestArm(arm, now_, why); }

  BridgeStatus Status() const { return core_.Status(now_); }
  // The newest pose from the autopilot (the pose of an in-process LiDAR's scan), if any.
  const std::optional<OdometrySample>& last_odometry() const { return core_.last_odometry(); }
  BridgeCondition Condition() const { return core_.Condition(now_); }
  const PumpStats& link_stats() const { return stats_; }
  double now() const { return now_; }
  // Wall time [s, monotonic] the last set-point (new reference) went to the transport.
  double last_setpoint_wall_s() const { return last_setpoint_wall_s_; }

 private:
  double LiveNow() const;
  void Flush();
  void Hand(SensorSink* sink);

  MavlinkDriverConfig config_;
  ByteStream* link_;
  BridgeCore core_;
  PumpStats stats_;
  double wall0_ = 0.0, now_ = 0.0, next_tick_ = 0.0, last_input_wall_ = 0.0;
  bool have_odometry_ = false;
  double lower_ = 0.0, upper_ = 0.0;  // the rangefinders' latest (NaN: no return)
  bool have_range_ = false;
  std::string hold_sent_;             // the pause last told the autopilot
  double last_setpoint_wall_s_ = 0.0;
};

// Seconds of the monotonic wall clock.
double WallSeconds();

}  // namespace uavm::mavlink
