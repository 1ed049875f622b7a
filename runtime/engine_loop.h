// engine_loop.h — One engine tick, whatever the driver: pipeline, mission, checked command.
//
// Sensor data goes into the loop as it arrives (EngineRunner hands over what a driver
// brings); once every 20 ms the runner calls Tick with the UAV's state. The loop steps the
// C++ pipeline (the estimator at its rate), runs the mission's Lua tick, checks its
// command (finite, in the geofence, within the speed limit, first point near the UAV, no
// step through an opening known to be closed) and cuts a trajectory short before a return
// of the latest scans of either LiDAR mode (Bumper). A refused command becomes a
// hover in the same tick. A run of hover ticks holds one point, where the first of them
// found the UAV (LatchHover). The returned command is what the driver must send; the loop
// keeps no I/O.
//
// Operator requests (Operator(): hold, resume, land, home, abort) work whatever the
// mission: while one is active the mission is not ticked (it is paused where it was) and
// the loop flies the request's own references through the same command check —
//   hold   hover where the UAV is;
//   land   straight down to cmd:land's height above what is below, then the mission
//          finishes (failure: it did not finish on its own) with "landed on the operator's
//          request";
//   home   a straight line at the current altitude to above the start, then land;
//   abort  the mission finishes with failure at once, and the UAV hovers.
// resume hands the references back to the mission (not after abort or a landing).
// `max_mission_errors` N > 0: a mission whose tick fails N ticks in a row finishes with
// failure, its message saying why (fail-fast instead of hovering until the time limit).
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bindings/mission_host.h"
#include "engine/command/command_check.h"
#include "engine/command/mission_command.h"
#include "engine/engine_pipeline.h"
#include "engine/planning/bumper.h"
#include "runtime/depth_worker.h"

namespace uavm::runtime {

struct EngineLoopConfig {
  EstimationMode mode = EstimationMode::kLidarApriori;
  std::vector<AprioriWindow> apriori;
  EnginePipelineParams pipeline;
  CommandLimits limits;
  BumperParams bumper;
  bool bumper_enabled = true;
  std::string mission;                      // path of the mission file
  std::vector<std::string> library_dirs;    // require roots after the mission's directory
  std::vector<std::pair<std::string, std::string>> params;
  lua::SandboxLimits sandbox;
  int reload_check_ticks = 25;              // look for an edited mission file every 0.5 s
  // Depth frames examined on a thread of their own, their detections fed at the next tick
  // (runtime/depth_worker.h); false: in the tick that brought the frame.
  bool depth_worker = true;
  int max_mission_errors = 0;               // fail after this many failing ticks in a row; 0 = never
  double home_speed = 0.5;                  // [m/s] the operator's `home` flight
};

// The operator request flying the UAV instead of the mission, if any.
enum class OperatorMode { kNone, kHold, kLand, kHome, kAbort };

// What the host knows at tick time: the UAV state estimate and the sensors' modes.
struct TickInput {
  double t = 0.0;
  Pose pose;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double altitude = 0.0;                    // filtered height above the ground
  double range_down = 0.0;                  // [m] the lower rangefinder, unfiltered (NaN: none)
  const char* lidar_mode = "stability";
};

struct EngineLoopStats {
  long ticks = 0;
  int commands_refused = 0;
  int trajectories_cut = 0;
  std::string last_refusal;
};

class EngineLoop {
 public:
  explicit EngineLoop(const EngineLoopConfig& config);

  // Loads the mission (init with the parameters). False with file:line when it cannot.
  bool Start(const TickInput& uav, std::string* error);

  // Sensor data, in the UAV frame, with the pose it was taken at. `sensitivity`: the
  // LiDAR was in its indoor mode (sees black and through smoke).
  void OnScan(const LaserScan& scan, const Pose& pose, bool sensitivity = false);
  void OnDepthFrame(const DepthImage& image, const CameraIntrinsics& k, const CameraPose& camera);
  // Rangefinder readings into the altitude filter; returns its output.
  // The command check's ground and ceiling move with them (CommandSurroundings).
  double OnRangefinders(double lower, double upper, double roll, double pitch);

  // One tick; the command to send (hover when the mission's command was refused).
  const MissionCommand& Tick(const TickInput& uav);

