// sim_autopilot.h — The simulator behind a MAVLink autopilot: `uavm sim --autopilot mavlink`.
//
// The simulated vehicle is flown by a PX4-like AutopilotEndpoint (drivers/mavlink): NED,
// position set-points, heartbeats, its own offboard timeout. The engine talks to it only
// through the MavlinkDriver, over two UDP sockets on 127.0.0.1 (ports the kernel picks):
// odometry, rangefinders and the autopilot's mode come over MAVLink, the references go
// back as SET_POSITION_TARGET_LOCAL_NED. What a real drone has in the engine's own process
// stays in process: the LiDAR scans (a real drone's RPLIDAR driver; they are also shared
// with the autopilot as OBSTACLE_DISTANCE), the depth frames, and the altitude filter's
// output to the simulated state estimation.
//
// Both ends run on the simulator's clock in lockstep, so a seed flies the same each time:
// each Advance lets the autopilot take the set-points sent at the last tick, steps the
// physics 20 ms, lets the autopilot send what fell due (odometry and rangefinders every
// tick, heartbeat at 1 Hz) and waits until the driver has read all of it.
//
// The simulated operator: asks for OFFBOARD through the bridge (COMMAND_LONG, as the REPL
// or a ground station would) once the set-points have streamed long enough for PX4, and
// only at the start (operator_offboard); a pilot taking over later is not overruled.
#pragma once

#include <memory>
#include <string>

#include "drivers/mavlink/autopilot_endpoint.h"
#include "drivers/mavlink/mavlink_driver.h"
#include "drivers/sim/sim_driver.h"

namespace uavm::programs {

struct SimAutopilotOptions {
  mavlink::EndpointFlavor flavor = mavlink::EndpointFlavor::kPx4;
  bool operator_offboard = true;  // the simulated operator asks for OFFBOARD/GUIDED at the start
  double setpoint_rate_hz = 20.0; // [Hz] the bridge's set-point stream (besides one per new reference)
};

class SimAutopilotDriver : public Driver {
 public:
  // Opens the two loopback sockets; throws std::runtime_error when it cannot.
  SimAutopilotDriver(sim::SimDriver* sim, const SimAutopilotOptions& options = {});
  ~SimAutopilotDriver() override;

  void Start(SensorSink* sink) override;
  DriverStep Advance(SensorSink* sink) override;
  void Send(const EngineOutput& output) override;
  void OnAltitude(double t, double altitude) override { sim_->OnAltitude(t, altitude); }
  std::string HoldReason() const override { return driver_->HoldReason(); }
  std::string VehicleStatus() const override { return driver_->VehicleStatus(); }

  mavlink::AutopilotEndpoint& endpoint() { return *endpoint_; }
  mavlink::MavlinkDriver& driver() { return *driver_; }
  // Whether the simulated operator's OFFBOARD request went out.
  bool offboard_requested() const { return offboard_requested_; }
  // Wall time [s, mavlink::WallSeconds] the last scan reached the engine, and whether one
  // did in the last Advance (for the scan-to-set-point latency benchmark).
  double last_scan_wall_s() const { return last_scan_wall_s_; }
  bool scan_in_last_advance() const { return scan_in_last_advance_; }

 private:
  class Vehicle;
  class Filter;
  void PumpEndpoint(double now_s);

  sim::SimDriver* sim_;
  SimAutopilotOptions options_;
  std::unique_ptr<Vehicle> vehicle_;
  std::unique_ptr<mavlink::UdpTransport> endpoint_link_, driver_link_;
  std::unique_ptr<mavlink::AutopilotEndpoint> endpoint_;
  std::unique_ptr<mavlink::MavlinkDriver> driver_;
  mavlink::PumpStats endpoint_stats_;
  bool offboard_requested_ = false;
  double last_scan_wall_s_ = 0.0;
  bool scan_in_last_advance_ = false;
};

}  // namespace uavm::programs
