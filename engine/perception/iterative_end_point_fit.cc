// iterative_end_point_fit.cc — Algorithm 2: segment splitting and corner candidates.
#include <cmath>

#include "engine/perception/edge_candidates.h"

namespace uavm {

void IterativeEndPointFit(const PreparedScan& scan, const std::vector<ScanSegment>& segments,
                          double d_thr, std::vector<EdgeCandidate>* edges,
                          std::vector<ScanSegment>* leaves, std::vector<ScanSegment>* stack) {
  leaves->clear();
  const int n = scan.size();
  for (const ScanSegment& root : segments) {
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
      if (k_max < 0 || d_max <= d_thr) {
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
  }
}

void AssignSegmentLengths(const PreparedScan& scan, const std::vector<ScanSegment>& leaves,
                          std::vector<EdgeCandidate>* edges) {
  const int n = scan.size();
  for (EdgeCandidate& e : *edges) {
    int longest = 0;
    for (const ScanSegment& s : leaves) {
      if ((s.first == e.beam || s.last(n) == e.beam) && s.count > longest) longest = s.count;
    }
    e.segment_beams = longest;
  }
}

}  // namespace uavm
