// mavlink_run.h — `uavm run --autopilot mavlink`: the engine on a real drone's autopilot.
//
// The MavlinkDriver (drivers/mavlink/mavlink_driver.h) over the link given by --mavlink
// (UDP to PX4's companion port, or a serial port to the flight controller's TELEM port),
// with the RPLIDAR on its serial port in this process (--rplidar): its scans go to the
// engine at the pose of the newest odometry, to the autopilot as OBSTACLE_DISTANCE, and
// the mission's cmd:lidar_mode switches the device between its Sensitivity and Stability
// modes. Ticks on the wall clock at 50 Hz once the autopilot's odometry came.
//
// The operator's console is stdin, one word a line, answered on stderr (docs/hardware.md):
//   offboard   ask for PX4 OFFBOARD / ArduPilot GUIDED (the only way the engine flies)
//   hold | land | return   the autopilot's own modes (the mission pauses; never overruled)
//   arm | disarm           COMPONENT_ARM_DISARM
//   status                 the autopilot, the bridge, the mission, the LiDAR
// The mission's REPL is served on --socket as with LCM.
#pragma once

#include <string>

#include "programs/lcm_programs.h"

namespace uavm::programs {

struct MavlinkRunOptions {
  std::string link;            // a transport spec (drivers/mavlink/transport.h), or udp:HOST:PORT
  std::string rplidar;         // the RPLIDAR's serial device; empty: no LiDAR in this process
  int rplidar_baud = 256000;   // [bit/s] A3: 256000
  bool console = true;         // read the operator's words from stdin
};

// The transport spec for --mavlink: udp:HOST:PORT (listen there, answer the autopilot)
// becomes udp://HOST:PORT; the rest is taken as it is.
std::string MavlinkSpec(const std::string& given);

// Until the mission finishes, the time limit, or `stop`. Summary and exit codes as
// RunEngineOnLcm (the bridge's side under "mavlink").
int RunEngineOnMavlink(const RunOptions& options, const MavlinkRunOptions& mavlink, const volatile bool* stop, Json* json,
                       std::string* error);

}  // namespace uavm::programs
