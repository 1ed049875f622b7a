// lidar_window_detector.h — Window detection from one 2D laser scan (thesis 3.2).
//
// Pipeline per scan: validate (PrepareScan) -> edge candidates by Successive Edge
// Following (Alg. 1) and Iterative End-Point Fit corners (Alg. 2) -> either edge pairs
// linked to existing window estimates (Alg. 3) or standalone pairs matching an a-priori
// window width (Alg. 4). The detector owns its scratch buffers, so after the first scans
// of a given size it does not allocate.
#pragma once

#include <optional>
#include <vector>

#include "engine/common/angles.h"
#include "engine/common/pose.h"
#include "engine/common/window_geometry.h"
#include "engine/perception/edge_candidates.h"
#include "engine/perception/facade_lines.h"
#include "engine/perception/laser_scan.h"
#include "engine/perception/window_detections.h"

namespace uavm {

struct LidarDetectorParams {
  // Alg. 1: range jump between neighbouring beams that separates segments [m]. Larger
  // than range noise and than the beam-to-beam step on a wall seen at 70 deg incidence
  // from 10 m with 0.54 deg beams (0.26 m).
  double d_thr_sef = 0.3;
  // Place jump edges half a beam towards the gap (halves the edge quantisation error).
  bool sub_beam_edges = true;
  // Alg. 2: distance from the chord that splits a segment / makes a corner [m] (thesis: 0.1).
  double d_thr_iepf = 0.1;
  // [m/m] ... or this times the range if more: range noise grows with the range (5 mm +
  // 0.3 % in our labelled scans: 3 sigma is 0.1 m at 10 m), and at 10-15 m a fixed 0.1 m
  // split walls at noise into short segments whose direction is noise.
  double d_thr_iepf_per_m = 0.01;
  // eq. 3.5 / 3.12: altitude tolerance for a window to be in the scan plane [m]; covers
  // altitude error and the scan plane's tilt over the detection distance.
  double h_tol = 0.5;

  // Alg. 3 (linking to estimates).
  double alpha = 0.5;      // eq. 3.6: weight of d_cent [-]
  double d_cor_max = 0.6;  // eq. 3.7: max distance of an edge from the estimate's corner [m]
  double w_w_min = 0.6;    // eq. 3.9: narrowest plausible window [m]
  double w_w_max = 5.0;    // eq. 3.9: widest plausible window [m]

  // SPACE_IS_EMPTY (eq. 3.10-3.11, 3.14).
  double f_max = 0.2;             // max fraction of beams between the edges not beyond the window
  double d_beyond_outside = 0.2;  // [m] a beam counts as through the window when it goes this far behind it
  double d_empty = 1.0;           // [m] eq. 3.14: free space required behind a window seen from inside
  // [m] returns less than this behind the window line and within reveal_tolerance of a
  // jamb (along the line) are the jamb's reveal: left out of SPACE_IS_EMPTY. Walls are
  // 0.1-0.5 m thick.
  double max_reveal_depth = 0.6;
  // [m] of the jamb along the line (plus its beams' spacing on the wall), and in front of it
  double reveal_tolerance = 0.05;
  // [m] the indoor (sensitivity) mode's range on dark and black surfaces: from inside,
  // farther gaps without a single return are not reported (a cover may be beyond reach).
  double black_range = 10.0;

  // Alg. 4 (standalone detection from a-priori widths).
  int l_min = 8;                       // [beams] one edge must end a wall segment at least this long
  double l_min_length = 0.25;          // [m] ... or one this long in metres (of >= 3 beams)
  double w_tol = 0.25;                 // [m] eq. 3.13
  double fov_min = DegToRad(3.0);      // [rad] eq. 3.15: minimal angle the window subtends
  double f_min_finite = 0.3;           // outside: min fraction of returns between the edges
  double d_duplicate = 0.3;            // [m] detections with closer centres are the same window
  // [m] weight of a pair's misalignment with its edges' walls (sine of the angle) against
  // its width error, when choosing among pairs of one window.
  double alignment_weight = 0.5;
  // [rad] pairs whose line turns more than this from the wall of either edge are not a
  // window in that wall (e.g. the far edge found at the inner end of a reveal).
  double max_misalignment = DegToRad(30.0);
  // [m] Pairs whose edges end walls running along the pair (within max_misalignment),
  // this far apart across the better placed one (plus its direction's uncertainty over
  // the pair's width), are no window in one wall: a pillar's face before the facade,
  // paired with a jamb.
  double max_jamb_offset = 0.3;
  // From inside, a jump edge ending a wall at right angles to the pair is aligned too (a
  // reveal's end, a side wall's end at a corner).
  bool perpendicular_jambs = true;
  // [m] edges whose beams fall further apart than this on their wall (far away or at
  // grazing incidence) are too coarse to place a window: such pairs are not reported.
  double max_edge_spacing = 0.2;
  // [m] a dark gap whose centre is this close to one verified open is a window (the
  // centres move with the edges' quantisation and the localisation's drift between scans).
  double d_verified = 0.5;

