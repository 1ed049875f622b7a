// corridor_check.h — Is the straight corridor from here to a goal free of LiDAR returns?
//
// A flythrough flies a straight line through the window's centre to a goal behind it.
// The window estimate says where the opening is, not that the line through it is free:
// a mullion, bars or an obstacle close behind are returns of the scan. Before the
// passage and at every tick of it the flythrough (missions/flythrough.lua) asks this for
// the corridor of its line, `half_width` either side (the UAV's half-width plus a
// margin), against every return of the latest scan; a single return inside stops it.
#pragma once

#include <Eigen/Core>

#include "engine/common/pose.h"
#include "engine/perception/laser_scan.h"

namespace uavm {

struct CorridorResult {
  bool clear = true;
  int blocking = 0;     // returns inside the corridor
  double along = 0.0;   // [m] from `from` to the nearest blocking return along the line
  double lateral = 0.0; // [m] its distance from the line
};

// The returns of `scan` (UAV frame, taken at `pose`) within `half_width` of the segment
// from `from` to `to` (world xy): the scan is planar, at the height it was taken at.
CorridorResult CheckCorridor(const PreparedScan& scan, const Pose& pose, const Eigen::Vector2d& from,
                             const Eigen::Vector2d& to, double half_width);

}  // namespace uavm
