// iterative_end_point_fit.cc — Algorithm 2: segment splitting and corner candidates.
#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/perception/edge_candidates.h"

namespace uavm {

namespace {

// Largest distance of the returns inside s from the chord of its end points.
double ChordDeviation(const PreparedScan& scan, const ScanSegment& s) {
  const int n = scan.size();
  const Eigen::Vector2d& p1 = scan.points[s.first];
  const Eigen::Vector2d chord = scan.points[s.last(n)] - p1;
  const double len = chord.norm();
  if (len < 1e-9) return std::numeric_limits<double>::infinity();
  const Eigen::Vector2d normal(-chord.y() / len, chord.x() / len);
  double worst = 0.0;
  for (int k = 1; k + 1 < s.count; ++k) {
    const int b = (s.first + k) % n;
    if (scan.HasReturn(b)) worst = std::max(worst, std::abs(normal.dot(scan.points[b] - p1)));
  }
  return worst;
}

}  // namespace

void LeafIndex::Build(const std::vector<ScanSegment>& leaves, int n) {
  ends.assign(static_cast<std::size_t>(n), 0);
  longest.assign(static_cast<std::size_t>(n), -1);
  starting.assign(static_cast<std::size_t>(n), -1);
  ending.assign(static_cast<std::size_t>(n), -1);
  auto valid = [n](int b) { return b >= 0 && b < n; };
  for (int i = 0; i < static_cast<int>(leaves.size()); ++i) {
    const ScanSegment& s = leaves[i];
    const int first = s.first, last = s.last(n);
    if (valid(first)) {
      ++ends[first];
      starting[first] = i;
    }
    if (valid(last)) {
      ++ends[last];
      ending[last] = i;
    }
    // In leaf order, strictly longer only: the first of equally long segments stays.
    for (const int b : {first, last}) {
      if (!valid(b)) continue;
      const int best = longest[b];
      if (s.count > (best < 0 ? 0 : leaves[best].count)) longest[b] = i;
    }
  }
}

void IterativeEndPointFit(const PreparedScan& scan, const std::vector<ScanSegment>& segments,
                          double d_thr, std::vector<EdgeCandidate>* edges,
                          std::vector<ScanSegment>* leaves, std::vector<ScanSegment>* stack,
                          LeafIndex* index, double d_thr_per_m) {
  leaves->clear();
  const int n = scan.size();
  const std::size_t first_corner = edges->size();
  for (const ScanSegment& root : segments) {
    const std::size_t root_leaves = leaves->size();
    stack->clear();
    stack->push_back(root);
    while (!stack->empty()) {
      const ScanSegment s = stack->back();
      stack->pop_back();
      if (s.count < 3) {
        leaves->push_back(s);
        continue;
      }
      const Eigen::Vector2d& p1 = scan.points[s.first];
      const Eigen::Vector2d& pm = scan.points[s.last(n)];
      const Eigen::Vector2d chord = pm - p1;
      const double len = chord.norm();
      // A ring segment (a whole closed scan) has neighbouring end points whose chord is
      // not a line through the segment; and a chord shorter than a millimetre has no
      // direction. Both are split at the point farthest from p1, which is no corner.
      const bool degenerate = len < 1e-3 || (scan.circular && s.count >= n);
      Eigen::Vector2d normal(0.0, 0.0);
      double c = 0.0;
      if (!degenerate) {
        normal = Eigen::Vector2d(-chord.y(), chord.x()) / len;
        c = normal.dot(p1);
        if (c < 0.0) {  // orient the normal away from the UAV (the origin)
          normal = -normal;
          c = -c;
        }
      }
      double d_max = -1.0;
      int k_max = -1;
      for (int k = 1; k + 1 < s.count; ++k) {
        const int b = (s.first + k) % n;
        if (!scan.HasReturn(b)) continue;
        const Eigen::Vector2d& p = scan.points[b];
        const double dist = degenerate ? (p - p1).norm() : std::abs(normal.dot(p) - c);
        if (dist > d_max) {
          d_max = dist;
          k_max = k;
        }
      }
      if (k_max < 0 || d_max <= std::max(d_thr, d_thr_per_m * scan.ranges[(s.first + std::max(k_max, 0)) % n])) {
        leaves->push_back(s);
        continue;
      }
      const int b_max = (s.first + k_max) % n;
      // The parallel line through p_max is closer to the UAV than the chord exactly
      // when p_max lies on the UAV's side of the chord: a corner sticking out. A
      // segment wrapping more than half-way round the UAV can have its chord pass
      // beside the UAV; then a point "on the UAV's side" may lie beyond the UAV, seen
      // along a ray that never meets the chord (n.p <= 0): that is no corner.
      const double np = normal.dot(scan.points[b_max]);
      if (!degenerate && np < c && np > 0.0) {
        EdgeCandidate e;
        e.beam = b_max;
        e.kind = EdgeKind::kCorner;
        e.point = scan.points[b_max];
        e.range = scan.ranges[b_max];
        edges->push_back(e);
      }
      // Push the second half first so segments come out in scan order.
      stack->push_back({b_max, s.count - k_max});
      stack->push_back({s.first, k_max + 1});
    }
    // Merge step (split-and-merge): near a corner the distance to a long chord is flat,
    // so noise can place a split a few beams off the bend and leave a spurious split on
    // straight wall. Neighbouring leaves that are one line within d_thr are joined again.
    std::size_t out = root_leaves;
    for (std::size_t i = root_leaves; i < leaves->size(); ++i) {
      const ScanSegment next = (*leaves)[i];
      if (out > root_leaves) {
        ScanSegment& cur = (*leaves)[out - 1];
        const ScanSegment joined{cur.first, cur.count + next.count - 1};
        const double far_end = std::max(scan.ranges[joined.first], scan.ranges[joined.last(n)]);
        if (cur.last(n) == next.first && joined.count <= n &&
            ChordDeviation(scan, joined) <= std::max(d_thr, d_thr_per_m * far_end)) {
          cur = joined;
          continue;
        }
      }
      (*leaves)[out++] = next;
    }
    leaves->resize(out);
  }
  // Corners that are no longer where two final segments meet were such spurious splits.
  LeafIndex local;
  LeafIndex& ix = index ? *index : local;
  ix.Build(*leaves, n);
  auto is_joint = [&](int beam) { return beam >= 0 && beam < n && ix.ends[beam] >= 2; };
  std::size_t kept = first_corner;
  for (std::size_t i = first_corner; i < edges->size(); ++i)
    if ((*edges)[i].kind != EdgeKind::kCorner || is_joint((*edges)[i].beam)) (*edges)[kept++] = (*edges)[i];
  edges->resize(kept);
}

namespace {

// Total least squares line through the returns of a segment, without beam `skip` (the
// corner itself, which may lie on either wall): point and unit direction.
bool FitLine(const PreparedScan& scan, const ScanSegment& s, int skip, Eigen::Vector2d* point,
             Eigen::Vector2d* dir) {
  const int n = scan.size();
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  int count = 0;
  for (int k = 0; k < s.count; ++k) {
    const int b = (s.first + k) % n;
    if (b == skip || !scan.HasReturn(b)) continue;
    mean += scan.points[b];
    ++count;
  }
  if (count < 2) return false;
  mean /= count;
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (int k = 0; k < s.count; ++k) {
    const int b = (s.first + k) % n;
    if (b == skip || !scan.HasReturn(b)) continue;
    const Eigen::Vector2d d = scan.points[b] - mean;
    sxx += d.x() * d.x();
    sxy += d.x() * d.y();
    syy += d.y() * d.y();
  }
  const double angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);  // major axis
  *point = mean;
  *dir = Eigen::Vector2d(std::cos(angle), std::sin(angle));
  return true;
}

}  // namespace

