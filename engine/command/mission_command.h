// mission_command.h — What a mission asks the engine for in one tick.
//
// A mission fills a MissionCommand through the `cmd` object it is given (cmd:line,
// cmd:hover, ...); the engine checks it (command_check.h) and the bumper may cut it before
// a driver sends it. A hover holds the UAV where its estimate says it is now.
#pragma once

#include <optional>
#include <string>

#include "engine/planning/trajectory.h"

namespace uavm {

struct MissionCommand {
  enum class Kind { kNone, kHover, kTrajectory } kind = Kind::kNone;
  TrajectoryReference trajectory;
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
