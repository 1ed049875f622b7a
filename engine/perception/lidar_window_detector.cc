// lidar_window_detector.cc — Algorithms 3 and 4 and SPACE_IS_EMPTY on top of SEF + IEPF.
#include "engine/perception/lidar_window_detector.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uavm {

LidarWindowDetector::LidarWindowDetector(const LidarDetectorParams& params) : params_(params) {
  candidates_.reserve(256);
  sef_segments_.reserve(256);
  leaves_.reserve(512);
  stack_.reserve(128);
  standalone_.reserve(64);
}

bool LidarWindowDetector::ProcessScan(const LaserScan& scan) {
  ++stats_.scans;
  candidates_.clear();
  sef_segments_.clear();
  leaves_.clear();
  const ScanRejection r = PrepareScan(scan, params_.limits, &scan_, &stats_.beams);
  if (r != ScanRejection::kNone) {
    ++stats_.scans_rejected;
    stats_.last_rejection = r;
    return false;
  }
  const int n = scan_.size();
  next_return_.resize(static_cast<std::size_t>(n));
  for (int i = n - 1, next = n; i >= 0; --i) {
    if (scan_.HasReturn(i)) next = i;
    next_return_[static_cast<std::size_t>(i)] = next;
  }
  SuccessiveEdgeFollowing(scan_, params_.d_thr_sef, params_.sub_beam_edges, &candidates_, &sef_segments_);
  IterativeEndPointFit(scan_, sef_segments_, params_.d_thr_iepf, &candidates_, &leaves_, &stack_, &leaf_index_,
                       params_.d_thr_iepf_per_m);
  AssignSegmentLengths(scan_, leaves_, &candidates_, &leaf_index_);
  RefineCorners(scan_, leaves_, &candidates_, &leaf_index_);
  return true;
}

double LidarWindowDetector::EdgeSpacing(const EdgeCandidate& e) const {
  // r * dtheta over the sine between beam and wall, which grows without bound at grazing
  // incidence (capped at 1/0.2).
  const Eigen::Vector2d u = e.point / std::max(e.range, 1e-9);
  const Eigen::Vector2d& t = e.wall_direction;
  const double sine = t.squaredNorm() > 0.0 ? std::abs(u.x() * t.y() - u.y() * t.x()) : 1.0;
  return e.range * scan_.angle_increment / std::max(sine, 0.2);
}

