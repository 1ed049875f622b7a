// laser_scan.h — A 2D laser scan, and its validation into the form the detectors use.
//
// Bearings are measured from the UAV's forward axis, counter-clockwise (thesis Fig. 3.2,
// eq. 3.1-3.2). A beam with no return is +inf. Bad beams (NaN, negative, below the
// sensor's minimum, above its maximum) are turned into "no return" and counted, so that
// a broken driver degrades detection instead of corrupting it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <vector>

namespace uavm {

struct LaserScan {
  double angle_min = 0.0;        // [rad] bearing of ranges[0] in the UAV frame
  double angle_increment = 0.0;  // [rad] between consecutive beams, > 0
  double range_min = 0.0;        // [m] readings below are not returns
  double range_max = std::numeric_limits<double>::infinity();  // [m] readings above are not returns
  std::vector<double> ranges;    // [m], +inf = no return
};

// The RPLIDAR array starts at the back of the UAV: its bearings are shifted by pi
// (thesis 3.2.1). Call this on a scan whose angle_min was given in the sensor's own
// convention to express it in the UAV frame.
void ApplyRplidarArrayConvention(LaserScan& scan);

// Why a whole scan was refused.
enum class ScanRejection : std::uint8_t {
  kNone = 0,
  kEmpty,                // no beams at all
  kTooManyBeams,         // more than ScanLimits::max_beams
  kBadAngleIncrement,    // zero, negative or non-finite
  kBadAngleMin,          // non-finite
  kMoreThanFullCircle,   // beams * increment exceeds 2*pi by more than a beam
  kBadRangeLimits,       // range_min < 0, NaN, or range_max <= range_min
};
const char* ToString(ScanRejection r);

// Beams turned into "no return", by reason; accumulated over the scans of a detector.
struct BeamDefects {
  std::uint64_t nan = 0;
  std::uint64_t negative = 0;
  std::uint64_t below_range_min = 0;
  std::uint64_t above_range_max = 0;
};

struct ScanLimits {
  int max_beams = 16384;  // a 360 deg scan at 0.025 deg; more is a corrupt message
};

// A validated scan: every range is finite and positive, or +inf. Cartesian points are
// precomputed in the UAV frame (eq. 3.1-3.2); points of beams without return are NaN.
struct PreparedScan {
  double angle_min = 0.0;
  double angle_increment = 0.0;
  bool circular = false;  // covers the full circle, so beam n-1 neighbours beam 0
  std::vector<double> ranges;
  std::vector<Eigen::Vector2d> points;

  int size() const { return static_cast<int>(ranges.size()); }
  double Bearing(int i) const { return angle_min + angle_increment * i; }
  bool HasReturn(int i) const { return ranges[i] < std::numeric_limits<double>::infinity(); }
  // Index arithmetic on the circle (or "none" = -1 past the ends of an open scan).
  int Next(int i) const { return i + 1 < size() ? i + 1 : (circular ? 0 : -1); }
  int Prev(int i) const { return i > 0 ? i - 1 : (circular ? size() - 1 : -1); }
  // Number of beams strictly between a and b going forward from a (a < b on open scans).
  int BeamsBetween(int a, int b) const;
};

// Validates `scan` into `out`, reusing out's storage (no allocation once it has seen a
// scan of this size). Returns kNone on success; on rejection `out` is left empty.
ScanRejection PrepareScan(const LaserScan& scan, const ScanLimits& limits, PreparedScan* out,
                          BeamDefects* defects);

}  // namespace uavm
