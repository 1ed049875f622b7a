// pose.h — The UAV pose in the world frame and the planar transforms the 2D LiDAR needs.
//
// World frame: x east-ish, y north-ish, z up (ENU-like, as in the MRS system). The UAV
// body frame: x forward, y left, z up. The LiDAR is assumed mounted at the body origin
// and level; tilt is handled by the altitude tolerances (h_tol) rather than by
// re-projecting the scan, as in the thesis.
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

inline Eigen::Vector2d WorldToBody2D(const Pose& pose, const Eigen::Vector2d& p) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double dx = p.x() - pose.position.x(), dy = p.y() - pose.position.y();
  return {c * dx + s * dy, -s * dx + c * dy};
}

}  // namespace uavm
