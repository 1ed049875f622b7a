// labelled_scans.h — A generator of labelled 2D LiDAR scans of facades, for measuring the
// window detector (issue 11): recall by category, precision, detections on covers.
//
// Independent of the simulator and of drivers/synthetic: its own 2D geometry (a facade of
// a given thickness with reveals, piers, neighbour windows, the room behind, side walls,
// fins, pillars), its own ray caster and its own sensor model:
//   - 1067 beams over 360 deg (the RPLIDAR A3's 0.3375 deg), range_min 0.15 m, 25 m max;
//   - range noise sigma = 5 mm + 0.3 % of the range, 1 % of beams dropped, beams at
//     grazing incidence (> 80 deg) dropped half the time, mixed pixels at depth jumps;
//   - stability mode: black surfaces return nothing; sensitivity mode: black seen to
//     10 m, and outside in the sun every sunlit surface returns nothing (the mode's
//     blindness); the interior is never sunlit.
// Every scan carries its truth: each opening's centre, width and state, and whether both
// of its edges are visible from the sensor (rays to points just inside the jambs).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/common/pose.h"
#include "engine/perception/laser_scan.h"

namespace uavm::testing {

// What makes a scan hard; a scan belongs to exactly one.
enum class ScanCategory : std::uint8_t {
  kClean,        // one target window, piers >= 1 m, range 3-10 m, incidence 0-45 deg
  kCorner,       // the target window's pier to the building's corner is 0.3-0.8 m
  kBesideWall,   // a perpendicular fin wall or a pillar 0.3-1.0 m beside the window
  kGrazing,      // incidence 60-70 deg
  kFar,          // range 10-15 m
  kCovered,      // the target window closed by a black cover in its reveal
  kClosed,       // the target window closed by a (visible) shutter recessed 0.15 m
};
constexpr int kScanCategories = 7;
const char* ToString(ScanCategory c);

enum class ScanMode : std::uint8_t { kStability, kSensitivity };
const char* ToString(ScanMode m);

enum class OpeningState : std::uint8_t { kOpen, kCovered, kClosed };

struct TruthOpening {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // [m, world] on the facade's outer face
  double width = 0.0;                                // [m] jamb to jamb
  OpeningState state = OpeningState::kOpen;
  bool edges_visible = false;  // both jambs seen from the sensor (nothing in between)
  bool target = false;         // the window the category is about
  // Of the beams crossing the opening (between the jambs, on the face seen), the share
  // that return from behind it (noise-free, with the mode's blindness): what the scan
  // shows of the room (or, from inside, of anything out there). A mode blind to black
  // can tell an open window from a black cover only by these returns.
  double seen_behind = 0.0;
  double range = 0.0;      // [m] sensor to the opening's centre on the face seen
  double incidence = 0.0;  // [rad] between that line and the facade's normal
};

struct LabelledScan {
  std::uint64_t seed = 0;
  bool valid = true;       // false when no sensor position fit the draw (left out of the counts)
  ScanCategory category = ScanCategory::kClean;
  ScanMode mode = ScanMode::kStability;
  bool inside = false;     // the sensor is in the room behind the facade
  bool sunlit = false;     // outside surfaces in the sun (sensitivity mode blind to them)
  Pose uav;                // sensor pose (z = the window's altitude)
  double window_width = 0.0;   // [m] the facade's windows' width (the a-priori width)
  double range = 0.0;          // [m] sensor to the target window's centre
  double incidence = 0.0;      // [rad] between that line and the facade's normal
  LaserScan scan;
  std::vector<TruthOpening> openings;
};

// The scan of one seed: the category and mode are given, everything else drawn from the
// seed (deterministic: the same seed gives the same scan on every machine).
LabelledScan GenerateLabelledScan(std::uint64_t seed, ScanCategory category, ScanMode mode,
                                  bool inside);

}  // namespace uavm::testing