LidarWindowDetector::Gap LidarWindowDetector::MeasureGap(const EdgeCandidate& a,
                                                         const EdgeCandidate& b,
                                                         double margin) const {
  Gap gap;
  const int n = scan_.size();
  // Walk the shorter way round from one edge to the other: a window subtends less than
  // half the circle.
  int from = a.beam, to = b.beam;
  if (scan_.circular) {
    int forward = to - from;
    if (forward < 0) forward += n;
    if (forward > n / 2) std::swap(from, to);
  } else if (from > to) {
    std::swap(from, to);
  }
  // The window line through the two edges, as n.p = c with the normal away from the UAV.
  const Eigen::Vector2d chord = b.point - a.point;
  Eigen::Vector2d normal(-chord.y(), chord.x());
  const double len = normal.norm();
  if (len < 1e-9) return gap;
  normal /= len;
  double c = normal.dot(a.point);
  if (c < 0.0) {
    normal = -normal;
    c = -c;
  }
  // Along the window line from a to b: where the jambs are.
  const Eigen::Vector2d along_line = chord / len;
  // A jamb is placed no better than its beams' spacing on its wall (6-7 cm at 60-70 deg
  // from 5 m), and range noise at a slant moves a reveal's returns along the line.
  const double tol_a = params_.reveal_tolerance + EdgeSpacing(a);
  const double tol_b = params_.reveal_tolerance + EdgeSpacing(b);
  // How many beams the walk below counts: the fraction of eq. 3.11 is known to fail as
  // soon as the beams stopped at the line reach f_max of them. Beams found on a reveal
  // leave the count, so it only shrinks and the early stop stays valid.
  int total = scan_.circular ? ((to - from - 1) % n + n) % n : (from < to ? to - from - 1 : n - 1 - from);
  for (int k = scan_.Next(from); k >= 0 && k != to; k = scan_.Next(k)) {
    if (!scan_.HasReturn(k)) {
      // Beams without return all go through: the run up to the next return (or to the
      // other edge, or to the array end) counts at once. A scan of mostly no return with
      // thousands of candidates walked these runs for every pair.
      int end = next_return_[static_cast<std::size_t>(k)];
      if (to > k && to < end) end = to;
      gap.beams += end - k;
      gap.beams_through += end - k;
      k = end - 1;  // the loop's Next(k) goes on from the end of the run
      continue;
    }
    // Depth of the return behind the window line, perpendicular to it. Comparing with the
    // line rather than with max(d1, d2) of eq. 3.10 keeps obliquely seen windows (face-on
    // the two are the same); perpendicular rather than along the beam, because a recess
    // is as deep seen obliquely as face-on: along the beam a shutter 0.15 m into a thick
    // wall, seen at 49 deg, read 0.23 m deep and passed d_beyond_outside.
    const Eigen::Vector2d& p = scan_.points[k];
    const double depth = normal.dot(p) - c;
    // A return on a jamb's reveal — within a wall's thickness behind the line, where the
    // line ends — is the window's own frame, not something in the opening: seen
    // obliquely, the far reveal fills a good part of the view through the opening (from
    // inside at 60-70 deg through a 0.3 m wall, a third of it). It neither blocks nor
    // shows the opening empty, and is left out of the fraction.
    const double u = along_line.dot(p - a.point);
    const bool at_jamb = std::abs(u) < tol_a || std::abs(u - len) < tol_b;
    if (at_jamb && depth > -params_.reveal_tolerance && depth < params_.max_reveal_depth) {
      --total;
      continue;
    }
    ++gap.beams;
    ++gap.beams_finite;
    if (depth > margin) {
      ++gap.beams_through;
    } else if (total > 0 && double(gap.beams - gap.beams_through) / total >= params_.f_max) {
      gap.cut_short = true;  // SpaceIsEmpty's fraction can only grow from here
      return gap;
    }
  }
  return gap;
}

bool LidarWindowDetector::SpaceIsEmpty(const Gap& gap) const {
  if (gap.beams == 0 || gap.cut_short) return false;
  const double f = double(gap.beams - gap.beams_through) / gap.beams;  // eq. 3.11
  return f < params_.f_max;
}

LidarWindowDetection LidarWindowDetector::MakeDetection(const EdgeCandidate& a,
                                                        const EdgeCandidate& b,
                                                        const LidarScanContext& ctx) const {
  // Order the edges so that the normal of eq. 3.39, (e1 - e2) turned by +90 deg, points
  // away from the UAV (the origin of the scan frame).
  const Eigen::Vector2d d = a.point - b.point;
  const Eigen::Vector2d normal(-d.y(), d.x());
  const bool a_first = normal.dot(a.point + b.point) > 0.0;
  const EdgeCandidate& e1 = a_first ? a : b;
  const EdgeCandidate& e2 = a_first ? b : a;
  LidarWindowDetection det;
  auto quantisation = [&](const EdgeCandidate& e) {
    const double s = EdgeSpacing(e);
    return s * s / 12.0;
  };
  det.edge_var1 = quantisation(e1);
  det.edge_var2 = quantisation(e2);
  det.e1 = BodyToWorld2D(ctx.uav, e1.point);
  det.e2 = BodyToWorld2D(ctx.uav, e2.point);
  det.beam1 = e1.beam;
  det.beam2 = e2.beam;
  det.scan_z = ScanPlaneAltitude(ctx.uav, 0.5 * (e1.point + e2.point));
  det.inside = ctx.inside;
  return det;
}

