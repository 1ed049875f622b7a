// sunlit_scene.h — A window behind a smoke plume on a sunlit facade, as the two LiDAR
// modes see it: a 2D ray cast of its own (not the simulator's), for the sunlit-opening
// tests of the engine (tests/engine/sunlit_openings_test.cc) and of the Lua detector
// (tests/bindings/lua_detector_flight_test.cc).
//
// The scene: a facade y = 5 (outer face) from x = -8 to 8, 0.3 m thick, a 2 m window at
// x in [-1, 1] with its reveals, the room's back wall at y = 10; optionally a black cover
// or a white shutter in the opening's middle plane (y = 5.15). Outdoor mode: black returns
// nothing, and a smoke plume before the facade (|x| < 3, y in [3.5, 4.9]) swallows every
// beam crossing it. Indoor mode: black seen to 10 m, smoke crossed; in the sun the
// facade's outer face (sunlit) returns nothing, the reveals (under the lintel), the cover,
// the shutter and the room (shaded) do.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <vector>

#include "engine/common/angles.h"
#include "engine/common/pose.h"
#include "engine/perception/laser_scan.h"

namespace uavm::test::sunlit {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

enum class Fill { kOpen, kBlackCover, kShutter };
enum class Mode { kOutdoor, kIndoor };

struct Segment {
  Eigen::Vector2d a, b;
  bool sunlit = false;  // the facade's outer face
  bool black = false;
};

inline std::vector<Segment> Scene(Fill fill) {
  std::vector<Segment> s;
  s.push_back({{-8, 5}, {-1, 5}, true, false});     // facade, left of the window
  s.push_back({{1, 5}, {8, 5}, true, false});       // and right of it
  s.push_back({{-1, 5}, {-1, 5.3}, false, false});  // reveals
  s.push_back({{1, 5}, {1, 5.3}, false, false});
  s.push_back({{-8, 5.3}, {-1, 5.3}, false, false});  // the wall's inner face
  s.push_back({{1, 5.3}, {8, 5.3}, false, false});
  s.push_back({{-8, 10}, {8, 10}, false, false});   // the room's back wall
  if (fill != Fill::kOpen) s.push_back({{-1, 5.15}, {1, 5.15}, false, fill == Fill::kBlackCover});
  return s;
}

// Range along unit `u` from `o` to segment s, or infinity.
inline double Hit(const Eigen::Vector2d& o, const Eigen::Vector2d& u, const Segment& s) {
  const Eigen::Vector2d d = s.b - s.a, w = s.a - o;
  const double den = u.x() * d.y() - u.y() * d.x();
  if (std::abs(den) < 1e-12) return kInf;
  const double t = (w.x() * d.y() - w.y() * d.x()) / den;
  const double k = (w.x() * u.y() - w.y() * u.x()) / den;
  return t > 1e-6 && k >= 0.0 && k <= 1.0 ? t : kInf;
}

// A 1067-beam scan from `uav` (yaw 0), deterministic range noise of +-5 mm.
inline LaserScan Render(const std::vector<Segment>& scene, const Eigen::Vector2d& uav, Mode mode, bool sun,
                 bool plume = true) {
  LaserScan scan;
  const int n = 1067;
  scan.angle_min = -kPi;
  scan.angle_increment = kTwoPi / n;
  scan.range_min = 0.15;
  scan.range_max = 25.0;
  for (int i = 0; i < n; ++i) {
    const double a = scan.angle_min + i * scan.angle_increment;
    const Eigen::Vector2d u(std::cos(a), std::sin(a));
    double best = kInf;
    const Segment* hit = nullptr;
    for (const Segment& s : scene) {
      const double t = Hit(uav, u, s);
      if (t < best) best = t, hit = &s;
    }
    double r = best;
    if (hit) {
      if (mode == Mode::kOutdoor && hit->black) r = kInf;
      if (mode == Mode::kIndoor && hit->black && best > 10.0) r = kInf;
      if (mode == Mode::kIndoor && sun && hit->sunlit) r = kInf;
      // The plume: a beam crossing y = 4.9 at |x| < 3 (coming from y < 3.5) in the outdoor mode.
      if (mode == Mode::kOutdoor && plume && u.y() > 0.0) {
        const double x = uav.x() + (4.9 - uav.y()) / u.y() * u.x();
        if (std::abs(x) < 3.0 && best > (4.9 - uav.y()) / u.y()) r = kInf;
      }
      if (std::isfinite(r)) r += 0.005 * std::sin(37.0 * i);
    }
    scan.ranges.push_back(r);
  }
  return scan;
}

inline Pose At(double x, double y, double z = 2.0) {
  Pose p;
  p.position = {x, y, z};
  p.yaw = 0.0;
  return p;
}

}  // namespace uavm::test::sunlit