void AssignSegmentLengths(const PreparedScan& scan, const std::vector<ScanSegment>& leaves,
                          std::vector<EdgeCandidate>* edges, const LeafIndex* index) {
  const int n = scan.size();
  LeafIndex local;
  if (!index) {
    local.Build(leaves, n);
    index = &local;
  }
  // The wall's direction: the line fitted to all of its returns, oriented first to last.
  // The end points alone made a short far wall's direction noise: a mixed pixel at the
  // jump (10 cm at 9.8 m) turned an 8-beam pier 23 deg off the facade. A long wall's end
  // points are far enough apart (the fit over hundreds of beams per candidate doubled the
  // detector's time on a 1067-beam scan).
  constexpr int kFitBeams = 40;
  auto direction = [&](const ScanSegment& s) -> Eigen::Vector2d {
    const Eigen::Vector2d d = scan.points[s.last(n)] - scan.points[s.first];
    if (!d.allFinite() || d.norm() <= 1e-6) return Eigen::Vector2d::Zero();
    Eigen::Vector2d p, fitted;
    if (s.count >= 3 && s.count <= kFitBeams && FitLine(scan, s, -1, &p, &fitted) && fitted.allFinite())
      return fitted.dot(d) >= 0.0 ? fitted : Eigen::Vector2d(-fitted);
    return d.normalized();
  };
  for (EdgeCandidate& e : *edges) {
    const bool valid = e.beam >= 0 && e.beam < n;
    const int at = valid ? index->longest[e.beam] : -1;
    const ScanSegment* wall = at >= 0 ? &leaves[at] : nullptr;
    e.segment_beams = wall ? wall->count : 0;
    e.segment_length = 0.0;
    e.wall_direction.setZero();
    e.other_wall_direction.setZero();
    if (wall && wall->count >= 2) {
      e.wall_direction = direction(*wall);
      if (e.wall_direction.squaredNorm() > 0.0)
        e.segment_length = (scan.points[wall->last(n)] - scan.points[wall->first]).norm();
    }
    if (e.kind == EdgeKind::kCorner && valid) {
      for (const int other : {index->starting[e.beam], index->ending[e.beam]}) {
        if (other < 0 || other == at || leaves[other].count < 3) continue;
        e.other_wall_direction = direction(leaves[other]);
      }
    }
  }
}