void LidarWindowDetector::LinkToEstimates(const std::vector<EstimateForLinking>& estimates,
                                          const LidarScanContext& ctx,
                                          std::vector<LidarWindowDetection>* out) {
  if (scan_.size() == 0 || !ctx.uav.IsFinite()) return;
  const double margin = ctx.inside ? params_.d_empty : params_.d_beyond_outside;
  const int m = static_cast<int>(candidates_.size());
  for (const EstimateForLinking& est : estimates) {
    const WindowGeometry& g = est.geometry;
    // Eq. 3.5 at the altitude where the (tilted) scan plane meets the window.
    const double u_z = ScanPlaneAltitude(ctx.uav, WorldToBody2D(ctx.uav, g.center.head<2>()));
    if (!(std::abs(u_z - g.center.z()) < 0.5 * g.height + params_.h_tol)) continue;  // eq. 3.5
    const Eigen::Vector2d corner1 = WorldToBody2D(ctx.uav, g.LeftEdge2D());
    const Eigen::Vector2d corner2 = WorldToBody2D(ctx.uav, g.RightEdge2D());
    const Eigen::Vector2d centre = WorldToBody2D(ctx.uav, g.center.head<2>());
    int best1 = -1, best2 = -1;
    double sum1 = std::numeric_limits<double>::infinity(), sum2 = sum1;
    for (int i = 0; i < m; ++i) {
      const Eigen::Vector2d& e = candidates_[i].point;
      const double d_cent = std::abs((e - centre).norm() - 0.5 * g.width);  // eq. 3.8
      const double d_cor1 = (corner1 - e).norm();                           // eq. 3.7
      const double d_cor2 = (corner2 - e).norm();
      if (d_cor1 < params_.d_cor_max && d_cor1 + params_.alpha * d_cent < sum1) {  // eq. 3.6
        sum1 = d_cor1 + params_.alpha * d_cent;
        best1 = i;
      }
      if (d_cor2 < params_.d_cor_max && d_cor2 + params_.alpha * d_cent < sum2) {
        sum2 = d_cor2 + params_.alpha * d_cent;
        best2 = i;
      }
    }
    if (best1 < 0 || best2 < 0 || best1 == best2) continue;
    const EdgeCandidate& a = candidates_[best1];
    const EdgeCandidate& b = candidates_[best2];
    const double mutual = (a.point - b.point).norm();
    if (!(params_.w_w_min < mutual && mutual < params_.w_w_max)) continue;  // eq. 3.9
    if (!SpaceIsEmpty(MeasureGap(a, b, margin))) continue;
    LidarWindowDetection det = MakeDetection(a, b, ctx);
    det.estimate_id = est.id;
    det.z = g.center.z();
    out->push_back(det);
  }
}

int LidarWindowDetector::MatchApriori(const std::vector<AprioriWindow>& apriori, double u_z,
                                      double width, double* match_err, bool* ambiguous) const {
  // Of the a-priori windows that fit (eq. 3.12 with h_tol, eq. 3.13 with w_tol), the one
  // whose opening the scan plane actually crosses, then the best width. Two windows of
  // nearly the same width (within the edges' noise) at different altitudes both fit; the
  // plane lies within h_tol of both, but outside one's opening the scan would have seen a
  // wall: matched by width alone, the estimate took the other's altitude, 0.6 m off.
  int match = -1;
  double best_out = std::numeric_limits<double>::infinity();
  *match_err = params_.w_tol;
  for (int k = 0; k < static_cast<int>(apriori.size()); ++k) {  // line 6
    const AprioriWindow& w = apriori[k];
    const double off = std::abs(u_z - w.altitude);
    if (!(off < 0.5 * w.height + params_.h_tol)) continue;  // eq. 3.12
    const double err = std::abs(width - w.width);            // eq. 3.13
    if (!(err < params_.w_tol)) continue;
    const double out = std::max(0.0, off - 0.5 * w.height);  // how far the plane passes outside it
    if (out < best_out - 1e-9 || (out < best_out + 1e-9 && err < *match_err)) {
      best_out = out;
      *match_err = err;
      match = k;
    }
  }
  // Another window that fits too (eq. 3.12-3.13) at an altitude more than h_tol away:
  // the scan cannot tell which one it sees, nor so the window's altitude — h_tol is the
  // plane's own uncertainty (altitude error, tilt over the distance), so a plane just
  // outside one's opening may still be seeing it.
  *ambiguous = false;
  for (int k = 0; match >= 0 && k < static_cast<int>(apriori.size()); ++k) {
    const AprioriWindow& w = apriori[k];
    if (k == match || !(std::abs(w.altitude - apriori[match].altitude) > params_.h_tol)) continue;
    if (std::abs(u_z - w.altitude) < 0.5 * w.height + params_.h_tol && std::abs(width - w.width) < params_.w_tol)
      *ambiguous = true;
  }
  return match;
}