  // Openings in a sunlit facade, seen in the indoor (sensitivity) mode outside
  // (DetectInSunlitFacade): the mode is blind to the sunlit wall, so the opening is a run
  // of returns from behind the facade line (the outdoor mode's, FacadeLines) between
  // beams without return.
  bool sun_openings = true;
  // [m] a return this far behind the facade line (perpendicular) comes from the room:
  // deeper than any reveal, shutter or cover in the wall (walls 0.1-0.5 m thick).
  double sun_d_through = 0.6;
  // [m] a return this far in front of the facade line is something before the wall (an
  // obstacle, smoke): the opening's extent is not known there.
  double sun_d_front = 0.3;
  // [beams] the run must be bounded by this many beams without return on each side (the
  // sunlit wall); fewer inside it are dropouts.
  int sun_min_silent = 3;
  // [m] ... spanning at least this along the line (a pier's width; a few beams without
  // return in a row inside the room's view are dropouts, in a smoke-filled room often).
  double sun_min_wall = 0.25;
  // Least fraction of the run's returns that come from the room (the rest: its reveals).
  double sun_f_through = 0.5;
  // [m] an opening may lie this far along the facade line beyond the wall the outdoor
  // mode saw (a smoke plume before the facade hides 2-6 m of it).
  double sun_reach = 6.0;
  // [m] ... but not past a corner: another facade line crossing it within this of both
  // lines' seen extents (of the line's, within it of an end).
  double sun_corner_margin = 1.0;
  // [rad] beams meeting the facade line at more than this incidence are not used.
  double sun_max_incidence = DegToRad(70.0);
  // [m] the UAV must be at least this far in front of the facade line.
  double sun_min_distance = 0.5;
  // The mode must be blind to the facade line (BlindToFacade): of the beams meeting it
  // where the outdoor mode saw the wall — within sun_blind_range, at incidences up to
  // sun_blind_incidence — at least sun_min_blind_beams return nothing, and at most
  // sun_max_face_fraction of those that do not or that return from the wall's face
  // (within sun_face_tolerance x (1 m + range) of the line) return from the face.
  int sun_min_blind_beams = 10;
  double sun_max_face_fraction = 0.25;
  double sun_blind_range = 20.0;                 // [m]
  double sun_blind_incidence = DegToRad(80.0);   // [rad]
  double sun_face_tolerance = 0.01;              // [m/m]
  // The facade lines those openings are put on (the engine pipeline's FacadeLines).
  FacadeLinesSettings facade;

  ScanLimits limits;
};

// Where the scan was taken from, and what the mission knows.
struct LidarScanContext {
  Pose uav;             // world pose of the UAV (and LiDAR) when the scan was taken
  bool inside = false;  // UAV inside the building: eq. 3.14 applies, outside-only filters do not
  // World-frame direction [rad] from the UAV towards the building, when known: pairs in
  // the opposite half-plane are skipped (Alg. 4, line 11).
  std::optional<double> building_direction;
  // The scan cannot see black surfaces (the RPLIDAR's stability mode), so a gap without
  // returns may be a black cover: outside, Alg. 4 line 10 (f_min_finite) refuses it.
  // False for a scan that sees black (sensitivity mode): covers are then walls.
  bool black_invisible = true;
  // Centres (x, y [m, world], window altitude z [m]) of dark gaps that a scan seeing black
  // found open (a window onto a smoke-filled room: see DarkGapVerifier). A dark gap at one
  // of them (within d_verified, at that altitude) is reported as a window after all.
  const std::vector<Eigen::Vector3d>* verified_open = nullptr;
};

// An existing estimate as Alg. 3 sees it.
struct EstimateForLinking {
  int id = -1;
  WindowGeometry geometry;
};

// Counters of what the detector skipped, and why.
struct LidarDetectorStats {
  std::uint64_t scans = 0;
  std::uint64_t scans_rejected = 0;
  ScanRejection last_rejection = ScanRejection::kNone;
  BeamDefects beams;
};

class LidarWindowDetector {
 public:
  explicit LidarWindowDetector(const LidarDetectorParams& params = {});

