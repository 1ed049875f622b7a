// mission_command.h — What a mission asks for in one tick, and the engine's check of it.
//
// A mission fills a MissionCommand through the `cmd` object it is given (cmd:line,
// cmd:hover, ...). The engine validates a trajectory before it is sent: every point
// finite, inside the geofence, no step faster than the speed limit, and the first point
// near the UAV. A command that fails becomes a hover in the same tick.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "engine/planning/trajectory.h"

namespace uavm {

struct MissionCommand {
  enum class Kind { kNone, kHover, kTrajectory } kind = Kind::kNone;
  TrajectoryReference trajectory;
  std::optional<bool> lidar_indoor;  // switch the LiDAR to sensitivity (true) or stability
  std::optional<bool> inside;        // tell the altitude filter: flown in / out
  int used_window = -1;              // estimate id the mission flies through (for evaluation)
  bool finished = false;
  bool success = false;
  std::string message;

  void Reset() {
    kind = Kind::kNone;
    trajectory.Clear();
    lidar_indoor.reset();
    inside.reset();
    used_window = -1;
  }
};

struct CommandLimits {
  double v_max = 2.0;          // [m/s] between consecutive points (and from the UAV to the first)
  double max_first_jump = 1.0; // [m] first point from the UAV
  Eigen::Vector3d fence_min = Eigen::Vector3d::Constant(-1e4);
  Eigen::Vector3d fence_max = Eigen::Vector3d::Constant(1e4);
};

// Empty when the trajectory may be flown; otherwise why not.
std::string CheckTrajectory(const TrajectoryReference& ref, const Eigen::Vector3d& uav, const CommandLimits& limits);

}  // namespace uavm
