// edge_candidates.h — Window edge candidates found in a scan, and the scan segments.
//
// Candidates come from two places (thesis 3.2.1): range jumps found by the modified
// Successive Edge Following (start and end edges), and corners sticking out towards
// the UAV found by Iterative End-Point Fit. Each remembers how long the wall segment it
// belongs to is, which the standalone detector (Alg. 4) uses to reject noise.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/perception/laser_scan.h"

namespace uavm {

enum class EdgeKind : std::uint8_t {
  kStartEdge,  // eq. 3.3: the next range is farther by more than d_thr
  kEndEdge,    // eq. 3.4: the previous range was farther by more than d_thr
  kCorner,     // Alg. 2: an IEPF split point on the UAV's side of its chord
};
const char* ToString(EdgeKind kind);

struct EdgeCandidate {
  int beam = -1;                                  // index into the scan
  EdgeKind kind = EdgeKind::kStartEdge;
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  // [m] UAV frame
  double range = 0.0;                             // [m] |point|
  int segment_beams = 0;  // beams in the longest final IEPF segment ending at this beam
  double segment_length = 0.0;  // [m] end to end of that segment
  // Unit direction of that segment (the wall the edge belongs to); zero when unknown.
  Eigen::Vector2d wall_direction = Eigen::Vector2d::Zero();
  // A corner joins two walls: the direction of the other final segment meeting at it
  // (of at least 3 beams); zero when there is none. At a window's jamb seen obliquely one
  // of the two is the facade, the other the reveal or the building's side wall, and
  // either may be the longer.
  Eigen::Vector2d other_wall_direction = Eigen::Vector2d::Zero();
};

// Beams first, first+1, ..., first+count-1, modulo the scan size on a circular scan.
struct ScanSegment {
  int first = 0;
  int count = 0;
  int last(int n) const { return (first + count - 1) % n; }
};

// Algorithm 1, Modified Successive Edge Following. Appends start/end edges to `edges`
// and writes the segments between range jumps to `segments` (cleared first). Segments
// may wrap around the array end of a circular scan; their end points always have a
// return, interior beams may not. A circular scan without any jump is one segment.
// With sub_beam_edges the edge point is moved along the wall to half a beam towards
// the gap (the expected position of the true edge); `beam` stays the beam it came from.
void SuccessiveEdgeFollowing(const PreparedScan& scan, double d_thr, bool sub_beam_edges,
                             std::vector<EdgeCandidate>* edges,
                             std::vector<ScanSegment>* segments);

// The final segments that end at each beam, looked up in constant time. A noisy scan has
// about as many edges and segments as beams; searching every segment for each edge made
// one scan of 16 384 beams alternating between two ranges take 1.6 s (docs/fuzzing.md,
// "Found by the long runs"). Build() reuses the storage of the last scan of this size.
struct LeafIndex {
  std::vector<int> ends;      // how many segment ends lie on the beam (a one-beam segment counts twice)
  std::vector<int> longest;   // the longest segment starting or ending there (the first of equals), or -1
  std::vector<int> starting;  // the last segment whose first beam it is, or -1
  std::vector<int> ending;    // the last segment whose last beam it is, or -1
  void Build(const std::vector<ScanSegment>& leaves, int n);
};

// Algorithm 2, Iterative End-Point Fit with corner detection. Splits every segment at
// its point farthest from the chord while that distance exceeds d_thr; split points on
// the UAV's side of the chord are appended to `edges` as corners. Then the optional merge
// step of split-and-merge joins neighbouring final segments that are one line within
// d_thr (and drops their corner). The final segments go to `leaves` (cleared first);
// `stack` and `index` are scratch space (index: built on the leaves when it returns).
// Beams without return inside a segment are ignored.
// The threshold is max(d_thr, d_thr_per_m x range) of the point (split) or of the
// segment's farther end (merge): range noise grows with the range, and a fixed threshold
// split far walls at noise (d_thr_per_m = 0: the thesis' fixed threshold).
void IterativeEndPointFit(const PreparedScan& scan, const std::vector<ScanSegment>& segments,
                          double d_thr, std::vector<EdgeCandidate>* edges,
                          std::vector<ScanSegment>* leaves, std::vector<ScanSegment>* stack,
                          LeafIndex* index = nullptr, double d_thr_per_m = 0.0);

// Sets segment_beams, wall_direction and other_wall_direction of every candidate from
// the final segments.
// `index`: built on `leaves` (as IterativeEndPointFit leaves it), or null to build one.
void AssignSegmentLengths(const PreparedScan& scan, const std::vector<ScanSegment>& leaves,
                          std::vector<EdgeCandidate>* edges, const LeafIndex* index = nullptr);

// Moves every corner candidate to the intersection of the lines fitted to the two final
// segments that meet at it: a corner lies between beams, and the beam that split the
// segment can be up to a beam spacing away from it. Corners whose lines are nearly
// parallel, or whose intersection lies more than one beam away in bearing (the line of a
// short, noisy segment), stay where they are.
// `index` as for AssignSegmentLengths.
void RefineCorners(const PreparedScan& scan, const std::vector<ScanSegment>& leaves,
                   std::vector<EdgeCandidate>* edges, const LeafIndex* index = nullptr);

}  // namespace uavm
