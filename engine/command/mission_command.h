// mission_command.h — What a mission asks the engine for in one tick.
//
// A mission fills a MissionCommand through the `cmd` object it is given (cmd:line,
// cmd:hover, ...); the engine checks it (command_check.h) and the bumper may cut it before
// a driver sends it. A hover holds the UAV where its estimate was when the hover began:
// the engine latches that point (`hold`) over a run of hover ticks, so that a UAV blown
// aside while it hovers is brought back, not held wherever the gusts left it.
#pragma once

#include <optional>
#include <string>

#include "engine/planning/trajectory.h"

namespace uavm {

// Where a hover holds the UAV (the estimate's frame).
struct HoldPoint {
  double x = 0.0, y = 0.0, z = 0.0, yaw = 0.0;
};

struct MissionCommand {
  enum class Kind { kNone, kHover, kTrajectory } kind = Kind::kNone;
  TrajectoryReference trajectory;
  // A hover's point, set by the engine loop (EngineLoop::LatchHover); none: the latest
  // odometry (a hover the loop did not make, e.g. the runner's failsafe on stale odometry).
  std::optional<HoldPoint> hold;
  // The trajectory is a landing (cmd:land): it descends to what the lower rangefinder sees,
  // so the command check takes the ground from that reading, not from the altitude filter
  // (whose held offset over sills and obstacles is right for flying, wrong for touching down).
  bool landing = false;
  std::optional<bool> lidar_indoor;  // switch the LiDAR to sensitivity (true) or stability
  std::optional<bool> inside;        // tell the altitude filter: flown in / out
  int used_window = -1;              // estimate id the mission flies through (for evaluation)
  bool finished = false;
  bool success = false;
  std::string message;

  void Reset() {
    kind = Kind::kNone;
    trajectory.Clear();
    hold.reset();
    landing = false;
    lidar_indoor.reset();
    inside.reset();
    used_window = -1;
  }
  // A hover and nothing else (the failsafe: no mode or inside changes ride along).
  void SetFailsafeHover() {
    Reset();
    kind = Kind::kHover;
  }
};

}  // namespace uavm
