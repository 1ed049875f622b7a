// sensors.h — The simulated RPLIDAR-A3, RealSense D435 and Garmin rangefinders.
//
// Each model turns the scene seen from a sensor pose into what the real sensor reports
// (thesis 2.1, 6.3, 6.4): the LiDAR's two modes with their ranges, black surfaces and
// smoke behaviour, the depth camera's range, noise and smoke speckle, the rangefinders'
// limits. Randomness comes from the generator passed in, so a seed fixes every draw.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <random>

#include "drivers/sim/scene.h"
#include "engine/common/angles.h"
#include "engine/perception/depth_window_detector.h"
#include "engine/perception/laser_scan.h"

namespace uavm::sim {

enum class LidarMode { kSensitivity, kStability };  // indoor, outdoor
const char* ToString(LidarMode m);

struct LidarConfig {
  double rate_hz = 13.0;
  double resolution_sensitivity = DegToRad(0.3375);  // [rad]
  double resolution_stability = DegToRad(0.54);
  double range_white_sensitivity = 25.0;  // [m]
  double range_dark_sensitivity = 10.0;   // dark and black surfaces
  double range_white_stability = 20.0;    // dark surfaces at ~0 m, black invisible
  double range_min = 0.15;                // [m]
  double noise_sigma = 0.01;              // [m]
  // Smoke: a return survives with probability exp(-k * optical depth) (thesis 6.4: the
  // indoor mode keeps most returns in thick smoke, the outdoor mode loses the walls).
  double smoke_k_sensitivity = 0.05;
  double smoke_k_stability = 1.5;
  Eigen::Vector3d offset = Eigen::Vector3d(0.0, 0.0, 0.15);  // [m] on top, body frame
};

struct DepthCameraConfig {
  int width = 160, height = 90;       // the detector's working resolution; 1280 x 720 available
  double hfov = DegToRad(87.0);       // square pixels: 1280 x 720 gives 56.7 deg vertically
  double range_min = 0.105, range_max = 10.0;  // [m]
  double rate_hz = 15.0;
  double noise_k = 0.002;             // depth sigma = k * z^2 [m] (stereo)
  // Smoke: a pixel returns a spurious depth where its ray first scatters in the smoke,
  // the free path drawn with extinction k * density (thesis 6.3: thick smoke fills the
  // window with near returns).
  double smoke_k = 2.0;
  Eigen::Vector3d offset = Eigen::Vector3d(0.25, 0.0, 0.0);  // [m] at the front, body frame
};

struct RangefinderConfig {
  double range_min = 0.05, range_max = 40.0;  // [m] Garmin LIDAR-Lite v3
  double noise_sigma = 0.01;                  // [m]
  Eigen::Vector3d offset_up = Eigen::Vector3d(0.0, 0.0, 0.2);
  Eigen::Vector3d offset_down = Eigen::Vector3d(0.0, 0.0, -0.2);
};

// Per-pixel and per-beam noise: a small, fast generator seeded from the sensor's
// std::mt19937_64 once per frame, with normals from a quantile table (3.4 sigma tails).
// Deterministic like the rest; std::normal_distribution per pixel cost more than the
// rendering itself.
class FastNoise {
 public:
  explicit FastNoise(std::mt19937_64* seed_source);
  double Normal();   // N(0, 1)
  double Uniform();  // [0, 1)

 private:
  std::uint64_t Next();
  std::uint64_t s_[2];
  const double* table_;
};

// Body to world rotation: yaw about z, then pitch about y, then roll about x.
Eigen::Matrix3d BodyRotation(double roll, double pitch, double yaw);

// One RPLIDAR scan in the sensor's own convention: beam 0 points to the back of the UAV
// (angle_min = 0 there), bearings counter-clockwise; apply ApplyRplidarArrayConvention
// to get UAV-frame bearings. The scan plane is the body's xy-plane: it tilts with the UAV.
LaserScan RenderLidar(const Scene& scene, const Eigen::Vector3d& position, const Eigen::Matrix3d& body_to_world,
                      LidarMode mode, const LidarConfig& cfg, std::mt19937_64* rng);

// One depth frame from a camera at `pose` (optical frame: z forward, x right, y down).
// The boxes' faces are rasterised into a depth buffer (several times faster than a ray
// per pixel); every pixel's depth is that of the ray through the pixel centre.
DepthImage RenderDepth(const Scene& scene, const CameraPose& pose, const CameraIntrinsics& k,
                       const DepthCameraConfig& cfg, std::mt19937_64* rng);
// The same into `out`, reusing its storage and the caller's depth buffer `zbuf`, so that
// a simulator rendering every frame does not allocate.
void RenderDepthInto(const Scene& scene, const CameraPose& pose, const CameraIntrinsics& k,
                     const DepthCameraConfig& cfg, std::mt19937_64* rng, std::vector<double>* zbuf,
                     DepthImage* out);
// The same by casting one ray per pixel: the reference the rasteriser is tested against.
DepthImage RenderDepthRaycast(const Scene& scene, const CameraPose& pose, const CameraIntrinsics& k,
                              const DepthCameraConfig& cfg, std::mt19937_64* rng);

// Range along `dir` (unit, world) from `origin`, or NaN without a return in range.
double RenderRangefinder(const Scene& scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                         const RangefinderConfig& cfg, std::mt19937_64* rng);

}  // namespace uavm::sim