bool LidarWindowDetector::LongEnoughWall(const EdgeCandidate& e) const {
  // Line 5 counts beams; at range a pier of a given length spans fewer of them (a 0.25 m
  // pier is 7 beams at 6 m, 3 at 15 m), so a wall long enough in metres counts too. Three
  // beams at least: fewer make no line.
  return e.segment_beams >= params_.l_min ||
         (e.segment_beams >= 3 && e.segment_length >= params_.l_min_length);
}

bool LidarWindowDetector::FacesBuilding(const EdgeCandidate& a, const EdgeCandidate& b,
                                        const LidarScanContext& ctx) const {
  if (ctx.inside || !ctx.building_direction) return true;  // line 12 applies outside only
  const Eigen::Vector2d building_dir(std::cos(*ctx.building_direction),
                                     std::sin(*ctx.building_direction));
  const Eigen::Vector2d mid_body = 0.5 * (a.point + b.point);
  const double c = std::cos(ctx.uav.yaw), s = std::sin(ctx.uav.yaw);
  const Eigen::Vector2d mid_dir(c * mid_body.x() - s * mid_body.y(),
                                s * mid_body.x() + c * mid_body.y());
  return mid_dir.dot(building_dir) >= 0.0;
}

bool LidarWindowDetector::MaybeBeyondBlackRange(const EdgeCandidate& a, const EdgeCandidate& b,
                                                const Gap& gap,
                                                const LidarScanContext& ctx) const {
  // Inside, the indoor mode sees black only to black_range: a gap reaching beyond it with
  // (almost) no return between its edges may be a black cover as well as an open window.
  // The cover lies behind the edges, as deep as the wall (max_reveal_depth): a cover
  // 10.1 m away between jambs at 9.8-9.9 m returned nothing and was a window.
  return ctx.inside && !ctx.black_invisible &&
         std::max(a.range, b.range) + params_.max_reveal_depth > params_.black_range &&
         double(gap.beams_finite) / gap.beams < params_.f_min_finite;
}

double LidarWindowDetector::WallMisalignment(const EdgeCandidate& a, const EdgeCandidate& b,
                                             bool inside) const {
  // A window lies in its wall: of the pairs describing one window, prefer the one whose
  // line runs along the walls its edges end. Seen obliquely through a thick wall, the far
  // edge may also be found at the inner end of the reveal; that pair can match the width
  // as well, but cuts across the wall.
  // A corner ends two walls (the facade and a reveal or side wall, either the longer):
  // it is misaligned only when neither runs along the pair.
  const Eigen::Vector2d line = (b.point - a.point).normalized();
  auto sine = [&](const Eigen::Vector2d& wall) { return std::abs(line.x() * wall.y() - line.y() * wall.x()); };
  double misalignment = 0.0;
  // From inside, a jump edge may also end a wall perpendicular to the pair, running from
  // the window line towards the sensor: the jamb is then the end of its reveal (the inner
  // pier before it is often a few centimetres, within d_thr_iepf of the reveal's line),
  // or at a building's corner the end of the side wall. From outside the near reveal is
  // hidden and the far one ends at a corner with the facade: a jump edge ending a
  // perpendicular wall there is the far reveal's inner end (a pair cutting across the
  // wall: the MBZIRC facade's estimate turned 4.6 deg) or a pillar's face.
  Eigen::Vector2d normal(-line.y(), line.x());
  if (normal.dot(a.point) < 0.0) normal = -normal;
  const double c = normal.dot(a.point);
  for (const EdgeCandidate* e : {&a, &b}) {
    if (e->wall_direction.squaredNorm() == 0.0) continue;
    double m = sine(e->wall_direction);
    if (e->other_wall_direction.squaredNorm() > 0.0) m = std::min(m, sine(e->other_wall_direction));
    if (inside && e->kind != EdgeKind::kCorner && params_.perpendicular_jambs) {
      // The wall lies before a start edge (lower bearings) and after an end edge.
      const double to_wall = e->kind == EdgeKind::kStartEdge ? -1.0 : 1.0;
      const Eigen::Vector2d middle = e->point + to_wall * 0.5 * e->segment_length * e->wall_direction;
      if (normal.dot(middle) < c) m = std::min(m, std::abs(line.dot(e->wall_direction)));
    }
    misalignment = std::max(misalignment, m);
  }
  return misalignment;
}

