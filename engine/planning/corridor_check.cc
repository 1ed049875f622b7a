// corridor_check.cc — Returns inside a straight corridor (see corridor_check.h).
#include "engine/planning/corridor_check.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uavm {

CorridorResult CheckCorridor(const PreparedScan& scan, const Pose& pose, const Eigen::Vector2d& from,
                             const Eigen::Vector2d& to, double half_width) {
  CorridorResult r;
  const Eigen::Vector2d d = to - from;
  const double length = d.norm();
  const Eigen::Vector2d t = length > 1e-9 ? Eigen::Vector2d(d / length) : Eigen::Vector2d(1.0, 0.0);
  const BodyToWorld2DTransform to_world(pose);
  double nearest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < scan.size(); ++i) {
    if (!scan.HasReturn(i)) continue;
    const Eigen::Vector2d q = to_world(scan.points[i]) - from;
    const double s = std::clamp(t.dot(q), 0.0, length);  // nearest point of the segment
    const double lateral = (q - s * t).norm();
    if (lateral >= half_width) continue;
    ++r.blocking;
    r.clear = false;
    if (s < nearest) {
      nearest = s;
      r.along = s;
      r.lateral = lateral;
    }
  }
  return r;
}

}  // namespace uavm
