// uav_model.h — A multirotor that tracks trajectory references like the MRS MPC tracker.
//
// The reference's points are set-points dt apart starting at the time it was received
// (the MRS TrajectoryReference with fly_now); the desired position is interpolated between
// them and the last one is held. A PD law with velocity feed-forward on the *estimated*
// position (so localisation and altitude-filter errors move the real UAV) gives an
// acceleration, limited in norm; velocity and yaw rate are limited too. Tilt follows the
// horizontal acceleration, as it does on a multirotor.
#pragma once

#include <Eigen/Core>

#include "engine/planning/trajectory.h"

namespace uavm::sim {

struct UavLimits {
  double v_max_xy = 3.0;       // [m/s]
  double v_max_z = 1.5;        // [m/s]
  double a_max = 2.5;          // [m/s^2]
  double yaw_rate_max = 1.5;   // [rad/s]
  double kp = 2.0;             // [1/s^2] position gain
  double kd = 2.8;             // [1/s] velocity gain (about critically damped)
  double k_yaw = 3.0;          // [1/s]
};

struct UavState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  double yaw = 0.0, roll = 0.0, pitch = 0.0;
};

class UavModel {
 public:
  // References with a sampling step outside these are ignored (the previous one is kept).
  static constexpr double kMinReferenceDt = 1e-3;  // [s]
  static constexpr double kMaxReferenceDt = 60.0;  // [s]
  static constexpr double kMaxStep = 1.0;          // [s] longer Steps are cut to this

  explicit UavModel(const UavLimits& limits = {}) : limits_(limits) {}

  void Reset(const Eigen::Vector3d& position, double yaw);
  // A new reference replaces the old one from time t.
  void SetReference(const TrajectoryReference& ref, double t);
  // Hold the given position and heading.
  void Hold(const Eigen::Vector3d& position, double yaw);

  // Advances by dt (nothing when dt is not > 0 or an input not finite). `estimate` is where the UAV believes it is (the truth plus
  // localisation error); `disturbance` an external acceleration (wind) [m/s^2].
  void Step(double t, double dt, const Eigen::Vector3d& estimate, double yaw_estimate,
            const Eigen::Vector3d& disturbance);

  const UavState& state() const { return state_; }
  // The set-point at time t: position, velocity feed-forward and heading.
  void Desired(double t, Eigen::Vector3d* p, Eigen::Vector3d* v, double* heading) const;

 private:
  UavLimits limits_;
  UavState state_;
  TrajectoryReference ref_;
  double ref_time_ = 0.0;
};

}  // namespace uavm::sim