bool LidarWindowDetector::OnOffsetWalls(const EdgeCandidate& a, const EdgeCandidate& b) const {
  // A window's jambs lie on one face of its wall. The angle test (WallMisalignment) lets a
  // pair turn up to max_misalignment from its walls, for a far edge found at the inner end
  // of its reveal (a wall's thickness deep, no wall along the pair there). A pair from a
  // jamb to the corner of a pillar 0.64 m before the facade turned 19° from the facade and
  // matched another a-priori width; both its edges end walls along the pair (the facade,
  // the pillar's face). Measured on the better placed of the two walls (a short segment's
  // direction is its few beams' scatter), the far edge lies off it by more than a face's
  // roughness.
  const Eigen::Vector2d d = b.point - a.point;
  const double w = d.norm();
  if (!(w > 1e-9)) return false;
  const Eigen::Vector2d line = d / w;
  const double along_max = std::sin(params_.max_misalignment);
  auto along = [&](const Eigen::Vector2d& wall) {
    return wall.squaredNorm() > 0.0 && std::abs(line.x() * wall.y() - line.y() * wall.x()) < along_max;
  };
  if (!(along(a.wall_direction) || along(a.other_wall_direction))) return false;
  if (!(along(b.wall_direction) || along(b.other_wall_direction))) return false;
  // Each wall's direction is known to about its returns' scatter (a third of the IEPF
  // threshold at its range) over its length, twice: the far edge's offset from the better
  // one carries that uncertainty over the pair's width.
  auto direction_error = [&](const EdgeCandidate& e) {
    const double scatter = std::max(params_.d_thr_iepf, params_.d_thr_iepf_per_m * e.range) / 3.0;
    return 2.0 * scatter / std::max(e.segment_length, 0.1);
  };
  const EdgeCandidate& better = direction_error(a) <= direction_error(b) ? a : b;
  if (!along(better.wall_direction)) return false;
  const Eigen::Vector2d normal(-better.wall_direction.y(), better.wall_direction.x());
  return std::abs(normal.dot(d)) > params_.max_jamb_offset + w * direction_error(better);
}

bool LidarWindowDetector::VerifiedOpen(const LidarWindowDetection& det,
                                       const LidarScanContext& ctx) const {
  if (!ctx.verified_open) return false;
  const Eigen::Vector2d c = 0.5 * (det.e1 + det.e2);
  for (const Eigen::Vector3d& v : *ctx.verified_open)
    if ((c - v.head<2>()).norm() < params_.d_verified && std::abs(v.z() - det.z) < 0.5) return true;
  return false;
}

void LidarWindowDetector::KeepBestPairs(std::vector<LidarWindowDetection>* out) {
  // Several candidate pairs often describe one window (a jump edge and a nearby corner):
  // keep the pair whose width fits best, drop the others near it.
  std::sort(standalone_.begin(), standalone_.end(),
            [](const Scored& x, const Scored& y) { return x.score < y.score; });
  const std::size_t first_out = out->size();
  for (const Scored& s : standalone_) {
    const Eigen::Vector2d c = 0.5 * (s.detection.e1 + s.detection.e2);
    bool duplicate = false;
    for (std::size_t k = first_out; k < out->size() && !duplicate; ++k) {
      const Eigen::Vector2d ck = 0.5 * ((*out)[k].e1 + (*out)[k].e2);
      duplicate = (c - ck).norm() < params_.d_duplicate;
    }
    if (!duplicate) out->push_back(s.detection);
  }
}

