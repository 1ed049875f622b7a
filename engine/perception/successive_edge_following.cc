// successive_edge_following.cc — Algorithm 1: range-jump edges and scan segments.
#include <cmath>
#include <limits>

#include "engine/perception/edge_candidates.h"

namespace uavm {

const char* ToString(EdgeKind kind) {
  switch (kind) {
    case EdgeKind::kStartEdge: return "start";
    case EdgeKind::kEndEdge: return "end";
    case EdgeKind::kCorner: return "corner";
  }
  return "unknown";
}

namespace {

// The true edge lies between the last beam on the wall and the first beam into the gap.
// Placing the candidate on the wall line at the bearing half-way between them halves the
// quantisation error (at 5 m and 0.3375 deg: from up to 3 cm to up to 1.5 cm).
Eigen::Vector2d SubBeamEdge(const PreparedScan& scan, int beam, int wall_neighbour, double towards_gap) {
  const Eigen::Vector2d& p = scan.points[beam];
  if (wall_neighbour < 0 || !scan.HasReturn(wall_neighbour)) return p;
  const Eigen::Vector2d t = p - scan.points[wall_neighbour];  // wall direction
  const double bearing = scan.Bearing(beam) + towards_gap * 0.5 * scan.angle_increment;
  const Eigen::Vector2d u(std::cos(bearing), std::sin(bearing));
  // Solve s * u = p + k * t for s (the ray meets the wall line).
  const double det = u.x() * (-t.y()) - u.y() * (-t.x());
  if (std::abs(det) < 1e-12) return p;
  const double s = (p.x() * (-t.y()) - p.y() * (-t.x())) / det;
  const Eigen::Vector2d q = s * u;
  // A grazing wall makes the intersection run away: keep it within one beam step.
  if (!(s > 0.0) || (q - p).norm() > t.norm()) return p;
  return q;
}

EdgeCandidate MakeEdge(const PreparedScan& scan, int beam, EdgeKind kind, bool sub_beam) {
  EdgeCandidate e;
  e.beam = beam;
  e.kind = kind;
  e.point = scan.points[beam];
  if (sub_beam) {
    // A start edge has the gap after it (towards higher bearings), an end edge before it.
    e.point = kind == EdgeKind::kStartEdge ? SubBeamEdge(scan, beam, scan.Prev(beam), 1.0)
                                           : SubBeamEdge(scan, beam, scan.Next(beam), -1.0);
  }
  e.range = e.point.norm();
  return e;
}

ScanSegment Span(int first, int last, int n) {
  int count = last - first + 1;
  if (count <= 0) count += n;
  return {first, count};
}

}  // namespace

void SuccessiveEdgeFollowing(const PreparedScan& scan, double d_thr, bool sub_beam_edges,
                             std::vector<EdgeCandidate>* edges,
                             std::vector<ScanSegment>* segments) {
  segments->clear();
  const int n = scan.size();
  if (n == 0) return;
  const auto& d = scan.ranges;
  // On an open scan the first segment simply starts at beam 0; on a circular scan the
  // segment running over the array start is closed at the very end (seg_first_end).
  int seg_start = (!scan.circular && scan.HasReturn(0)) ? 0 : -1;
  int seg_first_end = -1;
  bool any_edge = false;

  auto end_segment_at = [&](int index) {
    if (seg_start >= 0) {
      segments->push_back(Span(seg_start, index, n));
      seg_start = -1;
    } else if (seg_first_end < 0 && scan.circular) {
      seg_first_end = index;
    }
  };

  // One beam without a return between two returns on one surface (within d_thr) is a
  // dropout, not a gap: the neighbour beyond it stands in. A single dropped beam on a
  // pier cut it into two short walls whose directions were noise; no window is one beam
  // wide (a 1 m window at 15 m spans 11 beams of 0.3375 deg).
  auto beyond_dropout = [&](int i, int nb, int step) {
    const int far = step > 0 ? scan.Next(nb) : scan.Prev(nb);
    return far >= 0 && far != i && scan.HasReturn(far) && std::abs(d[far] - d[i]) < d_thr ? far : nb;
  };
  for (int i = 0; i < n; ++i) {
    // Beams without return are never edges (below, inf - inf is NaN and both tests fail).
    if (!scan.HasReturn(i)) continue;
    int prev = scan.Prev(i), next = scan.Next(i);
    if (prev < 0 || next < 0) continue;  // the ends of an open scan have one neighbour only
    if (!scan.HasReturn(prev)) prev = beyond_dropout(i, prev, -1);
    if (!scan.HasReturn(next)) next = beyond_dropout(i, next, 1);
    const double di = d[i], dp = d[prev], dn = d[next];
    // With di = +inf both tests are false (inf - inf is NaN), so beams without return
    // are never edges; a return next to "no return" is an edge.
    if ((dn - di) > d_thr && std::abs(dp - di) < d_thr) {
      edges->push_back(MakeEdge(scan, i, EdgeKind::kStartEdge, sub_beam_edges));
      any_edge = true;
      end_segment_at(i);
      if (scan.HasReturn(next)) seg_start = next;
    } else if ((dp - di) > d_thr && std::abs(dn - di) < d_thr) {
      edges->push_back(MakeEdge(scan, i, EdgeKind::kEndEdge, sub_beam_edges));
      any_edge = true;
      if (scan.HasReturn(prev)) end_segment_at(prev);
      seg_start = i;
    }
  }

  if (scan.circular) {
    if (seg_start >= 0 && seg_first_end >= 0) {
      segments->push_back(Span(seg_start, seg_first_end, n));
    } else if (!any_edge) {
      // A closed room seen without any jump: the whole ring is one segment, so that
      // IEPF can still find its corners. Start it at a beam with a return.
      int first = -1;
      for (int i = 0; i < n && first < 0; ++i)
        if (scan.HasReturn(i)) first = i;
      bool all = true;
      for (int i = 0; i < n && all; ++i) all = scan.HasReturn(i);
      if (first >= 0 && all) segments->push_back({first, n});
    }
  } else if (seg_start >= 0) {
    int last = n - 1;
    while (last > seg_start && !scan.HasReturn(last)) --last;
    segments->push_back(Span(seg_start, last, n));
  }
}

}  // namespace uavm
