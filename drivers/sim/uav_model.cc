// uav_model.cc — Reference interpolation and limited second-order tracking.
#include "drivers/sim/uav_model.h"

#include <algorithm>
#include <cmath>

#include "engine/common/angles.h"

namespace uavm::sim {

void UavModel::Reset(const Eigen::Vector3d& position, double yaw) {
  state_ = UavState();
  state_.position = position;
  state_.yaw = yaw;
  Hold(position, yaw);
}

void UavModel::SetReference(const TrajectoryReference& ref, double t) {
  // A reference the engine would have refused (the engine checks; this is the tracker's
  // own guard, as a real tracker has): the previous one stays.
  if (ref.empty() || ref.size > TrajectoryReference::kMaxPoints || !std::isfinite(t)) return;
  if (!std::isfinite(ref.dt) || ref.dt < kMinReferenceDt || ref.dt > kMaxReferenceDt) return;
  for (int i = 0; i < ref.size; ++i) {
    const TrajectoryPoint& q = ref.points[i];
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) || !std::isfinite(q.heading)) return;
  }
  ref_ = ref;
  ref_time_ = t;
}

void UavModel::Hold(const Eigen::Vector3d& position, double yaw) {
  ref_.Clear();
  ref_.Push({position.x(), position.y(), position.z(), yaw});
  ref_time_ = 0.0;
}

void UavModel::Desired(double t, Eigen::Vector3d* p, Eigen::Vector3d* v, double* heading) const {
  const double s = std::max(0.0, (t - ref_time_) / ref_.dt);
  auto at = [&](int k) {
    const TrajectoryPoint& q = ref_.points[std::clamp(k, 0, ref_.size - 1)];
    return Eigen::Vector3d(q.x, q.y, q.z);
  };
  // Past the last point (or no number at all): hold it. Compared as a double, so the
  // index below is never a double out of int's range.
  if (!(s < static_cast<double>(ref_.size - 1))) {
    *p = at(ref_.size - 1);
    v->setZero();
    *heading = ref_.back().heading;
    return;
  }
  const int i = static_cast<int>(std::floor(s));
  const double f = s - i;
  const Eigen::Vector3d a = at(i), b = at(i + 1);
  *p = a + f * (b - a);
  *v = (b - a) / ref_.dt;
  const double ha = ref_.points[i].heading, hb = ref_.points[i + 1].heading;
  *heading = WrapAngle(ha + f * AngleDifference(hb, ha));
}

void UavModel::Step(double t, double dt, const Eigen::Vector3d& estimate, double yaw_estimate,
                    const Eigen::Vector3d& disturbance) {
  // A step of no time, of no number or of more than a second is not physics.
  if (!(dt > 0.0) || !std::isfinite(t) || !estimate.allFinite() || !std::isfinite(yaw_estimate) ||
      !disturbance.allFinite())
    return;
  dt = std::min(dt, kMaxStep);
  Eigen::Vector3d p_des, v_des;
  double heading = 0.0;
  Desired(t, &p_des, &v_des, &heading);
  Eigen::Vector3d a = limits_.kp * (p_des - estimate) + limits_.kd * (v_des - state_.velocity);
  if (a.norm() > limits_.a_max) a *= limits_.a_max / a.norm();
  state_.acceleration = a + disturbance;
  state_.velocity += state_.acceleration * dt;
  const double vxy = state_.velocity.head<2>().norm();
  if (vxy > limits_.v_max_xy) state_.velocity.head<2>() *= limits_.v_max_xy / vxy;
  state_.velocity.z() = std::clamp(state_.velocity.z(), -limits_.v_max_z, limits_.v_max_z);
  state_.position += state_.velocity * dt;
  const double rate = std::clamp(limits_.k_yaw * AngleDifference(heading, yaw_estimate), -limits_.yaw_rate_max,
                                 limits_.yaw_rate_max);
  state_.yaw = WrapAngle(state_.yaw + rate * dt);
  // Tilt that produces the horizontal acceleration (FLU body frame: positive pitch is nose
  // down and accelerates forward; positive roll accelerates to the right).
  const double c = std::cos(state_.yaw), s = std::sin(state_.yaw);
  const double a_fwd = c * state_.acceleration.x() + s * state_.acceleration.y();
  const double a_left = -s * state_.acceleration.x() + c * state_.acceleration.y();
  constexpr double g = 9.81;
  state_.pitch = std::atan2(a_fwd, g);
  state_.roll = std::atan2(-a_left, g);
}

}  // namespace uavm::sim