void LidarWindowDetector::DetectStandalone(const std::vector<AprioriWindow>& apriori,
                                           const LidarScanContext& ctx,
                                           std::vector<LidarWindowDetection>* out) {
  if (scan_.size() == 0 || !ctx.uav.IsFinite() || apriori.empty()) return;
  const double margin = ctx.inside ? params_.d_empty : params_.d_beyond_outside;
  const double var_max = params_.max_edge_spacing * params_.max_edge_spacing / 12.0;
  const int m = static_cast<int>(candidates_.size());
  standalone_.clear();
  dark_gaps_.clear();
  // Line 5 needs one edge of the pair to end a long enough wall: a candidate that does not
  // is paired with those that do only (a noisy scan has thousands of candidates and few
  // walls; trying every pair took 0.4 s). The pairs come in the same order as all of them.
  long_walls_.clear();
  for (int j = 0; j < m; ++j)
    if (LongEnoughWall(candidates_[j])) long_walls_.push_back(j);
  std::size_t next_long = 0;  // the first of long_walls_ after i
  for (int i = 0; i < m; ++i) {
    const EdgeCandidate& a = candidates_[i];
    while (next_long < long_walls_.size() && long_walls_[next_long] <= i) ++next_long;
    const bool a_long = LongEnoughWall(a);
    const int pairs = a_long ? m - i - 1 : static_cast<int>(long_walls_.size() - next_long);
    for (int p = 0; p < pairs; ++p) {
      const int j = a_long ? i + 1 + p : long_walls_[next_long + static_cast<std::size_t>(p)];
      const EdgeCandidate& b = candidates_[j];
      double match_err = 0.0;
      bool ambiguous = false;
      // Eq. 3.12 at the altitude where the scan plane meets the pair, not the UAV's: tilted
      // while braking, a plane 9 m from the wall saw the open window of the storey above
      // and matched it to the covered one below.
      const double pair_z = ScanPlaneAltitude(ctx.uav, 0.5 * (a.point + b.point));
      const int match = MatchApriori(apriori, pair_z, (a.point - b.point).norm(),
                                     &match_err, &ambiguous);
      if (match < 0) continue;
      const Gap gap = MeasureGap(a, b, margin);
      if (!SpaceIsEmpty(gap)) continue;  // line 7, eq. 3.14
      // Line 8, eq. 3.15 read as a minimum: the window must subtend at least fov_min.
      // The angle between the edges (not the beams counted in the gap, which leave out a
      // reveal's).
      const double fov = std::abs(std::atan2(a.point.x() * b.point.y() - a.point.y() * b.point.x(),
                                             a.point.dot(b.point)));
      if (fov + 1e-9 < params_.fov_min) continue;
      // Line 10 (the thesis: outside only, where the LiDAR is in its outdoor mode): a gap
      // with too few returns in a scan that cannot see black may be a black cover. Tied to
      // the mode, not the place: switched to the outdoor mode before leaving, the LiDAR
      // loses the covers seen from inside too, which then looked like open windows.
      const bool dark = ctx.black_invisible && double(gap.beams_finite) / gap.beams < params_.f_min_finite;
      if (!FacesBuilding(a, b, ctx)) continue;
      if (MaybeBeyondBlackRange(a, b, gap, ctx)) continue;
      LidarWindowDetection det = MakeDetection(a, b, ctx);
      if (det.edge_var1 > var_max || det.edge_var2 > var_max) continue;
      det.apriori_index = match;
      det.z = apriori[match].altitude;
      det.altitude_ambiguous = ambiguous;
      const double misalignment = WallMisalignment(a, b, ctx.inside);
      if (misalignment > std::sin(params_.max_misalignment)) continue;
      if (OnOffsetWalls(a, b)) continue;
      if (dark && !VerifiedOpen(det, ctx)) {
        dark_gaps_.push_back(det);
        continue;
      }
      standalone_.push_back({det, match_err + params_.alignment_weight * misalignment});
    }
  }
  KeepBestPairs(out);
}

}  // namespace uavm
