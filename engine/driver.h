// driver.h — What a driver is to the engine: sensor data in, the checked command out.
//
// A driver is where data comes from and where commands go: the built-in simulator, LCM
// (live or a log), a MAVLink autopilot. The runtime ticks every driver the same way:
//
//   for (;;) {
//     DriverStep step = driver.Advance(&sink);   // data that arrived goes into the sink
//     if (step.kind == DriverStep::kTick) driver.Send(engine.Tick(step.t));
//     ...
//   }
//
// The driver owns the clock: the simulator steps its physics to the next 20 ms boundary,
// an LCM log advances on its own time stamps, a live link on its data's clock. Data is
// handed over in the engine's frames and conventions (x east, y north, z up; scans in the
// UAV frame with the RPLIDAR array convention applied; poses as the localisation
// estimates them), already decoded and checked: a driver counts what it refused through
// the sink (`CountFault`) and never hands over a value that is not finite.
//
// The interface knows nothing of Lua, LCM or files: it is plain data.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/command/mission_command.h"
#include "engine/common/pose.h"
#include "engine/perception/depth_window_detector.h"
#include "engine/perception/laser_scan.h"
#include "engine/perception/window_detections.h"

namespace uavm {

class WindowEstimator;

// Why an input was refused or the engine had to act on its own; counted per kind and
// reported in the mission status (docs/lcm.md names them on the wire).
enum class InputFault : int {
  kMalformed = 0,   // does not decode (truncated, wrong type, corrupt)
  kBadSize,         // an array's length disagrees with its count (or is absurd)
  kNotFinite,       // NaN or inf where a number is needed
  kOutOfOrder,      // time stamp earlier than the previous one on the channel
  kFuture,          // time stamp too far ahead of the engine's data clock
  kDuplicate,       // the same message (sequence number) again
  kDropped,         // sequence numbers skipped: messages lost on the way
  kSilentSensor,    // a sensor stopped sending while the others go on
  kStaleOdometry,   // the pose is too old to fly on: failsafe hover
  kCount
};
const char* ToString(InputFault f);

struct FaultCounts {
  std::array<std::int64_t, static_cast<int>(InputFault::kCount)> count{};
  std::int64_t& operator[](InputFault f) { return count[static_cast<int>(f)]; }
  std::int64_t operator[](InputFault f) const { return count[static_cast<int>(f)]; }
  std::int64_t total() const;
};

// The localisation's estimate of the UAV state at time t [s, the driver's clock].
struct Odometry {
  double t = 0.0;
  Pose pose;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

// Where a driver puts what arrived. Implemented by the runtime; every call is made from
// the thread that calls Advance.
class SensorSink {
 public:
  virtual ~SensorSink() = default;
  virtual void OnOdometry(const Odometry& odometry) = 0;
  // A scan in the UAV frame, taken at `pose`. `sensitivity`: in the LiDAR's indoor mode
  // (sees black and through smoke), else its outdoor (stability) mode.
  virtual void OnScan(double t, const LaserScan& scan, const Pose& pose, bool sensitivity) = 0;
  virtual void OnDepthFrame(double t, const DepthImage& image, const CameraIntrinsics& k, const CameraPose& camera) = 0;
  // Detections made by a depth detector outside the engine (realsense modes).
  virtual void OnDepthDetections(double t, const std::vector<DepthWindowDetection>& detections) = 0;
  // Rangefinder readings [m] along their axes (NaN = no return) and the UAV's tilt.
  virtual void OnRangefinders(double t, double lower, double upper, double roll, double pitch) = 0;
  // The LiDAR's mode now (the driver knows what the sensor is doing).
  virtual void OnLidarMode(bool sensitivity) = 0;
  // `n` inputs the driver refused, and why.
  virtual void CountFault(InputFault fault, std::int64_t n) = 0;
};

// What one call of Driver::Advance came to.
struct DriverStep {
  enum Kind {
    kTick,   // a 50 Hz tick is due at `t`
    kIdle,   // nothing due yet (a live driver waited its slice): the runtime may serve the
             // REPL and call again; `quiet_s` is the wall time since the last input
    kEnd,    // no more data (the log ended, the link closed)
  } kind = kEnd;
  double t = 0.0;
  double quiet_s = 0.0;
};

// The mission's status as the ground station sees it (5 Hz, and on every change that matters).
struct MissionStatus {
  std::string mission, state;   // the mission file and its M.state()
  bool started = false, finished = false, success = false;
  std::string message;          // why it finished
  int mission_errors = 0;
  std::string last_error;
  int commands_refused = 0, trajectories_cut = 0;
  bool failsafe_hover = false;
  FaultCounts faults;
  // The driver's word on the vehicle (a MAVLink autopilot: "PX4 OFFBOARD armed"), empty
  // when it has none; and why the mission is paused although its data is fresh (the
  // driver's HoldReason), empty while it flies.
  std::string vehicle, hold;
};

// What the engine sends after a tick.
struct EngineOutput {
  double t = 0.0;
  const MissionCommand* command = nullptr;  // checked; a hover when refused or failsafe
  bool failsafe = false;                    // the engine holds on its own (stale odometry)
  const WindowEstimator* estimator = nullptr;
  // The altitude filter (thesis 4.3): the height above the ground the localisation should
  // use [m], NaN before the first reading.
  double altitude = 0.0;
  bool altitude_inside = false, altitude_using_upper = false;
  bool lidar_sensitivity = false;           // the LiDAR mode the mission wants
  bool inside = false;                      // the mission says the UAV is inside
  const MissionStatus* status = nullptr;    // non-null when a status is due
  // The mission's log lines (and the engine's warnings) since the last output.
  struct LogLine {
    int level = 0;  // 0 mission log, 1 warning, 2 error
    std::string text;
  };
  const std::vector<LogLine>* log = nullptr;
};

class Driver {
 public:
  virtual ~Driver() = default;
  // Before the mission loads: hand over what is known at the start (the first odometry
  // and rangefinder readings) without advancing the clock. Default: nothing.
  virtual void Start(SensorSink* sink) { (void)sink; }
  // Moves on to the next engine tick (or until there is nothing to do for a moment),
  // handing whatever arrived on the way to `sink`.
  virtual DriverStep Advance(SensorSink* sink) = 0;
  virtual void Send(const EngineOutput& output) = 0;
  // The altitude filter's output each time a rangefinder reading moved it: a real drone
  // feeds it to its state estimation at the rangefinders' rate, not the mission's.
  virtual void OnAltitude(double t, double altitude) {
    (void)t;
    (void)altitude;
  }
  // Why the mission must not be ticked now although the data is fresh — the autopilot is
  // lost, or not flying our set-points (left OFFBOARD / GUIDED for the pilot) — or empty.
  // The runner then sends a hover, keeps the mission paused, and puts the reason into
  // the status. Default: never.
  virtual std::string HoldReason() const { return {}; }
  // A short line on the vehicle for the status (an autopilot's mode and arming), or empty.
  virtual std::string VehicleStatus() const { return {}; }
};

}  // namespace uavm
