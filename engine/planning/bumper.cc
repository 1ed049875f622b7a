// bumper.cc — Trajectory cut against the latest scan (see bumper.h).
#include "engine/planning/bumper.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uavm {

namespace {

double NearestSquared(const std::vector<Eigen::Vector2d>& returns, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& q : returns) best = std::min(best, (q - p).squaredNorm());
  return best;
}

}  // namespace

BumperResult Bumper::Cut(const PreparedScan& scan, const Pose& scan_pose, const Eigen::Vector3d& uav,
                         TrajectoryReference* ref) {
  BumperResult result;
  result.kept = ref->size;
  if (ref->empty() || scan.size() == 0 || !(params_.radius > 0.0)) return result;
  const double z_scan = scan_pose.position.z();
  const double r = params_.radius;
  auto checked = [&](const TrajectoryPoint& p) { return std::abs(p.z - z_scan) <= params_.vertical_band; };
  // Only returns within the radius of a checked point (or of the UAV) matter.
  const Eigen::Vector2d u = uav.head<2>();
  Eigen::Vector2d lo = u, hi = u;
  bool any = false;
  for (int k = 0; k < ref->size; ++k) {
    if (!checked(ref->points[k])) continue;
    const Eigen::Vector2d p(ref->points[k].x, ref->points[k].y);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    any = true;
  }
  if (!any) return result;
  lo.array() -= r;
  hi.array() += r;
  near_.clear();
  for (int i = 0; i < scan.size(); ++i) {
    if (!scan.HasReturn(i)) continue;
    const Eigen::Vector2d q = BodyToWorld2D(scan_pose, scan.points[i]);
    if (q.x() >= lo.x() && q.y() >= lo.y() && q.x() <= hi.x() && q.y() <= hi.y()) near_.push_back(q);
  }
  if (near_.empty()) return result;
  const double uav_clearance2 = NearestSquared(near_, u);
  for (int k = 0; k < ref->size; ++k) {
    const TrajectoryPoint& p = ref->points[k];
    if (!checked(p)) continue;
    const double c2 = NearestSquared(near_, Eigen::Vector2d(p.x, p.y));
    if (c2 < r * r && c2 < uav_clearance2) {
      result.first_violation = k;
      result.clearance = std::sqrt(c2);
      result.kept = k;
      ref->size = k;
      break;
    }
  }
  return result;
}

}  // namespace uavm
