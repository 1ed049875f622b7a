// command_check.cc — Trajectory validation before anything reaches the tracker.
#include "engine/command/command_check.h"

#include <cmath>
#include <sstream>

namespace uavm {

std::string CheckTrajectory(const TrajectoryReference& ref, const Eigen::Vector3d& uav, const CommandLimits& limits,
                            const CommandSurroundings& around) {
  std::ostringstream why;
  if (ref.empty()) return "empty trajectory";
  if (ref.size < 0 || ref.size > TrajectoryReference::kMaxPoints) return "trajectory size out of range";
  if (!std::isfinite(ref.dt) || ref.dt < limits.dt_min || ref.dt > limits.dt_max) {
    why << "trajectory dt " << ref.dt << " s is outside [" << limits.dt_min << ", " << limits.dt_max << "] s";
    return why.str();
  }
  const bool ground_known = std::isfinite(around.ground_z);
  const bool below_known = std::isfinite(around.below_z);
  const bool ceiling_known = std::isfinite(around.ceiling_z);
  Eigen::Vector3d prev = uav;
  for (int i = 0; i < ref.size; ++i) {
    const TrajectoryPoint& p = ref.points[i];
    const Eigen::Vector3d q(p.x, p.y, p.z);
    if (!q.allFinite() || !std::isfinite(p.heading)) {
      why << "point " << i + 1 << " is not finite";
      return why.str();
    }
    if ((q.array() < limits.fence_min.array()).any() || (q.array() > limits.fence_max.array()).any()) {
      why << "point " << i + 1 << " (" << q.x() << ", " << q.y() << ", " << q.z() << ") is outside the geofence";
      return why.str();
    }
    if (ground_known && q.z() < around.ground_z + limits.ground_clearance) {
      why << "point " << i + 1 << " at z = " << q.z() << " m is below the ground (" << around.ground_z << " m) plus "
          << limits.ground_clearance << " m";
      return why.str();
    }
    if (below_known && (q - uav).head<2>().norm() <= around.below_radius &&
        q.z() < around.below_z + limits.ground_clearance) {
      why << "point " << i + 1 << " at z = " << q.z() << " m is below what the lower rangefinder sees ("
          << around.below_z << " m) plus " << limits.ground_clearance << " m";
      return why.str();
    }
    if (ceiling_known && q.z() > around.ceiling_z - limits.ceiling_clearance) {
      why << "point " << i + 1 << " at z = " << q.z() << " m is above the ceiling (" << around.ceiling_z << " m) minus "
          << limits.ceiling_clearance << " m";
      return why.str();
    }
    const double step = (q - prev).norm();
    if (i == 0 && step > limits.max_first_jump) {
      why << "first point is " << step << " m from the UAV (limit " << limits.max_first_jump << " m)";
      return why.str();
    }
    if (i > 0 && step / ref.dt > limits.v_max + 1e-9) {
      why << "points " << i << " to " << i + 1 << " need " << step / ref.dt << " m/s (limit " << limits.v_max << " m/s)";
      return why.str();
    }
    prev = q;
  }
  return "";
}

}  // namespace uavm
