// command_check.cc — Trajectory validation before anything reaches the tracker.
#include "engine/command/command_check.h"

#include <cmath>
#include <sstream>

namespace uavm {

bool CrossesOpening(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const ClosedOpening& c, Eigen::Vector3d* at) {
  // The step a -> b and the opening's line e1 -> e2 in the plane: a + s (b - a) = e1 + u (e2 - e1).
  const Eigen::Vector2d d = (b - a).head<2>(), e = c.e2 - c.e1, w = c.e1 - a.head<2>();
  const double den = d.x() * e.y() - d.y() * e.x();
  if (!(std::abs(den) > 1e-12)) return false;  // parallel (or a vertical step): no crossing
  const double s = (w.x() * e.y() - w.y() * e.x()) / den;
  const double u = (w.x() * d.y() - w.y() * d.x()) / den;
  if (!(s >= 0.0 && s <= 1.0 && u >= 0.0 && u <= 1.0)) return false;
  const Eigen::Vector3d p = a + s * (b - a);
  if (!(p.z() >= c.z_min && p.z() <= c.z_max)) return false;
  if (at) *at = p;
  return true;
}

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
    if (around.closed) {
      for (const ClosedOpening& c : *around.closed) {
        Eigen::Vector3d at;
        if (!CrossesOpening(prev, q, c, &at)) continue;
        if (i == 0)
          why << "the step from the UAV to point 1";
        else
          why << "points " << i << " to " << i + 1;
        why << " cross an opening known to be closed at (" << at.x() << ", " << at.y() << ", " << at.z() << ")";
        if (c.estimate_id >= 0)
          why << " (estimate " << c.estimate_id << ": a surface across it in a scan that sees black)";
        else
          why << " (a dark gap: a surface across it in a scan that sees black)";
        return why.str();
      }
    }
    prev = q;
  }
  return "";
}

}  // namespace uavm
