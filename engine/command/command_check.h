// command_check.h — The engine's check of a trajectory before any driver sends it.
//
// Every point finite, inside the geofence, no step faster than the speed limit, the first
// point near the UAV, the sampling step `dt` finite and within [dt_min, dt_max] (a tracker
// that divides by dt must never see 1e-300), and, where the engine knows them, every point
// above the ground and below the ceiling (CommandSurroundings). A trajectory that fails
// becomes a hover in the same tick; the reason is kept for the mission status and the
// report.
//
// And no step (from the UAV to the first point, or between points) may cross an opening
// known to be closed (CommandSurroundings::closed: a surface across a dark gap or a window
// estimate, seen by a scan that sees black; DarkGapVerifier::closed). The bumper, fed by
// the latest scans of both LiDAR modes, stops what the scans see now; this remembers what
// the sensitivity mode saw once, for as long as the engine runs.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "engine/common/window_geometry.h"
#include "engine/planning/trajectory.h"

namespace uavm {

struct CommandLimits {
  double v_max = 2.0;          // [m/s] between consecutive points (and from the UAV to the first)
  double max_first_jump = 1.0; // [m] first point from the UAV
  Eigen::Vector3d fence_min = Eigen::Vector3d::Constant(-1e4);
  Eigen::Vector3d fence_max = Eigen::Vector3d::Constant(1e4);
  double dt_min = 0.01;        // [s] smallest sampling step of a trajectory
  double dt_max = 10.0;        // [s] largest
  double ground_clearance = 0.2;   // [m] every point at least this far above the known ground
  double ceiling_clearance = 0.2;  // [m] and this far below a known ceiling (inside)
};

// What the engine knows of the space around the UAV now; NaN where it knows nothing.
struct CommandSurroundings {
  // [m, world z] the ground: the UAV's height minus the altitude filter's output (which
  // holds the floor through sills and obstacles).
  double ground_z = std::numeric_limits<double>::quiet_NaN();
  // [m, world z] the top of what is right below the UAV (the lower rangefinder), and the
  // horizontal radius [m] around the UAV it stands for.
  double below_z = std::numeric_limits<double>::quiet_NaN();
  double below_radius = 0.3;
  // [m, world z] the ceiling above the UAV (the upper rangefinder, inside only).
  double ceiling_z = std::numeric_limits<double>::quiet_NaN();
  // Openings known to be closed (not owned; null: none known).
  const std::vector<ClosedOpening>* closed = nullptr;
};

// Whether the step a -> b crosses the closed opening's rectangle (`at`: where).
bool CrossesOpening(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const ClosedOpening& c,
                    Eigen::Vector3d* at = nullptr);

// Empty when the trajectory may be flown; otherwise why not.
std::string CheckTrajectory(const TrajectoryReference& ref, const Eigen::Vector3d& uav, const CommandLimits& limits,
                            const CommandSurroundings& around = {});

}  // namespace uavm
