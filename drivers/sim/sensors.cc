// sensors.cc — Ray-cast sensor models.
#include "drivers/sim/sensors.h"

#include <cmath>
#include <limits>

namespace uavm::sim {

const char* ToString(LidarMode m) { return m == LidarMode::kSensitivity ? "sensitivity" : "stability"; }

Eigen::Matrix3d BodyRotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

LaserScan RenderLidar(const Scene& scene, const Eigen::Vector3d& position, const Eigen::Matrix3d& body_to_world,
                      LidarMode mode, const LidarConfig& cfg, std::mt19937_64* rng) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const bool indoor = mode == LidarMode::kSensitivity;
  const double res = indoor ? cfg.resolution_sensitivity : cfg.resolution_stability;
  const int n = static_cast<int>(std::lround(kTwoPi / res));
  LaserScan scan;
  scan.angle_min = 0.0;  // the array starts at the back (sensor convention)
  scan.angle_increment = kTwoPi / n;
  scan.range_min = cfg.range_min;
  scan.range_max = indoor ? cfg.range_white_sensitivity : cfg.range_white_stability;
  scan.ranges.assign(n, kInf);
  const double max_range = scan.range_max;
  const double smoke_k = indoor ? cfg.smoke_k_sensitivity : cfg.smoke_k_stability;
  std::normal_distribution<double> noise(0.0, cfg.noise_sigma);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const Eigen::Vector3d origin = position + body_to_world * cfg.offset;
  const Eigen::Vector3d ex = body_to_world.col(0), ey = body_to_world.col(1);
  for (int i = 0; i < n; ++i) {
    // Sensor bearing 0 is the UAV's back: body bearing = sensor bearing + pi.
    const double b = scan.angle_min + i * scan.angle_increment + kPi;
    const Eigen::Vector3d dir = std::cos(b) * ex + std::sin(b) * ey;
    SceneHit hit;
    // Draw the noise for every beam, hit or not, so that one beam's outcome does not
    // shift the random stream of the others.
    const double e = noise(*rng), u = uniform(*rng);
    if (!scene.Cast(origin, dir, max_range, &hit)) continue;
    if (hit.surface == Surface::kBlack && !indoor) continue;       // absorbed in outdoor mode
    if (hit.surface != Surface::kWhite && (!indoor || hit.range > cfg.range_dark_sensitivity)) continue;
    if (indoor && scene.Sunlit(origin, dir, hit)) continue;        // blinded by direct sunlight
    if (!scene.compiled().smoke.empty()) {
      const SmokeAlongRay s = scene.Smoke(origin, dir, hit.range);
      if (s.optical_depth > 0.0 && u > std::exp(-smoke_k * s.optical_depth)) continue;
    }
    const double r = hit.range + e;
    if (r < cfg.range_min) continue;
    scan.ranges[i] = r;
  }
  return scan;
}

DepthImage RenderDepth(const Scene& scene, const CameraPose& pose, const CameraIntrinsics& k,
                       const DepthCameraConfig& cfg, std::mt19937_64* rng) {
  DepthImage img;
  img.width = cfg.width;
  img.height = cfg.height;
  img.depth.assign(static_cast<std::size_t>(cfg.width) * cfg.height, 0.0f);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const bool smoky = !scene.compiled().smoke.empty();
  const Eigen::Vector3d fwd = pose.rotation.col(2);
  for (int y = 0; y < cfg.height; ++y) {
    for (int x = 0; x < cfg.width; ++x) {
      const Eigen::Vector3d ray_opt((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0);
      const double len = ray_opt.norm();
      const Eigen::Vector3d dir = pose.rotation * (ray_opt / len);
      const double max_range = cfg.range_max * len;  // the depth limit is along the optical axis
      const double e = noise(*rng), u = uniform(*rng);
      SceneHit hit;
      double range = std::numeric_limits<double>::infinity();
      if (scene.Cast(pose.position, dir, max_range, &hit)) range = hit.range;
      if (smoky) {
        // Stereo matching locks onto the smoke where the ray first scatters: a free path
        // drawn from the smoke's extinction. Dense smoke so returns a false surface just
        // inside the smoke front (thesis 6.3: the window looks filled); thin smoke
        // scatters few rays, spread deeper.
        const SmokeAlongRay s = scene.Smoke(pose.position, dir, std::min(range, max_range));
        if (s.first_density > 0.0) {
          const double free_path = -std::log(std::max(u, 1e-300)) / (cfg.smoke_k * s.first_density);
          const double at = s.first_entry + free_path;
          if (at < s.first_exit && at < range) range = at;
        }
      }
      if (!std::isfinite(range)) continue;
      double depth = range * dir.dot(fwd);
      if (depth < cfg.range_min || depth > cfg.range_max) continue;
      depth += e * cfg.noise_k * depth * depth;
      img.depth[static_cast<std::size_t>(y) * cfg.width + x] = static_cast<float>(depth);
    }
  }
  return img;
}

double RenderRangefinder(const Scene& scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                         const RangefinderConfig& cfg, std::mt19937_64* rng) {
  std::normal_distribution<double> noise(0.0, cfg.noise_sigma);
  const double e = noise(*rng);
  SceneHit hit;
  if (!scene.Cast(origin, dir, cfg.range_max, &hit)) return std::numeric_limits<double>::quiet_NaN();
  const double r = hit.range + e;
  if (r < cfg.range_min) return std::numeric_limits<double>::quiet_NaN();
  return r;
}

}  // namespace uavm::sim
