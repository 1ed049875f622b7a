// depth_scene.cc — Per-pixel ray casting of walls with openings.
#include "drivers/synthetic/depth_scene.h"

#include <cmath>
#include <limits>

namespace uavm::synthetic {

WindowGeometry SceneWall::Window(int i) const {
  const WallOpening& o = openings.at(i);
  WindowGeometry g;
  const Eigen::Vector3d left(-std::sin(yaw), std::cos(yaw), 0.0);
  g.center = center + o.offset * left;
  g.center.z() = o.z_center;
  g.yaw = yaw;
  g.width = o.width;
  g.height = o.height;
  return g;
}

DepthImage RenderDepth(const DepthScene& scene, const CameraIntrinsics& k, int width, int height,
                       const CameraPose& pose, double max_range, double noise_sigma,
                       std::mt19937_64* rng) {
  DepthImage img;
  img.width = width;
  img.height = height;
  img.depth.assign(static_cast<std::size_t>(width) * height, 0.0f);
  std::normal_distribution<double> noise(0.0, noise_sigma);
  const Eigen::Vector3d cam = pose.position;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const Eigen::Vector3d ray_opt((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0);  // z = 1
      const Eigen::Vector3d dir = pose.rotation * ray_opt;
      double best = std::numeric_limits<double>::infinity();  // in units of optical depth
      for (const SceneWall& w : scene.walls) {
        const Eigen::Vector3d n(std::cos(w.yaw), std::sin(w.yaw), 0.0);
        const double denom = n.dot(dir);
        if (std::abs(denom) < 1e-12) continue;
        const double t = n.dot(w.center - cam) / denom;
        if (t <= 0.0 || t >= best) continue;
        const Eigen::Vector3d q = cam + t * dir - w.center;
        const double a = -std::sin(w.yaw) * q.x() + std::cos(w.yaw) * q.y();
        const double b = q.z();
        if (std::abs(a) > 0.5 * w.width || std::abs(b) > 0.5 * w.height) continue;
        bool in_opening = false;
        for (const WallOpening& o : w.openings) {
          in_opening = in_opening || (std::abs(a - o.offset) < 0.5 * o.width &&
                                      std::abs(q.z() + w.center.z() - o.z_center) < 0.5 * o.height);
        }
        if (!in_opening) best = t;
      }
      if (scene.ground && dir.z() < -1e-9) {
        const double t = (scene.ground_z - cam.z()) / dir.z();
        if (t > 0.0 && t < best) best = t;
      }
      if (!std::isfinite(best)) continue;
      const double range = best * dir.norm();
      if (range > max_range) continue;
      double depth = best;  // ray_opt has z = 1, so t is the optical depth
      if (rng && noise_sigma > 0.0) depth += noise(*rng) * depth * depth;  // stereo error ~ z^2
      img.depth[static_cast<std::size_t>(y) * width + x] = static_cast<float>(depth);
    }
  }
  return img;
}

}  // namespace uavm::synthetic
