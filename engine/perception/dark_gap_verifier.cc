// dark_gap_verifier.cc — Dark gaps looked at through a sensitivity-mode scan.
#include "engine/perception/dark_gap_verifier.h"

#include <algorithm>
#include <cmath>

#include "engine/common/angles.h"

namespace uavm {

DarkGapVerifier::DarkGapVerifier(const DarkGapParams& params) : params_(params) {
  pending_.reserve(static_cast<std::size_t>(std::max(0, params.max_pending)));
  verified_.reserve(static_cast<std::size_t>(std::max(0, params.max_verified)));
  closed_.reserve(static_cast<std::size_t>(std::max(0, params.max_closed)));
}

void DarkGapVerifier::Reset() {
  pending_.clear();
  verified_.clear();
  closed_.clear();
}

void DarkGapVerifier::AddCandidates(const std::vector<LidarWindowDetection>& gaps,
                                    const std::vector<AprioriWindow>* apriori) {
  for (const LidarWindowDetection& g : gaps) {
    // The opening's height: the a-priori window whose width the gap matched; without
    // one, the band a look must be taken in.
    const bool sized = apriori && g.apriori_index >= 0 && g.apriori_index < static_cast<int>(apriori->size());
    const double height = sized ? (*apriori)[static_cast<std::size_t>(g.apriori_index)].height : 2 * params_.plane_tol;
    const Eigen::Vector2d c = 0.5 * (g.e1 + g.e2);
    auto same = [&](const Eigen::Vector2d& other, double z) {
      return (other - c).norm() < params_.d_same && std::abs(z - g.z) < 0.5;
    };
    bool known = false;
    for (const Eigen::Vector3d& v : verified_) known = known || same(v.head<2>(), v.z());
    for (Pending& p : pending_) {
      if (same(0.5 * (p.e1 + p.e2), p.z)) {
        p = {g.e1, g.e2, g.z, g.scan_z, height, 0};  // the latest edges, and it waits afresh
        known = true;
      }
    }
    if (!known && static_cast<int>(pending_.size()) < params_.max_pending)
      pending_.push_back({g.e1, g.e2, g.z, g.scan_z, height, 0});
  }
}

void DarkGapVerifier::NextScan() {
  for (Pending& p : pending_) ++p.age;
  pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                [&](const Pending& p) { return p.age > params_.max_age_scans; }),
                 pending_.end());
}

