// facade_scans.h — The full-circle scan of a facade with a gap the dark-gap and
// closed-opening tests look at, and the pose it is taken from.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "engine/common/angles.h"
#include "engine/common/pose.h"
#include "engine/perception/laser_scan.h"

namespace uavm::test {

// A 1067-beam scan from the origin of a facade y = 5: beams towards the opening
// (x in [-1, 1]) return at y = `through` (the room behind, a cover at the line, or none:
// infinity); the wall beside it returns at y = 5 when `wall` (else: a sunlit facade seen in
// the sensitivity mode, no return).
inline PreparedScan FacadeWithGap(double through, bool wall) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  PreparedScan s;
  const int n = 1067;
  s.angle_min = -kPi;
  s.angle_increment = kTwoPi / n;
  s.circular = true;
  for (int i = 0; i < n; ++i) {
    const double a = s.Bearing(i);
    double r = kInf;
    if (std::sin(a) > 0.1) {
      const double x = 5.0 * std::cos(a) / std::sin(a);
      r = std::abs(x) < 1.0 ? through / std::sin(a) : wall ? 5.0 / std::sin(a) : kInf;
    }
    s.ranges.push_back(r);
    s.points.push_back(std::isfinite(r) ? Eigen::Vector2d(r * std::cos(a), r * std::sin(a)) : Eigen::Vector2d::Zero());
  }
  return s;
}

// At the origin, altitude z, yaw 0.
inline Pose AtAltitude(double z) {
  Pose p;
  p.position = {0, 0, z};
  return p;
}

}  // namespace uavm::test
