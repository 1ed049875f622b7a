// flythrough_goals.cc — Approach, hover and through goals of the flythrough planner.
#include "engine/planning/flythrough_goals.h"

#include <cmath>

namespace uavm {

namespace {
Eigen::Vector3d Normal3(const WindowGeometry& w) { return {std::cos(w.yaw), std::sin(w.yaw), 0.0}; }
}  // namespace

int WindowSide(const WindowGeometry& w, const Eigen::Vector3d& uav) {
  const Eigen::Vector3d to_uav = uav - w.center;
  return Normal3(w).dot(to_uav) <= 0.0 ? 1 : -1;
}

Goal ApproachGoal(const WindowGeometry& w, const Eigen::Vector3d& uav, double d_front) {
  const int s = WindowSide(w, uav);
  Goal g;
  g.position = w.center - s * d_front * Normal3(w);
  const Eigen::Vector2d d = w.center.head<2>() - g.position.head<2>();
  g.heading = std::atan2(d.y(), d.x());
  return g;
}

Goal ThroughGoal(const WindowGeometry& w, int s, double d_beh, double u0z) {
  const Eigen::Vector3d v = Normal3(w);
  Goal g;
  g.position = Eigen::Vector3d(w.center.x() + s * d_beh * v.x(), w.center.y() + s * d_beh * v.y(), u0z);
  g.heading = std::atan2(s * v.y(), s * v.x());
  return g;
}

namespace {
// Approach and hover differ only in speed: to the point in front, facing the centre.
bool FrontPointTrajectory(const WindowGeometry& w, const Eigen::Vector3d& uav, double d_front,
                          double v, double dt, TrajectoryReference* out) {
  const Goal g = ApproachGoal(w, uav, d_front);
  LineTrajectoryParams lp;
  lp.v_des = v;
  lp.dt = dt;
  return SampleLineTrajectory(uav, g.position, HeadingRule::Facing(w.center.head<2>()), lp, out);
}
}  // namespace

bool ApproachTrajectory(const WindowGeometry& w, const Eigen::Vector3d& uav,
                        const FlythroughParams& p, TrajectoryReference* out) {
  return FrontPointTrajectory(w, uav, p.d_front, p.v_appr, p.dt, out);
}

bool HoverTrajectory(const WindowGeometry& w, const Eigen::Vector3d& uav,
                     const FlythroughParams& p, TrajectoryReference* out) {
  return FrontPointTrajectory(w, uav, p.d_front, p.v_hover, p.dt, out);
}

bool ThroughTrajectory(const WindowGeometry& w, const Eigen::Vector3d& uav, int s, double u0z,
                       const FlythroughParams& p, TrajectoryReference* out) {
  const Goal g = ThroughGoal(w, s, p.d_beh, u0z);
  LineTrajectoryParams lp;
  lp.v_des = p.v_through;
  lp.dt = p.dt;
  lp.constant_altitude = u0z;
  return SampleLineTrajectory(uav, g.position, HeadingRule::Fixed(g.heading), lp, out);
}

}  // namespace uavm
