// depth_scene.h — Rectangular walls with openings, rendered as depth images.
//
// Ground truth for the depth window detector: each wall is a vertical rectangle with
// rectangular openings; the renderer casts one ray per pixel and reports depth along
// the optical axis, 0 where nothing is hit within range.
#pragma once

#include <Eigen/Core>
#include <random>
#include <vector>

#include "engine/common/window_geometry.h"
#include "engine/perception/depth_window_detector.h"

namespace uavm::synthetic {

struct WallOpening {
  double offset = 0.0;    // [m] of its centre along the wall's left axis from the wall centre
  double z_center = 0.0;  // [m] world altitude of its centre
  double width = 0.0, height = 0.0;
};

// A vertical rectangle; yaw is the direction of its normal, "left" as seen looking along it.
struct SceneWall {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  double width = 0.0, height = 0.0;
  std::vector<WallOpening> openings;

  // The opening as a window in the thesis' terms (normal = the wall's).
  WindowGeometry Window(int i) const;
};

struct DepthScene {
  std::vector<SceneWall> walls;
  bool ground = false;  // an infinite floor at ground_z
  double ground_z = 0.0;
};

DepthImage RenderDepth(const DepthScene& scene, const CameraIntrinsics& k, int width, int height,
                       const CameraPose& pose, double max_range = 10.0, double noise_sigma = 0.0,
                       std::mt19937_64* rng = nullptr);

}  // namespace uavm::synthetic
