// planar_scene.cc — Segment scenes and brute-force 2D ray casting for tests.
#include "drivers/synthetic/planar_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/common/angles.h"

namespace uavm::synthetic {

void AddWall(std::vector<PlanarSegment>* scene, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
             std::vector<Opening> openings, Surface surface) {
  const double len = (b - a).norm();
  const Eigen::Vector2d dir = (b - a) / len;
  std::sort(openings.begin(), openings.end(),
            [](const Opening& x, const Opening& y) { return x.from < y.from; });
  double at = 0.0;
  for (const Opening& o : openings) {
    if (o.from > at) scene->push_back({a + at * dir, a + o.from * dir, surface});
    if (o.covered) scene->push_back({a + o.from * dir, a + o.to * dir, Surface::kBlack});
    at = std::max(at, o.to);
  }
  if (at < len) scene->push_back({a + at * dir, b, surface});
}

PlanarScannerModel PlanarScannerModel::Sensitivity() { return {}; }

PlanarScannerModel PlanarScannerModel::Stability() {
  PlanarScannerModel m;
  m.beams = 667;  // 360 / 0.54
  m.range_max = 20.0;
  m.range_max_dark = 0.0;
  m.black_visible = false;
  return m;
}

LaserScan CastPlanarScan(const std::vector<PlanarSegment>& scene, const Pose& uav,
                         const PlanarScannerModel& model, std::mt19937_64* rng) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  LaserScan scan;
  scan.angle_min = model.angle_min;
  scan.angle_increment = kTwoPi / model.beams;
  scan.range_max = std::max(model.range_max, model.range_max_dark);
  scan.ranges.assign(model.beams, kInf);
  std::normal_distribution<double> noise(0.0, model.range_noise_sigma);
  const Eigen::Vector2d o = uav.position.head<2>();
  for (int i = 0; i < model.beams; ++i) {
    const double bearing = uav.yaw + scan.angle_min + i * scan.angle_increment;
    const Eigen::Vector2d u(std::cos(bearing), std::sin(bearing));
    double best = kInf;
    Surface hit = Surface::kWhite;
    for (const PlanarSegment& s : scene) {
      const Eigen::Vector2d e = s.b - s.a;
      const double det = u.x() * (-e.y()) + e.x() * u.y();
      if (std::abs(det) < 1e-12) continue;
      const Eigen::Vector2d w = s.a - o;
      const double t = (w.x() * (-e.y()) + e.x() * w.y()) / det;  // along the ray
      const double k = (u.x() * w.y() - u.y() * w.x()) / det;     // along the segment
      if (t > 1e-9 && k >= 0.0 && k <= 1.0 && t < best) {
        best = t;
        hit = s.surface;
      }
    }
    if (!std::isfinite(best)) continue;
    const bool dark = hit != Surface::kWhite;
    if (hit == Surface::kBlack && !model.black_visible) continue;  // absorbed: no return
    if (best > (dark ? model.range_max_dark : model.range_max)) continue;
    if (rng && model.range_noise_sigma > 0.0) best += noise(*rng);
    scan.ranges[i] = best;
  }
  return scan;
}

}  // namespace uavm::synthetic
