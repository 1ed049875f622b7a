// dark_gap_verifier.cc — Dark gaps looked at through a sensitivity-mode scan.
#include "engine/perception/dark_gap_verifier.h"

#include <algorithm>
#include <cmath>

#include "engine/common/angles.h"

namespace uavm {

DarkGapVerifier::DarkGapVerifier(const DarkGapParams& params) : params_(params) {
  pending_.reserve(params.max_pending);
  verified_.reserve(params.max_verified);
}

void DarkGapVerifier::Reset() {
  pending_.clear();
  verified_.clear();
}

void DarkGapVerifier::AddCandidates(const std::vector<LidarWindowDetection>& gaps) {
  for (const LidarWindowDetection& g : gaps) {
    const Eigen::Vector2d c = 0.5 * (g.e1 + g.e2);
    auto same = [&](const Eigen::Vector2d& other, double z) {
      return (other - c).norm() < params_.d_same && std::abs(z - g.z) < 0.5;
    };
    bool known = false;
    for (const Eigen::Vector3d& v : verified_) known = known || same(v.head<2>(), v.z());
    for (Pending& p : pending_) {
      if (same(0.5 * (p.e1 + p.e2), p.z)) {
        p = {g.e1, g.e2, g.z, g.scan_z, 0};  // the latest edges, and it waits afresh
        known = true;
      }
    }
    if (!known && static_cast<int>(pending_.size()) < params_.max_pending)
      pending_.push_back({g.e1, g.e2, g.z, g.scan_z, 0});
  }
}

void DarkGapVerifier::NextScan() {
  for (Pending& p : pending_) ++p.age;
  pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                [&](const Pending& p) { return p.age > params_.max_age_scans; }),
                 pending_.end());
}

void DarkGapVerifier::Look(const PreparedScan& scan, const Pose& pose, double black_range) {
  const Eigen::Vector2d o = pose.position.head<2>();
  for (std::size_t k = 0; k < pending_.size();) {
    const Pending& g = pending_[k];
    if (std::abs(pose.position.z() - g.scan_z) > params_.plane_tol) {
      ++k;
      continue;
    }
    const Eigen::Vector2d along = g.e2 - g.e1;
    const double length = along.norm();
    if (length < 3 * params_.edge_margin) {
      ++k;
      continue;
    }
    const Eigen::Vector2d t = along / length;
    // The side of the line away from the sensor: depth behind the gap is measured along
    // this normal, not along the beam (a beam grazing the facade crosses the line and
    // hits a cover in the wall's middle plane far "behind" it along the beam).
    Eigen::Vector2d n(-t.y(), t.x());
    if (n.dot(g.e1 - o) < 0.0) n = -n;
    int crossing = 0, open = 0;
    // Only the beams between the bearings of the gap's ends can cross it: that arc (a
    // beam of margin either side), not the whole scan, is tested.
    const double b1 = WrapAngle(std::atan2(g.e1.y() - o.y(), g.e1.x() - o.x()) - pose.yaw);
    const double b2 = WrapAngle(std::atan2(g.e2.y() - o.y(), g.e2.x() - o.x()) - pose.yaw);
    const double span = AngleDifference(b2, b1);
    const double from = span >= 0.0 ? b1 : b2;
    const int first = static_cast<int>(std::floor(WrapAngle(from - scan.angle_min) / scan.angle_increment)) - 1;
    const int count = static_cast<int>(std::ceil(std::abs(span) / scan.angle_increment)) + 3;
    for (int j = 0; j < count; ++j) {
      int i = first + j;
      if (scan.circular) i = ((i % scan.size()) + scan.size()) % scan.size();
      if (i < 0 || i >= scan.size()) continue;
      const double a = pose.yaw + scan.Bearing(i);
      const Eigen::Vector2d d(std::cos(a), std::sin(a));
      // Ray o + s d against the segment e1 + u t, u in [margin, length - margin].
      const double den = d.x() * t.y() - d.y() * t.x();
      if (std::abs(den) < 1e-9) continue;
      const Eigen::Vector2d w = g.e1 - o;
      const double s = (w.x() * t.y() - w.y() * t.x()) / den;
      const double u = (w.x() * d.y() - w.y() * d.x()) / den;
      if (s <= 0.0 || u < params_.edge_margin || u > length - params_.edge_margin) continue;
      // A cover farther than black_range would be invisible to this scan too: its beam
      // says nothing either way (seen from afar, a cover looks like an open window).
      if (s > black_range) {
        ++stats_.out_of_reach;
        continue;
      }
      // Perpendicular to the gap's line, not along the beam (see n above).
      const double depth = scan.HasReturn(i) ? n.dot(o + scan.ranges[i] * d - g.e1) : 0.0;
      // A return well short of the line: the beam never reached the gap (something in
      // front of it, or the look passed another opening's jamb).
      if (scan.HasReturn(i) && depth < -params_.d_behind) {
        ++stats_.occluded;
        continue;
      }
      ++crossing;
      if (scan.HasReturn(i) && depth > params_.d_behind) ++open;
    }
    if (crossing < params_.min_beams) {
      ++k;
      continue;
    }
    ++stats_.looked_at;
    if (double(open) / crossing >= params_.min_open_fraction) {
      ++stats_.verified;
      if (static_cast<int>(verified_.size()) >= params_.max_verified) verified_.erase(verified_.begin());
      const Eigen::Vector2d c = 0.5 * (g.e1 + g.e2);
      verified_.push_back({c.x(), c.y(), g.z});
      pending_.erase(pending_.begin() + static_cast<long>(k));
    } else {
      ++stats_.refused;
      ++k;  // it may be looked at again (a cover stays closed; a puff of smoke may pass)
    }
  }
}

}  // namespace uavm
