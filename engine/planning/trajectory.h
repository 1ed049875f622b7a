// trajectory.h — Trajectory references for the MPC tracker, and constant-speed lines.
//
// A reference is a list of (x, y, z, heading) set-points a constant dt apart (the MRS
// TrajectoryReference shape, dt = 0.2 s by default); the tracker's speed follows from
// the spacing of the points (thesis 2.2.1, 4.1.2). Capacity is fixed so that a 50 Hz
// planner can rebuild its reference every tick without allocating.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>

namespace uavm {

struct TrajectoryPoint {
  double x = 0.0, y = 0.0, z = 0.0;  // [m] world frame
  double heading = 0.0;              // [rad]
};

struct TrajectoryReference {
  static constexpr int kMaxPoints = 200;  // 40 s at 0.2 s
  double dt = 0.2;                        // [s]
  int size = 0;
  std::array<TrajectoryPoint, kMaxPoints> points{};

  bool empty() const { return size == 0; }
  const TrajectoryPoint& back() const { return points[size - 1]; }
  bool Push(const TrajectoryPoint& p);  // false when full
  void Clear() { size = 0; }
};

// How each point's heading is chosen.
struct HeadingRule {
  enum class Kind { kFixed, kFacePoint } kind = Kind::kFixed;
  double heading = 0.0;                                 // kFixed: eq. 4.8
  Eigen::Vector2d point = Eigen::Vector2d::Zero();      // kFacePoint: eq. 4.12
  static HeadingRule Fixed(double h) { return {Kind::kFixed, h, Eigen::Vector2d::Zero()}; }
  static HeadingRule Facing(const Eigen::Vector2d& p) { return {Kind::kFacePoint, 0.0, p}; }
};

struct LineTrajectoryParams {
  double v_des = 0.5;  // [m/s]
  double dt = 0.2;     // [s] sampling step of the tracker
  int max_points = TrajectoryReference::kMaxPoints;  // longer lines are cut (replanned anyway)
  // eq. 4.16: hold this altitude at every point instead of interpolating to the goal's.
  std::optional<double> constant_altitude;
};

// Eq. 4.1-4.8: points U + i * (P_g - U) * alpha, alpha = v_des dt / s, for i = 1, 2, ...
// while they stay short of the goal, then the goal itself; so consecutive points are
// exactly v_des * dt apart except the last step, which is shorter. A goal closer than a
// millimetre gives the goal alone. Returns false on non-finite input or v_des/dt <= 0,
// leaving `out` empty.
bool SampleLineTrajectory(const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                          const HeadingRule& heading, const LineTrajectoryParams& params,
                          TrajectoryReference* out);

}  // namespace uavm
