// trajectory.cc — Constant-speed line sampling of trajectory references.
#include "engine/planning/trajectory.h"

#include <algorithm>
#include <cmath>

#include "engine/common/angles.h"

namespace uavm {

bool TrajectoryReference::Push(const TrajectoryPoint& p) {
  if (size >= kMaxPoints) return false;
  points[size++] = p;
  return true;
}

bool SampleLineTrajectory(const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                          const HeadingRule& heading, const LineTrajectoryParams& params,
                          TrajectoryReference* out) {
  out->Clear();
  out->dt = params.dt;
  if (!start.allFinite() || !goal.allFinite() || !(params.v_des > 0.0) || !(params.dt > 0.0) ||
      !std::isfinite(params.v_des) || !std::isfinite(params.dt))
    return false;
  if (heading.kind == HeadingRule::Kind::kFixed && !std::isfinite(heading.heading)) return false;
  if (heading.kind == HeadingRule::Kind::kFacePoint && !heading.point.allFinite()) return false;
  if (params.constant_altitude && !std::isfinite(*params.constant_altitude)) return false;

  Eigen::Vector3d from = start, to = goal;
  if (params.constant_altitude) from.z() = to.z() = *params.constant_altitude;
  const double s = (to - from).norm();
  const double step = params.v_des * params.dt;
  const int max_points = std::clamp(params.max_points, 1, TrajectoryReference::kMaxPoints);
  const Eigen::Vector3d delta = s > 0.0 ? Eigen::Vector3d((to - from) * (step / s))  // eq. 4.1-4.4
                                        : Eigen::Vector3d::Zero();
  auto make = [&](const Eigen::Vector3d& p) {
    TrajectoryPoint tp{p.x(), p.y(), p.z(), heading.heading};
    if (heading.kind == HeadingRule::Kind::kFacePoint) {
      const Eigen::Vector2d d = heading.point - p.head<2>();
      // At the point itself the direction is undefined: keep the previous heading.
      tp.heading = d.norm() > 1e-6 ? std::atan2(d.y(), d.x())
                                   : (out->size > 0 ? out->back().heading : 0.0);
    }
    tp.heading = WrapAngle(tp.heading);
    return tp;
  };
  // A goal within a millimetre of a sample is that sample: no zero-length last step.
  // Counted in double and capped at max_points before the cast: a goal 1e114 m away made
  // the count too large for an int (undefined; UBSan in uavm_fuzz_mission_host), and no
  // more than max_points are sampled anyway.
  const double steps = s > 1e-3 ? std::floor((s - 1e-3) / step) : 0.0;
  const int full_steps = steps < max_points ? static_cast<int>(steps) : max_points;
  for (int i = 1; i <= full_steps && out->size < max_points; ++i) out->Push(make(from + i * delta));  // eq. 4.5-4.7
  if (out->size < max_points) out->Push(make(to));
  return true;
}

}  // namespace uavm
