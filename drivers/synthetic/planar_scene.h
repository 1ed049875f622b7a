// planar_scene.h — A 2D scene of wall segments and the scans a 2D LiDAR takes in it.
//
// Analytic ground truth for detector tests and the demo: walls are segments in the scan
// plane, openings are gaps (or black covers) cut into them. The scanner model follows the
// RPLIDAR-A3's two modes (thesis Table 2.1): sensitivity sees black and dark surfaces to
// 10 m, stability does not see black at all. The full simulator (drivers/sim) is 3D.
#pragma once

#include <Eigen/Core>
#include <random>
#include <vector>

#include "engine/common/pose.h"
#include "engine/perception/laser_scan.h"

namespace uavm::synthetic {

enum class Surface { kWhite, kDark, kBlack };

struct PlanarSegment {
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();  // [m] world
  Surface surface = Surface::kWhite;
};

// A gap in a wall, `from`..`to` metres along it from its start; a covered opening is
// closed by a black cover in the wall plane.
struct Opening {
  double from = 0.0, to = 0.0;
  bool covered = false;
};

// Appends the pieces of the wall a->b that remain around the openings.
void AddWall(std::vector<PlanarSegment>* scene, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
             std::vector<Opening> openings = {}, Surface surface = Surface::kWhite);

struct PlanarScannerModel {
  int beams = 1067;                  // 360 deg / 0.3375 deg
  double angle_min = -3.14159265358979323846;  // [rad] bearing of beam 0 in the UAV frame
  double range_max = 25.0;           // [m] white surfaces
  double range_max_dark = 10.0;      // [m] dark and (when visible) black surfaces
  bool black_visible = true;
  double range_noise_sigma = 0.0;    // [m]

  static PlanarScannerModel Sensitivity();  // indoor mode: 0.3375 deg, 25 m / 10 m, sees black
  static PlanarScannerModel Stability();    // outdoor mode: 0.54 deg, 20 m, black invisible
};

// One scan from `uav` (the scan plane is the world xy-plane at the UAV; tilt ignored).
// Without `rng` the ranges are exact.
LaserScan CastPlanarScan(const std::vector<PlanarSegment>& scene, const Pose& uav,
                         const PlanarScannerModel& model, std::mt19937_64* rng = nullptr);

}  // namespace uavm::synthetic
