// opening_check.h — Is what the LiDAR detector calls a window an opening the UAV can fly
// through? Checked on the scan the detection came from, in the window's own frame.
//
// The detector's SPACE_IS_EMPTY (eq. 3.10-3.11) lets a fifth of the beams between the
// edges return short of the window: enough for a mullion, bars or a post right behind
// the opening to pass, and it measures "behind the window" along the beam, so a closed
// shutter recessed 0.15 m into a thick wall, seen at ~49 deg, looks 0.23 m deep. This
// check, run on every detection before the estimator sees it:
//   - measures each beam's depth perpendicular to the window line (a recess is as deep
//     seen obliquely as face-on) and refuses the pair when more than f_max of its beams
//     stop in front of d_beyond (outside) / d_empty (inside) — SPACE_IS_EMPTY, perpendicular;
//   - collects the returns inside the opening (between the jambs, from `depth_front` in
//     front of the line to `depth_behind` behind it): the mullion of a divided window,
//     bars, an obstacle close behind. They cut the opening into free parts; each part at
//     least `min_width` wide (the UAV's width plus margins) is reported as a window of
//     its own, the others are dropped. A window without such returns is reported as is;
//   - each such part must have been seen open: at least f_min_finite of its beams return
//     from behind depth_behind (the room), or return nothing where the scan would have
//     seen a black cover (`black_reach`). A no-return beam in a scan blind to black, or
//     beyond the sensitivity mode's black_range, says nothing: a cover seen obliquely
//     from ~10 m returned on its near half only, and its far half was a "window".
// So a divided window (two 1 m sashes either side of a mullion) is two openings too
// narrow for the UAV, and never becomes an estimate.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "engine/common/pose.h"
#include "engine/perception/laser_scan.h"
#include "engine/perception/window_detections.h"

namespace uavm {

struct OpeningCheckParams {
  // [m] narrowest passable opening: the 0.8 m body, twice the bumper's margin (0.2 m).
  double min_width = 1.2;
  double depth_front = 0.3;   // [m] returns this far in front of the window line block it (frames, sills)
  double depth_behind = 1.0;  // [m] and this far behind it (the body's length into the room)
  // [m] a cover lies behind the window line (in the wall's middle plane, a reveal deep):
  // a gap without returns farther than black_range minus this cannot be told from a
  // cover by a scan that sees black only to black_range.
  double black_margin = 0.5;
  // [m] outside, a scan taken this close to a window's line is taken in its threshold
  // (SeenFromThreshold, FilterFlightDetections): the mission's "inside" flips at the
  // window's middle plane, from within the wall the scans see the room, and the jambs
  // are seen at grazing incidence both ways along the facade.
  double threshold_zone = 1.0;
};

// SPACE_IS_EMPTY's thresholds, the detector's own (LidarDetectorParams): f_max, and the
// depth a beam must reach behind the line, d_beyond_outside / d_empty (inside); and what
// the scan can see: a beam without a return is a look at empty space only if it meets
// the window line within `black_reach` [m] less OpeningCheckParams::black_margin
// (black_range for a scan in the sensitivity mode inside; 0 for a scan blind to black
// or to sunlit surfaces; infinity for a gap verified open), and a part of the opening
// needs f_min_finite of its beams seen open.
struct SpaceIsEmptyThresholds {
  double f_max = 0.2;
  double d_beyond_outside = 0.2;
  double d_empty = 1.0;
  double f_min_finite = 0.3;
  double black_reach = std::numeric_limits<double>::infinity();
};

struct OpeningCheckStats {
  std::uint64_t checked = 0;
  std::uint64_t refused_recess = 0;   // SPACE_IS_EMPTY failed on perpendicular depths
  std::uint64_t refused_blocked = 0;  // returns inside left no part wide enough
  std::uint64_t refused_unseen = 0;   // no part wide enough was seen open (no return where black is unseen)
  std::uint64_t divided = 0;          // reported as one or more narrower parts
};

// Checks `det` (world frame, from the scan `scan` taken at `pose`) and appends the
// passable openings it describes to `out` (0, 1 or more). Returns how many.
int CheckOpening(const PreparedScan& scan, const Pose& pose, bool inside, const LidarWindowDetection& det,
                 const OpeningCheckParams& params, const SpaceIsEmptyThresholds& space,
                 std::vector<LidarWindowDetection>* out,
                 OpeningCheckStats* stats);

// Whether `far` is seen through `near` from the scan origin at `pose`: the ray to far's
// centre crosses near's edge segment first, well in front of far. A window seen through
// another opening from outside cannot be judged from here (the look passes the first
// opening; the farther one is a window of the far wall, seen from inside).
bool SeenThrough(const LidarWindowDetection& far, const LidarWindowDetection& near, const Pose& pose,
                 double min_depth = 0.5);

// Whether the scan origin at `pose` is within `zone` [m] of the line of `window`, between
// its edges or up to `zone` beyond them: in the window's threshold.
bool WithinThreshold(const LidarWindowDetection& window, const Pose& pose, double zone);

// Whether the scan origin at `pose` stands in the threshold of the opening `near`: within
// `zone` [m] of its line, between its edges (and `zone` beyond them), and `far`'s centre
// lies more than `min_depth` off that line. Flying through a window, the UAV is in the
// wall (the mission's "inside" flips at the window's middle plane) and its scans see the
// room: the ray to an interior doorway or a gap between furniture no longer crosses the
// window's segment (SeenThrough), yet nothing it sees off the window's line is a window
// seen from outside.
bool SeenFromThreshold(const LidarWindowDetection& far, const LidarWindowDetection& near, const Pose& pose,
                       double zone = 1.0, double min_depth = 0.5);

}  // namespace uavm
