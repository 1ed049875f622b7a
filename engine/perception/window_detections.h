// window_detections.h — What the window detectors report to the estimator.
//
// Both detections are in the world frame. A LiDAR detection is a pair of edge points in
// the scan plane (thesis 3.2); a depth detection is a rectangle with per-edge validity
// (thesis 3.1). Normals point away from the UAV that saw the window, so a window seen
// from inside has the opposite normal to the same window seen from outside.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>

namespace uavm {

// z_lidar of eq. 3.36: [c_x, c_y, phi, w].
struct LidarMeasurement {
  double cx = 0.0, cy = 0.0, phi = 0.0, w = 0.0;
};

struct LidarWindowDetection {
  // Edge points [m] in the world xy-plane, ordered so that the normal of eq. 3.39 points
  // away from the UAV.
  Eigen::Vector2d e1 = Eigen::Vector2d::Zero();
  Eigen::Vector2d e2 = Eigen::Vector2d::Zero();
  double z = 0.0;            // [m] altitude of the window centre it matched (estimate or a-priori)
  double scan_z = 0.0;       // [m] altitude of the scan plane
  int estimate_id = -1;      // Alg. 3: the estimate these edges were linked to; -1 for Alg. 4
  int apriori_index = -1;    // Alg. 4: index of the a-priori window whose width matched
  int beam1 = -1, beam2 = -1;
  // Quantisation variance of each edge along its wall [m^2]: the beams are a spacing
  // apart on the wall, so an edge is known to within that spacing (variance s^2 / 12).
  double edge_var1 = 0.0, edge_var2 = 0.0;
  // Taken from inside the building (LidarScanContext::inside): such a pair may be an
  // interior doorway as well as a window (WindowEstimatorParams: an estimate is safe only
  // once the LiDAR saw it from outside).
  bool inside = false;
  // Alg. 4: another a-priori window at another altitude fits as well (the scan plane
  // crosses both): `z` may be the wrong one's. Such a pair does not start an estimate.
  bool altitude_ambiguous = false;
  // A free part of a wider opening, cut by returns inside it (CheckOpening: an obstacle
  // close behind, a mullion). Its width is not the window's: `apriori_index` and `z` are
  // those of the whole opening the detector's pair matched.
  bool part = false;

  // Eq. 3.37-3.40.
  LidarMeasurement Measurement() const {
    LidarMeasurement m;
    m.cx = 0.5 * (e1.x() + e2.x());
    m.cy = 0.5 * (e1.y() + e2.y());
    m.phi = std::atan2(e1.y() - e2.y(), e1.x() - e2.x()) + 1.5707963267948966;
    if (m.phi > 3.141592653589793) m.phi -= 6.283185307179586;
    m.w = (e1 - e2).norm();
    return m;
  }
};

// Which edges of the rectangle the depth camera saw; an edge cut by the image border is
// not valid (thesis Fig. 3.7).
struct EdgeValidity {
  bool top = false, left = false, right = false, bottom = false;
  bool All() const { return top && left && right && bottom; }
  int Count() const { return int(top) + int(left) + int(right) + int(bottom); }
};

struct DepthWindowDetection {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // [m] centre of the seen rectangle
  // [m] top-left, top-right, bottom-right, bottom-left, as seen from the camera.
  std::array<Eigen::Vector3d, 4> corners{};
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  // unit, pointing away from the UAV
  double distance = 0.0;  // [m] d_win, camera to centre
  double width = 0.0;     // [m] of the seen rectangle (the full window only if left and right are valid)
  double height = 0.0;    // [m] of the seen rectangle (the full window only if top and bottom are valid)
  EdgeValidity valid;

  enum Corner { kTopLeft = 0, kTopRight = 1, kBottomRight = 2, kBottomLeft = 3 };
};

}  // namespace uavm
