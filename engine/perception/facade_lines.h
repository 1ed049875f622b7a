// facade_lines.h — The facade's wall lines the outdoor (stability) mode saw, remembered
// for the indoor mode's scans outside in the sun.
//
// In the sun the RPLIDAR's indoor (sensitivity) mode is blind to every sunlit surface:
// outside it sees the room through an open window and the reveals the lintel shades,
// but no wall either side, so it has no facade to put a window's edges on. The outdoor
// mode sees the sunlit walls (not behind a smoke plume, which it loses them in). This
// keeps the long wall segments of the outdoor mode's scans outside, in the world frame,
// merged per wall line (the walls either side of a plume are one line), for a few
// seconds: `LidarWindowDetector::DetectInSunlitFacade` puts the indoor mode's openings
// on them.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <vector>

#include "engine/common/pose.h"
#include "engine/perception/edge_candidates.h"
#include "engine/perception/laser_scan.h"

namespace uavm {

// LidarDetectorParams::facade (pipeline.lidar.facade.*, described there in engine/parameters.cc).
struct FacadeLinesSettings {
  double min_length = 1.0;       // [m] a wall segment this long is a facade's wall
  int min_beams = 8;             // [beams] ... of at least this many returns
  int memory_scans = 130;        // [scans] a line the outdoor mode's scans outside have not seen again for this long is forgotten
  double merge_angle = 0.05;     // [rad] segments this parallel ...
  double merge_offset = 0.15;    // [m] ... and this close to a line's are that wall
  double merge_dz = 0.3;         // [m] ... seen from this close in altitude
  int max_lines = 32;            // fixed storage
  // [m] a line is a facade's only once it was seen from UAV positions this far apart
  // along it, or this far apart in distance from it: a tilted scan plane meets the
  // ground in a straight line too, which moves with the UAV (a wall does not).
  double confirm_travel = 1.0;
  // [m] a wall's returns are no farther apart than this (a segment may span beams
  // without return, and its returns then lie on several walls): it is cut there.
  double max_gap = 0.5;
  // [m/m] returns within this fraction of the range where the tilted scan plane meets
  // the ground (the UAV's altitude, roll and pitch) may be the ground: not a wall's.
  double ground_margin = 0.15;
  // [m] a wall's returns lie this close to its fitted line (RMS): a piece bent at a
  // recess or a corner within the IEPF threshold is no line to extend metres beyond it.
  double max_rms = 0.02;
  // Seeing through a line's extension: at least `through_beams` beams of one scan,
  // returning `through_depth` [m] or more behind it (perpendicular), within `reach` [m]
  // past an end of its seen extent.
  int through_beams = 3;
  double through_depth = 0.6;
  double reach = 6.0;
  // [m] A stretch of a line's seen extent this wide that one outdoor scan saw through —
  // consecutive beams all returning `through_depth` or more behind it — is no wall: the
  // extent of collinear walls merged into one line spans the mouth of a U-shaped building
  // or runs past a corner to a wall further on. Wider than any window, whose room the
  // outdoor mode sees between its jambs.
  double open_width = 3.0;
};

struct FacadeLine {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();      // [m, world] on the line, start of the seen extent
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();  // unit, along the wall
  double length = 0.0;  // [m] of the seen extent along `direction` from `point`
  // Unit normal towards the side the outdoor mode saw the wall from (the outside).
  Eigen::Vector2d outward = Eigen::Vector2d::UnitY();
  double z = 0.0;        // [m] altitude of the scan plane that saw it
  double fit_length = 0.0;  // [m] of the longest single segment the line was fitted to
  int age = 0;           // [scans] since last seen
  // The UAV positions it was seen from, along the line (from `point`) and off it.
  double seen_from_min = 0.0, seen_from_max = 0.0;
  double distance_min = 0.0, distance_max = 0.0;
  // Seen from far enough apart to be a wall (FacadeLinesSettings::confirm_travel).
  bool confirmed = false;
  // [m, along from `point`] how far beyond its seen extent the wall can run on: the
  // nearest place past each end where the outdoor mode saw through the line (its beams
  // returned from well behind it: past a building's corner, the side wall). Infinite
  // extents (+-inf) where it never did — behind a smoke plume it sees nothing.
  double open_before = -std::numeric_limits<double>::infinity();
  double open_after = std::numeric_limits<double>::infinity();
  // [m, along from `point`] stretches within the seen extent the outdoor mode saw through
  // (FacadeLinesSettings::open_width): no wall there, so no window. The widest kept.
  static constexpr int kMaxOpenSpans = 4;
  std::array<Eigen::Vector2d, kMaxOpenSpans> open_spans{};  // (from, to) along the line
  int open_span_count = 0;
  // Whether [a, b] along the line overlaps a stretch seen through.
  bool SeenThrough(double a, double b) const {
    for (int k = 0; k < open_span_count; ++k)
      if (b > open_spans[k].x() && a < open_spans[k].y()) return true;
    return false;
  }
  void AddOpenSpan(double a, double b);
};

class FacadeLines {
 public:
  explicit FacadeLines(const FacadeLinesSettings& params = {});

  // A scan of the outdoor mode outside has passed (ages the lines, forgets old ones).
  // Only those count: while the indoor mode looks, or close to the facade in a plume,
  // nothing refreshes the lines, and the walls stay where they were.
  void NextScan();
  // A scan of the outdoor mode, taken outside at `pose`, with its final IEPF segments.
  void AddScan(const PreparedScan& scan, const std::vector<ScanSegment>& leaves, const Pose& pose);
  // Forgets everything (inside the building the facade is behind the UAV).
  void Clear() { lines_.clear(); }

  const std::vector<FacadeLine>& lines() const { return lines_; }
  const FacadeLinesSettings& params() const { return params_; }

 private:
  void Add(const FacadeLine& seen, const Eigen::Vector2d& uav);
  // Where this scan saw through the lines' extensions (FacadeLine::open_before/after).
  void SeeThrough(const PreparedScan& scan, const Pose& pose);
  std::vector<double> past_;  // scratch
  // Fits a line to the returns `beams` (UAV frame) and adds it when long enough.
  void AddPiece(const PreparedScan& scan, const std::vector<int>& beams, const Pose& pose);
  std::vector<int> piece_;  // scratch: the beams of one contiguous wall

  FacadeLinesSettings params_;
  std::vector<FacadeLine> lines_;
};

}  // namespace uavm
