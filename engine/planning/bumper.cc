// bumper.cc — Trajectory cut against the latest scans of both LiDAR modes (see bumper.h).
#include "engine/planning/bumper.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uavm {

Bumper::Bumper(const BumperParams& params) : params_(params) {
  for (std::vector<Slot>& ring : rings_) ring.resize(static_cast<std::size_t>(std::max(1, params_.scans_kept)));
}

void Bumper::SetScan(const PreparedScan& scan, const Pose& pose, bool sees_black) {
  std::vector<Slot>& ring = rings_[sees_black ? 1 : 0];
  int& next = next_slot_[sees_black ? 1 : 0];
  Slot& slot = ring[static_cast<std::size_t>(next)];
  next = (next + 1) % static_cast<int>(ring.size());
  slot.returns.clear();
  slot.seq = ++scans_;
  slot.z = pose.position.z();
  const BodyToWorld2DTransform to_world(pose);
  // A tilted UAV's scan plane is tilted too: a return's height above the scan origin is
  // -sin(pitch) x + cos(pitch) sin(roll) y in the body frame (the ground ahead of a UAV
  // pitched forward to accelerate is no obstacle at its altitude).
  const double kx = -std::sin(pose.pitch), ky = std::cos(pose.pitch) * std::sin(pose.roll);
  for (int i = 0; i < scan.size(); ++i) {
    if (!scan.HasReturn(i)) continue;
    const Eigen::Vector2d& b = scan.points[i];
    const Eigen::Vector2d q = to_world(b);
    slot.returns.push_back({q.x(), q.y(), pose.position.z() + kx * b.x() + ky * b.y()});
  }
}

bool Bumper::Counts(const Slot& slot) const {
  return slot.seq > 0 && scans_ - slot.seq < static_cast<std::uint64_t>(std::max(1, params_.max_age_scans));
}

namespace {

// Squared planar distance from p to the nearest return within `band` of its height.
double NearestSquared(const std::vector<Eigen::Vector3d>& returns, const Eigen::Vector3d& p, double band) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& q : returns)
    if (std::abs(q.z() - p.z()) <= band) best = std::min(best, (q.head<2>() - p.head<2>()).squaredNorm());
  return best;
}

}  // namespace

BumperResult Bumper::Cut(const Eigen::Vector3d& uav, TrajectoryReference* ref) {
  BumperResult result;
  result.kept = ref->size;
  if (ref->empty() || !(params_.radius > 0.0)) return result;
  // The heights the counted scans were taken at: points far from all of them are not checked.
  double z_lo = std::numeric_limits<double>::infinity(), z_hi = -z_lo;
  for (const std::vector<Slot>& ring : rings_)
    for (const Slot& slot : ring)
      if (Counts(slot)) z_lo = std::min(z_lo, slot.z), z_hi = std::max(z_hi, slot.z);
  if (!(z_lo <= z_hi)) return result;  // no scan yet
  const double r = params_.radius, band = params_.vertical_band;
  auto checked = [&](const TrajectoryPoint& p) { return p.z >= z_lo - band && p.z <= z_hi + band; };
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
  for (const std::vector<Slot>& ring : rings_)
    for (const Slot& slot : ring) {
      if (!Counts(slot)) continue;
      for (const Eigen::Vector3d& q : slot.returns)
        if (q.x() >= lo.x() && q.y() >= lo.y() && q.x() <= hi.x() && q.y() <= hi.y()) near_.push_back(q);
    }
  if (near_.empty()) return result;
  const double uav_clearance2 = NearestSquared(near_, uav, band);
  for (int k = 0; k < ref->size; ++k) {
    const TrajectoryPoint& p = ref->points[k];
    if (!checked(p)) continue;
    const double c2 = NearestSquared(near_, Eigen::Vector3d(p.x, p.y, p.z), band);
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
