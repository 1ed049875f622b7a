// engine_loop.h — One engine tick, whatever the driver: pipeline, mission, checked command.
//
// Sensor data goes into the loop as it arrives (EngineRunner hands over what a driver
// brings); once every 20 ms the runner calls Tick with the UAV's state. The loop steps the
// C++ pipeline (the estimator at its rate), runs the mission's Lua tick, checks its
// command (finite, in the geofence, within the speed limit, first point near the UAV) and
// cuts a trajectory short before a LiDAR return (Bumper). A refused command becomes a
// hover in the same tick. The returned command is what the driver must send; the loop
// keeps no I/O.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bindings/mission_host.h"
#include "engine/command/command_check.h"
#include "engine/command/mission_command.h"
#include "engine/engine_pipeline.h"
#include "engine/planning/bumper.h"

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
};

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
  // Cuts with the bumpers: the latest scan, and the latest sensitivity-mode scan while it is
  // recent (the stability mode cannot see black covers). The first violation, or -1.
  BumperResult CutWithBumpers(const Eigen::Vector3d& uav_position);
  EngineLoopConfig config_;
  EnginePipeline pipeline_;
  std::unique_ptr<lua::MissionHost> host_;
  Bumper bumper_;
  Bumper sensitivity_bumper_;            // the latest scan that sees black
  std::uint64_t sensitivity_scan_ = 0;   // its number (scans_), 0 before the first
  CommandSurroundings around_;           // ground and ceiling as the rangefinders last saw them
  bool have_uav_ = false;                // a pose is known (Start or a tick)
  MissionCommand command_;
  EngineLoopStats stats_;
  TickInput last_uav_;
  Pose scan_pose_;
  std::uint64_t scans_ = 0;  // scans handed in (ctx.scan is refreshed when this moves)
  bool inside_ = false;
};

}  // namespace uavm::runtime
