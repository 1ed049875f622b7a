// dark_gap_verifier.h — Telling a window onto smoke from a black cover, with the other
// LiDAR mode.
//
// Outside, the RPLIDAR's stability mode cannot see black covers, so Alg. 4 refuses gaps
// without returns (f_min_finite). But a window onto a smoke-filled room is such a gap too:
// the stability mode loses the room's walls in smoke (thesis 6.4, 6.6 — left open there,
// with switching the LiDAR to its indoor mode outside as the suggested way). This does
// that: the detector reports the refused pairs ("dark gaps", world frame); when a scan in
// the sensitivity mode is taken outside, each recent dark gap is looked at through it.
// The sensitivity mode sees through smoke and sees black; a beam that crosses the gap and
// returns from well behind it (from the room) says the gap is open. A black cover returns
// at the wall line (or, sunlit, not at all), so it is never verified. Verified gaps are
// then windows for the stability scans that follow (LidarScanContext::verified_open).
//
// The mission provides the sensitivity scans: enter_explore_exit.lua switches the LiDAR's
// mode briefly now and then while it searches a facade (param dark_check).
//
// The same looks also find openings closed: where the beams crossing a dark gap, or any
// window estimate whose height the scan plane crosses, return at its line and across its
// width, a surface fills it (a cover). Such openings are remembered with their plane and
// extent (closed()); the command check refuses trajectories through them
// (CommandSurroundings::closed), so a line into a cover is refused even after the
// sensitivity scans that saw it left the bumper. Only positive evidence closes: a beam
// without return says nothing (sunlit, or out of reach); a later look that finds the
// opening open forgets it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/common/pose.h"
#include "engine/common/window_geometry.h"
#include "engine/perception/laser_scan.h"
#include "engine/perception/lidar_window_detector.h"
#include "engine/perception/window_detections.h"

namespace uavm {

struct DarkGapParams {
  int max_age_scans = 40;        // a dark gap waits this many scans (3 s at 13 Hz) for a look
  double d_same = 0.5;           // [m] dark gaps with closer centres (at one altitude) are one gap
  // [m] only a scan this close to the plane the gap was seen in looks at it: the same
  // opening, not the wall above or the window of another floor.
  double plane_tol = 0.3;
  double edge_margin = 0.15;     // [m] beams this close to an edge are not counted (the jambs)
  // [m] a return this far behind the gap's line (perpendicular to it) comes from the room.
  // The gap's line is from an earlier scan, placed with that scan's pose: a cover (in the
  // wall's middle plane, up to ~0.25 m behind the face) looked at with a localisation
  // that drifted since (GPS-like outside: 0.15-0.35 m, correlated over tens of seconds,
  // plus yaw noise x range) can seem 0.5 m behind it. 1 m is also the free depth the
  // opening check (depth_behind) requires of a passable window anyway.
  double d_behind = 1.0;
  int min_beams = 4;             // beams that must cross the gap for a verdict
  // Fraction of the crossing beams that must return from behind. Smoke thins returns in
  // the sensitivity mode too (a 10 m path through density 0.8/m keeps ~2 in 3); a cover
  // lets none through.
  double min_open_fraction = 0.3;
  int max_pending = 16;
  int max_verified = 16;
  // [m] a return this close to an opening's line (either side) is a surface in it: a cover
  // in the wall's middle plane plus the localisation's drift since the opening was seen.
  double d_at_line = 0.5;
  // Of the crossing beams, this many must return at the line (and spread over half the
  // opening's width) for it to be closed.
  double min_closed_fraction = 0.8;
  // [m] the tilted scan plane must cross the opening this far from its sill and lintel
  // (the tilt taken either way) for a return at the line to count as a surface.
  double closed_plane_margin = 0.3;
  int max_closed = 16;
};

struct DarkGapStats {
  std::uint64_t looked_at = 0;  // gap checks with enough crossing beams
  std::uint64_t verified = 0;
  std::uint64_t refused = 0;    // looked at, and closed
  std::uint64_t out_of_reach = 0;  // beams crossing a gap beyond black_range (no verdict from them)
  std::uint64_t occluded = 0;      // beams returning short of a gap's line (no verdict from them)
  std::uint64_t closed = 0;        // looks that found a surface across an opening
};

class DarkGapVerifier {
 public:
  explicit DarkGapVerifier(const DarkGapParams& params = {});

  // Dark gaps from a stability-mode scan (LidarWindowDetector::dark_gaps()).
  // `apriori`: the windows whose widths Alg. 4 matched (their heights are the gaps' extent).
  void AddCandidates(const std::vector<LidarWindowDetection>& gaps,
                     const std::vector<AprioriWindow>* apriori = nullptr);
  // A scan that sees black and through smoke (sensitivity mode), taken outside at `pose`.
  // Only beams that could have seen a cover in the gap give a verdict: those that reach
  // the gap's line (no return short of it) within `black_range` of the sensor (the
  // sensitivity mode's range on black, LidarDetectorParams::black_range). A gap farther
  // away, or hidden behind something nearer, is neither verified nor refused.
  void Look(const PreparedScan& scan, const Pose& pose, double black_range);
  // The same scan looks at the estimates whose height its plane crosses: a surface across
  // one closes it (closed()), an open look forgets that. Any place, any estimation mode.
  void LookAtEstimates(const PreparedScan& scan, const Pose& pose, double black_range,
                       const std::vector<EstimateForLinking>& estimates);
  // Called once per scan of either mode: ages the pending gaps.
  void NextScan();

  // Centres of the gaps verified open: x, y [m, world] and the window altitude z [m].
  const std::vector<Eigen::Vector3d>& verified_open() const { return verified_; }
  int pending() const { return static_cast<int>(pending_.size()); }
  // Openings found closed (dark gaps and estimates), the latest look's edges.
  const std::vector<ClosedOpening>& closed() const { return closed_; }
  const DarkGapStats& stats() const { return stats_; }
  void Reset();

 private:
  struct Pending {
    Eigen::Vector2d e1, e2;
    double z, scan_z;  // the window's altitude (a-priori) and the plane it was seen in
    double height;     // [m] the a-priori window's (its extent when found closed)
    int age;
  };
  // What the beams of one scan crossing the line e1-e2 say.
  struct Beams {
    double length = 0.0;
    int crossing = 0;  // within reach, not hidden
    int open = 0;      // of those, returning from well behind the line
    int at_line = 0;   // returning at the line, between the jambs, sill and lintel
    double u_min = 1e300, u_max = -1e300;  // [m] along the line, where those returned
  };
  // Returns at the line count as a surface only where the (tilted) scan plane crosses it
  // between z_min and z_max.
  Beams LookThrough(const PreparedScan& scan, const Pose& pose, const Eigen::Vector2d& e1, const Eigen::Vector2d& e2,
                    double z_min, double z_max, double black_range);
  bool IsOpen(const Beams& b) const;
  bool IsClosed(const Beams& b) const;
  void RememberClosed(const ClosedOpening& c);
  void ForgetClosed(const Eigen::Vector2d& centre, double z);
  DarkGapParams params_;
  std::vector<Pending> pending_;
  std::vector<Eigen::Vector3d> verified_;
  std::vector<ClosedOpening> closed_;
  DarkGapStats stats_;
};

}  // namespace uavm