  // Validates the scan and finds edge candidates (Alg. 1 + Alg. 2). Returns false, with
  // the reason in stats(), when the scan is refused; candidates are then empty.
  bool ProcessScan(const LaserScan& scan);

  // Alg. 3: pairs of candidates that fit existing estimates. Appends to `out`.
  void LinkToEstimates(const std::vector<EstimateForLinking>& estimates,
                       const LidarScanContext& ctx, std::vector<LidarWindowDetection>* out);

  // Alg. 4: pairs of candidates matching an a-priori window width. Appends to `out`.
  void DetectStandalone(const std::vector<AprioriWindow>& apriori, const LidarScanContext& ctx,
                        std::vector<LidarWindowDetection>* out);

  // Outside, in a scan of the indoor (sensitivity) mode in the sun: openings in the facade
  // lines the outdoor mode saw (`facade`), as Alg. 4 pairs. The mode returns nothing from
  // sunlit surfaces (the facade's wall), so an opening is a run of beams returning from
  // behind a facade line — from the room, sun_d_through deep, and from its shaded
  // reveals — bounded on both sides by sun_min_silent beams without return (the wall);
  // its edges are where the bounding beams meet the line. Width (eq. 3.13) and altitude
  // (eq. 3.12) must match an a-priori window; line 8's field of view, line 12's side of
  // the building and max_edge_spacing apply; beyond black_range nothing is reported. A
  // black cover or a shutter in the opening returns at the line (or nothing), never from
  // the room. Appends to `out`, skipping windows already there (d_duplicate).
  void DetectInSunlitFacade(const std::vector<AprioriWindow>& apriori, const LidarScanContext& ctx,
                            const std::vector<FacadeLine>& facade, std::vector<LidarWindowDetection>* out);

  // Pairs of the last DetectStandalone that passed every test but f_min_finite (and were
  // not verified open): black covers, or windows onto smoke the scan could not see through.
  const std::vector<LidarWindowDetection>& dark_gaps() const { return dark_gaps_; }

  const std::vector<EdgeCandidate>& candidates() const { return candidates_; }
  const std::vector<ScanSegment>& segments() const { return leaves_; }
  const PreparedScan& scan() const { return scan_; }
  const LidarDetectorStats& stats() const { return stats_; }
  const LidarDetectorParams& params() const { return params_; }

 private:
  struct Gap {
    int beams = 0;          // beams strictly between the two edges
    int beams_through = 0;  // of those, beams reaching beyond the window line (+ margin)
    int beams_finite = 0;   // of those, beams with a return
    // The walk stopped once too many beams stopped at the window line for the space to be
    // empty whatever the rest do: the counts cover part of the gap, SpaceIsEmpty is false.
    bool cut_short = false;
  };
  // SPACE_IS_EMPTY's counts for the beams between candidates a and b. Stops early when
  // the space cannot be empty (a noisy scan has thousands of candidate pairs, and walking
  // every gap to its end made one scan take a quarter of a second).
  Gap MeasureGap(const EdgeCandidate& a, const EdgeCandidate& b, double margin) const;
  bool SpaceIsEmpty(const Gap& gap) const;
  // [m] the spacing of the edge's beams on its wall: how well the edge is placed.
  double EdgeSpacing(const EdgeCandidate& e) const;
  LidarWindowDetection MakeDetection(const EdgeCandidate& a, const EdgeCandidate& b,
                                     const LidarScanContext& ctx) const;

