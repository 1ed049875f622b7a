// window_geometry.h — A rectangular window in a vertical wall, and what is known a priori.
//
// A window is the thesis' state (3.25) read as geometry: centre C, yaw phi of its normal
// (rotation about z of the normal's xy projection), width w and height h. Windows are
// assumed vertical and untilted (thesis 3.3.2). Which way the normal points is a
// convention of the estimate; "left" and "right" are as seen looking along the normal.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace uavm {

struct WindowGeometry {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // [m] world frame
  double yaw = 0.0;     // [rad] phi: direction of the normal in the xy-plane
  double width = 0.0;   // [m] w
  double height = 0.0;  // [m] h

  Eigen::Vector2d Normal2D() const { return {std::cos(yaw), std::sin(yaw)}; }
  // Unit vector along the window's horizontal edge, to the left when looking along
  // the normal.
  Eigen::Vector2d Left2D() const { return {-std::sin(yaw), std::cos(yaw)}; }
  Eigen::Vector2d LeftEdge2D() const { return center.head<2>() + 0.5 * width * Left2D(); }
  Eigen::Vector2d RightEdge2D() const { return center.head<2>() - 0.5 * width * Left2D(); }
};

// An opening a scan found closed (a surface across it: a black cover seen by the LiDAR's
// sensitivity mode): the vertical rectangle from e1 to e2 [m, world xy] between z_min
// and z_max [m]. The command check refuses trajectories that cross it.
struct ClosedOpening {
  Eigen::Vector2d e1 = Eigen::Vector2d::Zero();
  Eigen::Vector2d e2 = Eigen::Vector2d::Zero();
  double z_min = 0.0, z_max = 0.0;
  int estimate_id = -1;  // the window estimate it is; -1 for a dark gap (no estimate)
};

// What is known of a building's windows before flight (thesis 3.2.3): sizes and the
// altitude of their centres, in the frame the UAV altitude is estimated in.
struct AprioriWindow {
  double width = 0.0;     // [m] w_w
  double height = 0.0;    // [m] w_h
  double altitude = 0.0;  // [m] c_z of the window centre
};

}  // namespace uavm