void RefineCorners(const PreparedScan& scan, const std::vector<ScanSegment>& leaves,
                   std::vector<EdgeCandidate>* edges, const LeafIndex* index) {
  const int n = scan.size();
  constexpr int kReach = 6;  // beams on each side of the corner looked at
  auto at = [&](int b, int k) { return ((b + k) % n + n) % n; };
  LeafIndex local;
  if (!index) {
    local.Build(leaves, n);
    index = &local;
  }
  for (EdgeCandidate& e : *edges) {
    if (e.kind != EdgeKind::kCorner) continue;
    if (e.beam < 0 || e.beam >= n) continue;
    const int i_before = index->ending[e.beam], i_after = index->starting[e.beam];
    if (i_before < 0 || i_after < 0) continue;
    const ScanSegment* before = &leaves[i_before];
    const ScanSegment* after = &leaves[i_after];
    const int lo = -std::min(kReach, before->count - 1), hi = std::min(kReach, after->count - 1);
    if (lo > -2 || hi < 2) continue;
    // 1. The split beam of a long chord can sit a few beams off the bend, where noise
    //    decides the maximum of a flat distance profile. Against the local chord spanning
    //    both arms the bend is a sharp maximum.
    const Eigen::Vector2d& a = scan.points[at(e.beam, lo)];
    const Eigen::Vector2d& c = scan.points[at(e.beam, hi)];
    const Eigen::Vector2d chord = c - a;
    if (!chord.allFinite() || chord.norm() < 1e-6) continue;
    const Eigen::Vector2d nrm = Eigen::Vector2d(-chord.y(), chord.x()).normalized();
    int best_k = 0;
    double best_d = -1.0;
    for (int k = lo + 1; k < hi; ++k) {
      const int b = at(e.beam, k);
      if (!scan.HasReturn(b)) continue;
      const double d = std::abs(nrm.dot(scan.points[b] - a));
      if (d > best_d) {
        best_d = d;
        best_k = k;
      }
    }
    const int corner = at(e.beam, best_k);
    e.beam = corner;
    e.point = scan.points[corner];
    e.range = scan.ranges[corner];
    // 2. Between beams: intersect the lines of the two arms next to it.
    const ScanSegment arm1{at(corner, lo - best_k), -best_k + lo < 0 ? best_k - lo : 0};
    const ScanSegment arm2{at(corner, 1), hi - best_k};
    if (arm1.count < 2 || arm2.count < 2) continue;
    Eigen::Vector2d pa, da, pb, db;
    if (!FitLine(scan, arm1, -1, &pa, &da) || !FitLine(scan, arm2, -1, &pb, &db)) continue;
    const double cross = da.x() * db.y() - da.y() * db.x();
    if (std::abs(cross) < std::sin(0.35)) continue;  // under 20 deg apart: no sharp corner
    const Eigen::Vector2d w = pb - pa;
    const Eigen::Vector2d q = pa + ((w.x() * db.y() - w.y() * db.x()) / cross) * da;
    // The true corner lies within a beam of the corner beam in bearing; an intersection
    // outside that comes from an arm whose line is poorly known.
    if (!q.allFinite() || q.norm() < 1e-6) continue;
    const double off = std::abs(std::atan2(e.point.x() * q.y() - e.point.y() * q.x(), e.point.dot(q)));
    if (off > scan.angle_increment || std::abs(q.norm() - e.range) > 0.5) continue;
    e.point = q;
    e.range = q.norm();
  }
}

}  // namespace uavm