  // The steps of Alg. 4 for one pair of candidates, in the order they are tested.
  // Line 6: the a-priori window (eq. 3.12 altitude, eq. 3.13 width) the pair fits best —
  // of those that fit, the one whose opening the scan plane crosses (least outside its
  // height), then the least width error; -1 when none fits within w_tol; its width error
  // in *match_err, and in *ambiguous whether another fits as well at an altitude more
  // than h_tol away.
  int MatchApriori(const std::vector<AprioriWindow>& apriori, double u_z, double width,
                   double* match_err, bool* ambiguous) const;
  // Line 5: the edge ends a wall segment of l_min beams, or of l_min_length metres.
  bool LongEnoughWall(const EdgeCandidate& e) const;
  // Line 12: outside, the pair lies in the half-plane towards the building.
  bool FacesBuilding(const EdgeCandidate& a, const EdgeCandidate& b,
                     const LidarScanContext& ctx) const;
  // Inside with a scan that sees black: an empty gap reaching beyond black_range.
  bool MaybeBeyondBlackRange(const EdgeCandidate& a, const EdgeCandidate& b, const Gap& gap,
                             const LidarScanContext& ctx) const;
  // sin of the largest angle between the pair's line and the walls its edges end.
  double WallMisalignment(const EdgeCandidate& a, const EdgeCandidate& b, bool inside) const;
  // Whether a and b end walls that run along the pair, parallel to each other, but more
  // than max_jamb_offset apart across them (two faces, not one wall).
  bool OnOffsetWalls(const EdgeCandidate& a, const EdgeCandidate& b) const;
  // A dark gap at a centre a scan seeing black found open (ctx.verified_open).
  bool VerifiedOpen(const LidarWindowDetection& det, const LidarScanContext& ctx) const;
  // Appends the best-scored pair of each window to `out`, dropping the pairs near it.
  void KeepBestPairs(std::vector<LidarWindowDetection>* out);

  LidarDetectorParams params_;
  PreparedScan scan_;
  std::vector<EdgeCandidate> candidates_;
  std::vector<ScanSegment> sef_segments_;
  std::vector<ScanSegment> leaves_;
  std::vector<ScanSegment> stack_;
  LeafIndex leaf_index_;  // which of leaves_ end at each beam
  // For each beam, the first beam at or after it (in array order) with a return, or the
  // scan's size: MeasureGap steps over a run of beams without return at once.
  std::vector<int> next_return_;
  struct Scored {
    LidarWindowDetection detection;
    double score;
  };
  std::vector<Scored> standalone_;
  std::vector<int> long_walls_;  // candidates ending a long enough wall (Alg. 4 line 5), in order
  std::vector<LidarWindowDetection> dark_gaps_;
  // DetectInSunlitFacade: what each beam sees of one facade line.
  enum class SunBeam : std::uint8_t { kOff, kSilent, kThrough, kAtLine, kFront };
  std::vector<SunBeam> sun_beams_;
  struct SunRun {  // consecutive beams with a return along a facade line (walk order)
    int first = 0, last = 0;
    int through = 0, at_line = 0, front = 0;  // of its beams: from the room, at the line, before it
    bool bounded_before = false, bounded_after = false;  // by sun_min_silent beams without return
  };
  std::vector<SunRun> sun_runs_;
  // The scan is blind to `line` where the outdoor mode saw it (sun_beams_ classified on it).
  bool BlindToFacade(const LidarScanContext& ctx, const FacadeLine& line, double d0) const;
  // One facade line's openings (DetectInSunlitFacade).
  void SunlitOpeningsOnLine(const std::vector<AprioriWindow>& apriori, const LidarScanContext& ctx,
                            const FacadeLine& line, const std::vector<FacadeLine>& facade,
                            std::vector<LidarWindowDetection>* out);
  // A return (UAV frame) lies on a facade line other than `line`, at its face or in its
  // recess (within sun_d_front in front, less than sun_d_through behind, along its extent).
  bool OnAnotherWall(const Eigen::Vector3d& uav, const Eigen::Vector2d& point_body, double yaw, const FacadeLine& line,
                     const std::vector<FacadeLine>& facade) const;
  LidarDetectorStats stats_;
};

}  // namespace uavm