DarkGapVerifier::Beams DarkGapVerifier::LookThrough(const PreparedScan& scan, const Pose& pose,
                                                    const Eigen::Vector2d& e1, const Eigen::Vector2d& e2,
                                                    double z_min, double z_max, double black_range) {
  Beams b;
  const Eigen::Vector2d o = pose.position.head<2>();
  const Eigen::Vector2d along = e2 - e1;
  b.length = along.norm();
  if (!(b.length >= 3 * params_.edge_margin) || scan.size() == 0 || !(scan.angle_increment > 0.0)) return b;
  const Eigen::Vector2d t = along / b.length;
  // The side of the line away from the sensor: depth behind the gap is measured along
  // this normal, not along the beam (a beam grazing the facade crosses the line and
  // hits a cover in the wall's middle plane far "behind" it along the beam).
  Eigen::Vector2d n(-t.y(), t.x());
  if (n.dot(e1 - o) < 0.0) n = -n;
  // Only the beams between the bearings of the gap's ends can cross it: that arc (a
  // beam of margin either side), not the whole scan, is tested.
  const double b1 = WrapAngle(std::atan2(e1.y() - o.y(), e1.x() - o.x()) - pose.yaw);
  const double b2 = WrapAngle(std::atan2(e2.y() - o.y(), e2.x() - o.x()) - pose.yaw);
  const double span = AngleDifference(b2, b1);
  const double from = span >= 0.0 ? b1 : b2;
  const double first_d = std::floor(WrapAngle(from - scan.angle_min) / scan.angle_increment) - 1;
  const double count_d = std::ceil(std::abs(span) / scan.angle_increment) + 3;
  if (!std::isfinite(first_d) || !std::isfinite(count_d) || std::abs(first_d) > 1e6 || count_d > 1e6) return b;
  // The scan plane tilts with the UAV: a beam's height where it crosses the line is
  // z + s (kx cos b + ky sin b) for its body bearing b (as in the bumper). A tilted plane
  // crossing the line near the sill or the lintel returns from them, across the opening.
  const double kx = -std::sin(pose.pitch), ky = std::cos(pose.pitch) * std::sin(pose.roll);
  const int first = static_cast<int>(first_d);
  const int count = static_cast<int>(count_d);
  for (int j = 0; j < count; ++j) {
    int i = first + j;
    if (scan.circular) i = ((i % scan.size()) + scan.size()) % scan.size();
    if (i < 0 || i >= scan.size()) continue;
    const double a = pose.yaw + scan.Bearing(i);
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    // Ray o + s d against the segment e1 + u t, u in [margin, length - margin].
    const double den = d.x() * t.y() - d.y() * t.x();
    if (std::abs(den) < 1e-9) continue;
    const Eigen::Vector2d w = e1 - o;
    const double s = (w.x() * t.y() - w.y() * t.x()) / den;
    const double u = (w.x() * d.y() - w.y() * d.x()) / den;
    if (s <= 0.0 || u < params_.edge_margin || u > b.length - params_.edge_margin) continue;
    // A cover farther than black_range would be invisible to this scan too: its beam
    // says nothing either way (seen from afar, a cover looks like an open window).
    if (s > black_range) {
      ++stats_.out_of_reach;
      continue;
    }
    // Perpendicular to the gap's line, not along the beam (see n above).
    const Eigen::Vector2d hit = o + scan.ranges[i] * d;
    const double depth = scan.HasReturn(i) ? n.dot(hit - e1) : 0.0;
    // A return well short of the line: the beam never reached the gap (something in
    // front of it, or the look passed another opening's jamb).
    if (scan.HasReturn(i) && depth < -params_.d_behind) {
      ++stats_.occluded;
      continue;
    }
    ++b.crossing;
    if (scan.HasReturn(i) && depth > params_.d_behind) ++b.open;
    // A surface in the opening: a return at the line, and between the jambs there too
    // (a beam through an open window at a slant returns from its reveal, at a jamb).
    // Either way the tilt may go (the attitude at the scan's time is not exact), and clear
    // of the sill and the lintel by closed_plane_margin: a beam grazing them inside the
    // wall's thickness returns at the line too.
    const double dz = std::abs(s * (kx * std::cos(scan.Bearing(i)) + ky * std::sin(scan.Bearing(i))));
    const bool within = pose.position.z() - dz >= z_min + params_.closed_plane_margin &&
                        pose.position.z() + dz <= z_max - params_.closed_plane_margin;
    if (scan.HasReturn(i) && std::abs(depth) <= params_.d_at_line && within) {
      const double u_hit = t.dot(hit - e1);
      if (u_hit >= params_.edge_margin && u_hit <= b.length - params_.edge_margin) {
        ++b.at_line;
        b.u_min = std::min(b.u_min, u_hit);
        b.u_max = std::max(b.u_max, u_hit);
      }
    }
  }
  return b;
}

bool DarkGapVerifier::IsOpen(const Beams& b) const {
  return b.crossing >= params_.min_beams && double(b.open) / b.crossing >= params_.min_open_fraction;
}

bool DarkGapVerifier::IsClosed(const Beams& b) const {
  // Positive evidence only: no return is no surface (a sunlit room, or beyond reach), so
  // it never closes an opening. The returns must stand across the opening, not in a
  // corner of it (a jamb, a frame, an estimate placed half on the wall).
  const double inner = b.length - 2 * params_.edge_margin;
  return b.crossing >= params_.min_beams && b.at_line >= params_.min_beams &&
         double(b.at_line) / b.crossing >= params_.min_closed_fraction && b.u_max - b.u_min >= 0.5 * inner;
}