  // Ctx as the mission would see it now (for REPL reloads and the first load).
  lua::MissionInput Input(const TickInput& uav) const;

  // An operator request: "hold", "resume", "land", "home" or "abort". Returns "" when
  // taken, else why not (an unknown request, resume after abort, ...). `t` for messages.
  std::string Operator(const std::string& request);
  OperatorMode operator_mode() const { return operator_; }
  // What the operator override is doing ("hold", "land", "home:fly", "home:land",
  // "abort", "landed"), "" when the mission flies.
  std::string OperatorState() const;
  // The UAV is down at cmd:land's height above what is below and not moving vertically.
  static bool Landed(const TickInput& uav);
  // Where the mission started (the `home` request flies back above it).
  const Eigen::Vector3d& home() const { return home_; }

  bool inside() const { return inside_; }
  const EngineLoopStats& stats() const { return stats_; }
  const EnginePipeline& pipeline() const { return pipeline_; }
  EnginePipeline& pipeline() { return pipeline_; }
  lua::MissionHost& host() { return *host_; }
  const lua::MissionHost& host() const { return *host_; }
  const EngineLoopConfig& config() const { return config_; }
  // The UAV state of the last tick (for evaluation between ticks, e.g. by the REPL).
  const TickInput& last_uav() const { return last_uav_; }
  // The pose the latest scan was taken at.
  const Pose& scan_pose() const { return scan_pose_; }

 private:
  void Check(const Eigen::Vector3d& uav_position, double t);
  // A run of hover ticks holds one point: re-reading the pose at every tick would hold
  // wherever gusts had pushed the UAV, and a UAV held by the bumper 0.48 m from a pier was
  // blown into it so (generated windy 11). While the UAV brakes (faster than kLatchSpeed,
  // for at most kMaxBrakeTime from the run's start) the point follows it, so that it stops
  // on its velocity alone rather than overshooting and coming back; then it is latched.
  // It is dropped (latched afresh where the UAV is) when it lies more than kMaxHoldOffset
  // away (the estimate jumped), or where the bumper would not let the UAV back to it.
  void LatchHover(const TickInput& uav);
  static constexpr double kLatchSpeed = 0.2;     // [m/s]
  static constexpr double kMaxBrakeTime = 2.0;   // [s]
  static constexpr double kMaxHoldOffset = 1.0;  // [m]
  // The operator override's command for this tick (the mission is not asked).
  void OperatorTick(const TickInput& uav);
  void LandTick(const TickInput& uav, const char* why);
  void FailFast(double t);
  EngineLoopConfig config_;
  EnginePipeline pipeline_;
  std::unique_ptr<DepthWorker> depth_worker_;  // when config_.depth_worker and a depth mode
  std::unique_ptr<lua::MissionHost> host_;
  Bumper bumper_;                        // the latest scans of both LiDAR modes
  CommandSurroundings around_;           // ground and ceiling as the rangefinders last saw them
  double range_up_ = std::numeric_limits<double>::quiet_NaN();  // ctx.range_up
  bool have_uav_ = false;                // a pose is known (Start or a tick)
  MissionCommand command_;
  std::optional<HoldPoint> hold_;        // the hover's point while hover ticks follow each other
  bool hold_latched_ = false;            // ... for good (the braking is over)
  double hold_since_ = 0.0;              // [s] the run of hover ticks began
  TrajectoryReference hold_check_;       // one point: the way back to it, for the bumper
  EngineLoopStats stats_;
  TickInput last_uav_;
  Pose scan_pose_;
  long ticks_ = 0;           // Tick calls so far (the depth worker's clock)
  std::uint64_t scans_ = 0;  // scans handed in (ctx.scan is refreshed when this moves)
  bool inside_ = false;
  OperatorMode operator_ = OperatorMode::kNone;
  bool home_landing_ = false;           // home: above the start, landing now
  bool operator_finished_ = false;      // the override finished the mission (no resume)
  double home_altitude_ = 0.0;          // [m] z of the `home` line (the altitude when asked)
  Eigen::Vector3d home_ = Eigen::Vector3d::Zero();
  int error_streak_ = 0;                // mission ticks failing in a row
  bool failed_fast_ = false;
};

}  // namespace uavm::runtime
