// pose.h — The UAV pose in the world frame and the planar transforms the 2D LiDAR needs.
//
// World frame: x east-ish, y north-ish, z up (ENU-like, as in the MRS system). The UAV
// body frame: x forward, y left, z up. The LiDAR is assumed mounted at the body origin,
// its scan plane the body's xy-plane. Its points are placed in the world's xy-plane by
// the yaw alone (the thesis); but the plane tilts with the UAV, and the altitude at
// which it meets a wall is ScanPlaneAltitude's, not the UAV's.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace uavm {

struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m] world frame
  double roll = 0.0;                                   // [rad]
  double pitch = 0.0;                                  // [rad]
  double yaw = 0.0;                                    // [rad] heading of body x in the world

  bool IsFinite() const {
    return position.allFinite() && std::isfinite(roll) && std::isfinite(pitch) &&
           std::isfinite(yaw);
  }
};

// A point in the body frame's xy-plane, expressed in the world frame's xy-plane.
inline Eigen::Vector2d BodyToWorld2D(const Pose& pose, const Eigen::Vector2d& p) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  return {pose.position.x() + c * p.x() - s * p.y(), pose.position.y() + s * p.x() + c * p.y()};
}

// BodyToWorld2D for many points of one pose: the rotation computed once (per scan, not
// per beam).
class BodyToWorld2DTransform {
 public:
  explicit BodyToWorld2DTransform(const Pose& pose)
      : c_(std::cos(pose.yaw)), s_(std::sin(pose.yaw)), o_(pose.position.head<2>()) {}
  Eigen::Vector2d operator()(const Eigen::Vector2d& p) const {
    return {o_.x() + c_ * p.x() - s_ * p.y(), o_.y() + s_ * p.x() + c_ * p.y()};
  }

 private:
  double c_, s_;
  Eigen::Vector2d o_;
};

// The altitude [m] at which the scan plane reaches the body-frame point p (a return, an
// edge): the UAV's altitude plus what roll and pitch (Z-Y-X Euler angles) lift the plane
// there. Braking from a descent (roll 0.2, pitch 0.1 rad) the plane met a wall 9 m away
// 2 m above the UAV: the window it saw there was the storey above's.
inline double ScanPlaneAltitude(const Pose& pose, const Eigen::Vector2d& p) {
  return pose.position.z() - p.x() * std::sin(pose.pitch) + p.y() * std::sin(pose.roll) * std::cos(pose.pitch);
}

inline Eigen::Vector2d WorldToBody2D(const Pose& pose, const Eigen::Vector2d& p) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double dx = p.x() - pose.position.x(), dy = p.y() - pose.position.y();
  return {c * dx + s * dy, -s * dx + c * dy};
}

}  // namespace uavm