void DarkGapVerifier::RememberClosed(const ClosedOpening& c) {
  ++stats_.closed;
  const Eigen::Vector2d centre = 0.5 * (c.e1 + c.e2);
  for (ClosedOpening& known : closed_) {
    const bool same_place = (0.5 * (known.e1 + known.e2) - centre).norm() < params_.d_same &&
                            known.z_min < c.z_max && c.z_min < known.z_max;
    if (same_place && (known.estimate_id == c.estimate_id || known.estimate_id < 0 || c.estimate_id < 0)) {
      const int id = c.estimate_id >= 0 ? c.estimate_id : known.estimate_id;
      known = c;  // the latest look's edges
      known.estimate_id = id;
      return;
    }
  }
  if (static_cast<int>(closed_.size()) >= params_.max_closed) closed_.erase(closed_.begin());
  closed_.push_back(c);
}

void DarkGapVerifier::ForgetClosed(const Eigen::Vector2d& centre, double z) {
  closed_.erase(std::remove_if(closed_.begin(), closed_.end(),
                               [&](const ClosedOpening& c) {
                                 return (0.5 * (c.e1 + c.e2) - centre).norm() < params_.d_same && c.z_min <= z &&
                                        z <= c.z_max;
                               }),
                closed_.end());
}

void DarkGapVerifier::Look(const PreparedScan& scan, const Pose& pose, double black_range) {
  for (std::size_t k = 0; k < pending_.size();) {
    const Pending& g = pending_[k];
    if (std::abs(pose.position.z() - g.scan_z) > params_.plane_tol) {
      ++k;
      continue;
    }
    const Beams b = LookThrough(scan, pose, g.e1, g.e2, g.z - 0.5 * g.height, g.z + 0.5 * g.height, black_range);
    if (b.crossing < params_.min_beams) {
      ++k;
      continue;
    }
    ++stats_.looked_at;
    const Eigen::Vector2d c = 0.5 * (g.e1 + g.e2);
    if (IsOpen(b)) {
      ++stats_.verified;
      if (static_cast<int>(verified_.size()) >= params_.max_verified) verified_.erase(verified_.begin());
      verified_.push_back({c.x(), c.y(), g.z});
      ForgetClosed(c, g.z);
      pending_.erase(pending_.begin() + static_cast<long>(k));
    } else {
      ++stats_.refused;
      if (IsClosed(b)) RememberClosed({g.e1, g.e2, g.z - 0.5 * g.height, g.z + 0.5 * g.height, -1});
      ++k;  // it may be looked at again (a cover stays closed; a puff of smoke may pass)
    }
  }
}

void DarkGapVerifier::LookAtEstimates(const PreparedScan& scan, const Pose& pose, double black_range,
                                      const std::vector<EstimateForLinking>& estimates) {
  const double z = pose.position.z();
  for (const EstimateForLinking& e : estimates) {
    const WindowGeometry& g = e.geometry;
    if (!g.center.allFinite() || !std::isfinite(g.yaw) || !(g.width > 0.0) || !(g.height > 0.0)) continue;
    // The scan plane must cross the opening, clear of its sill and lintel.
    if (!(std::abs(z - g.center.z()) <= 0.5 * g.height - params_.edge_margin)) continue;
    const Beams b = LookThrough(scan, pose, g.LeftEdge2D(), g.RightEdge2D(), g.center.z() - 0.5 * g.height,
                                g.center.z() + 0.5 * g.height, black_range);
    if (IsOpen(b)) {
      ForgetClosed(g.center.head<2>(), g.center.z());
    } else if (IsClosed(b)) {
      RememberClosed({g.LeftEdge2D(), g.RightEdge2D(), g.center.z() - 0.5 * g.height, g.center.z() + 0.5 * g.height,
                      e.id});
    }
  }
}

}  // namespace uavm
