// flythrough_goals.h — Goal points and references for flying through a window (thesis 4.1.3).
//
// Approach and hover go to a point d_front in front of the window centre on the UAV's
// side, facing the centre (eq. 4.9-4.12); the flythrough goes to a point d_beh behind it
// at the altitude the manoeuvre started at (eq. 4.13-4.16). The side s must be fixed
// when the flythrough starts: it flips as the UAV passes the window.
#pragma once

#include <Eigen/Core>

#include "engine/common/window_geometry.h"
#include "engine/planning/trajectory.h"

namespace uavm {

struct FlythroughParams {
  double d_front = 2.0;    // [m] approach / hover point in front of the centre
  double d_beh = 2.0;      // [m] goal behind the window
  double v_appr = 1.0;     // [m/s] approaching
  double v_hover = 0.3;    // [m/s] settling at the hover point
  double v_through = 0.5;  // [m/s] through the window
  double dt = 0.2;         // [s] trajectory sampling
};

struct Goal {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double heading = 0.0;
};

// Eq. 4.10-4.11: s = 1 when the UAV is on the side the normal points away from.
int WindowSide(const WindowGeometry& w, const Eigen::Vector3d& uav);

// Eq. 4.9; the heading faces the centre (eq. 4.12 at the goal).
Goal ApproachGoal(const WindowGeometry& w, const Eigen::Vector3d& uav, double d_front);

// Eq. 4.13-4.15 with the side s fixed at the start; altitude u0z (eq. 4.16).
Goal ThroughGoal(const WindowGeometry& w, int s, double d_beh, double u0z);

// References: approach at v_appr and hover at v_hover face the centre at every point;
// through flies at v_through at constant altitude u0z with the goal's heading.
bool ApproachTrajectory(const WindowGeometry& w, const Eigen::Vector3d& uav,
                        const FlythroughParams& p, TrajectoryReference* out);
bool HoverTrajectory(const WindowGeometry& w, const Eigen::Vector3d& uav,
                     const FlythroughParams& p, TrajectoryReference* out);
bool ThroughTrajectory(const WindowGeometry& w, const Eigen::Vector3d& uav, int s, double u0z,
                       const FlythroughParams& p, TrajectoryReference* out);

}  // namespace uavm
