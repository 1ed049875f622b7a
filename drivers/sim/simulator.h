// simulator.h — The built-in simulator: a world, a UAV, its sensors, collisions, time.
//
// Deterministic for a seed: every random draw comes from generators seeded from it, one
// per sensor, so switching a sensor off does not change what the others see. The caller
// drives it step by step (C++ tests) or through the engine host (`uavm sim`): send a
// trajectory reference or hover, step, take the sensor data that became due.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "drivers/sim/scene.h"
#include "drivers/sim/sensors.h"
#include "drivers/sim/uav_model.h"
#include "engine/planning/trajectory.h"

namespace uavm::sim {

struct LocalisationConfig {
  bool exact = false;              // report the true pose
  // Gauss-Markov position error per horizontal axis: GPS-like outside, SLAM-like inside.
  double sigma_outside = 0.15;     // [m]
  double sigma_inside = 0.02;      // [m]
  double correlation_time = 20.0;  // [s]
  double sigma_yaw = 0.005;        // [rad] white
  // Gauss-Markov error of the velocity estimate per axis (an estimator differentiating a
  // noisy position drifts slowly around the truth): outside / inside.
  double sigma_velocity_outside = 0.10;  // [m/s]
  double sigma_velocity_inside = 0.03;   // [m/s]
  double velocity_correlation_time = 1.0;  // [s]
  // The altitude the tracker flies on is the estimate the engine sends back
  // (SetAltitudeEstimate: its altitude filter over the simulated rangefinders) plus the
  // ground's altitude, as on a real UAV; off, or before any estimate: the true altitude.
  bool altitude_from_filter = true;
};

struct WindConfig {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();  // [m/s^2] steady drag of the mean wind
  double sigma = 0.0;              // [m/s^2] gust acceleration (Ornstein-Uhlenbeck), 0 = calm
  double correlation_time = 2.0;   // [s]
  // [s] the tracker compensates the disturbance it estimates, a first-order lag of the
  // true one (the MRS controllers estimate external forces the same way): a steady wind
  // leaves no steady offset, gusts faster than this do. <= 0: no compensation.
  double compensation_time = 1.0;
};

struct SimConfig {
  double physics_dt = 0.01;        // [s]
  LidarConfig lidar;
  LidarMode lidar_mode = LidarMode::kStability;
  DepthCameraConfig depth;
  bool depth_enabled = true;
  RangefinderConfig rangefinder;
  double rangefinder_rate_hz = 50.0;
  UavLimits uav;
  LocalisationConfig localisation;
  WindConfig wind;
  Eigen::Vector3d body_half = Eigen::Vector3d(0.4, 0.4, 0.225);  // [m] 0.8 x 0.8 x 0.45 m
  double clearance_search = 3.0;   // [m] clearances beyond this are reported as this
};

struct SimScan {
  double stamp = 0.0;
  LaserScan scan;   // sensor convention: apply ApplyRplidarArrayConvention
  LidarMode mode = LidarMode::kStability;
  Pose pose;        // the UAV pose estimate when it was taken
  Pose truth;       // and the true pose (for scoring from the truth; never to the engine)
};

struct SimDepthFrame {
  double stamp = 0.0;
  DepthImage image;
  CameraIntrinsics intrinsics;
  CameraPose camera;  // from the pose estimate
};

struct SimRangefinders {
  double stamp = 0.0;
  double lower = 0.0, upper = 0.0;  // [m], NaN = no return
  double roll = 0.0, pitch = 0.0;
};

struct Collision {
  double time = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

class Simulator {
 public:
  // The world's `wind` and `localisation`, where it has them, replace the config's.
  Simulator(const World& world, const SimConfig& config, std::uint64_t seed);

  // One physics step; sensors due in it are rendered and kept until taken.
  void Step();
  void RunFor(double seconds);

  // Commands.
  void SetReference(const TrajectoryReference& ref);
  void Hover();  // hold the estimated position
  void HoldAt(const Eigen::Vector3d& position, double yaw);  // hold this point (estimate's frame)
  void SetLidarMode(LidarMode mode) { lidar_mode_ = mode; }
  // The engine's altitude filter output [m above the ground] (see altitude_from_filter).
  void SetAltitudeEstimate(double altitude) { altitude_estimate_ = altitude; }

  // Sensor data that became due since last taken (the latest of each).
  std::optional<SimScan> TakeScan();
  std::optional<SimDepthFrame> TakeDepthFrame();
  std::optional<SimRangefinders> TakeRangefinders();

  double time() const { return t_; }
  const UavState& truth() const { return uav_.state(); }
  Pose TruePose() const;
  Pose EstimatedPose() const;
  // The localisation's velocity estimate: the truth plus its own error (never the truth
  // itself, unless localisation.exact).
  Eigen::Vector3d EstimatedVelocity() const;
  double altitude_estimate() const { return altitude_estimate_; }
  LidarMode lidar_mode() const { return lidar_mode_; }
  bool TrulyInside() const;  // a ceiling within 10 m above

  const std::vector<Collision>& collisions() const { return collisions_; }
  double min_clearance() const { return min_clearance_; }
  // At the last check (every step within 1 m of a surface, less often farther away).
  double clearance() const { return clearance_; }
  const Scene& scene() const { return scene_; }
  const SimConfig& config() const { return config_; }
  const std::vector<WorldWindow>& windows() const { return scene_.compiled().windows; }
  CameraIntrinsics DepthIntrinsics() const;

 private:
  void UpdateLocalisation(double dt);
  void RenderDueSensors();

  SimConfig config_;
  Scene scene_;
  UavModel uav_;
  double altitude_estimate_;  // NaN until the engine sends one
  LidarMode lidar_mode_;
  double t_ = 0.0;
  long steps_ = 0;
  std::mt19937_64 rng_lidar_, rng_depth_, rng_range_, rng_loc_, rng_wind_, rng_velocity_;
  Eigen::Vector2d loc_error_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d velocity_error_ = Eigen::Vector3d::Zero();
  double yaw_error_ = 0.0;
  Eigen::Vector3d wind_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d wind_compensated_ = Eigen::Vector3d::Zero();  // the tracker's estimate of it
  double next_scan_ = 0.0, next_depth_ = 0.0, next_range_ = 0.0;
  std::optional<SimScan> scan_;
  std::optional<SimDepthFrame> depth_;
  SimDepthFrame depth_scratch_;   // rendered into, then swapped into depth_
  std::vector<double> zbuf_;
  std::optional<SimRangefinders> range_;
  std::vector<Collision> collisions_;
  bool in_contact_ = false;
  // [m/s] bound on any body point's speed: 3 m/s flight, wind, and the corners turning
  // at the 1.5 rad/s yaw limit; [m] clearances below this are checked every step (the
  // closest passes of the missions are 0.2-0.45 m; indoors at 1.5 m from the walls the
  // check then runs every 10th step).
  static constexpr double kBodySpeedBound = 6.0, kExactBelow = 0.5;
  long next_clearance_step_ = 0;
  double min_clearance_, clearance_;
};

}  // namespace uavm::sim
