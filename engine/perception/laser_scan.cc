// laser_scan.cc — Validation of laser scans and the RPLIDAR array convention.
#include "engine/perception/laser_scan.h"

#include <cmath>

#include "engine/common/angles.h"

namespace uavm {

void ApplyRplidarArrayConvention(LaserScan& scan) { scan.angle_min = WrapAngle(scan.angle_min + kPi); }

const char* ToString(ScanRejection r) {
  switch (r) {
    case ScanRejection::kNone: return "none";
    case ScanRejection::kEmpty: return "empty scan";
    case ScanRejection::kTooManyBeams: return "too many beams";
    case ScanRejection::kBadAngleIncrement: return "angle_increment must be finite and > 0";
    case ScanRejection::kBadAngleMin: return "angle_min must be finite";
    case ScanRejection::kMoreThanFullCircle: return "beams * angle_increment exceed a full circle";
    case ScanRejection::kBadRangeLimits: return "range_min must be >= 0 and range_max > range_min";
  }
  return "unknown";
}

int PreparedScan::BeamsBetween(int a, int b) const {
  const int n = size();
  int d = b - a;
  if (d < 0) d += n;  // only meaningful on circular scans
  return d > 0 ? d - 1 : 0;
}

ScanRejection PrepareScan(const LaserScan& scan, const ScanLimits& limits, PreparedScan* out,
                          BeamDefects* defects) {
  out->ranges.clear();
  out->points.clear();
  const int n = static_cast<int>(scan.ranges.size());
  if (n == 0) return ScanRejection::kEmpty;
  if (n > limits.max_beams) return ScanRejection::kTooManyBeams;
  if (!std::isfinite(scan.angle_increment) || scan.angle_increment <= 0.0)
    return ScanRejection::kBadAngleIncrement;
  if (!std::isfinite(scan.angle_min)) return ScanRejection::kBadAngleMin;
  if (!(scan.range_min >= 0.0) || std::isnan(scan.range_max) || !(scan.range_max > scan.range_min))
    return ScanRejection::kBadRangeLimits;
  const double span = scan.angle_increment * n;
  if (span > kTwoPi + 1.5 * scan.angle_increment) return ScanRejection::kMoreThanFullCircle;

  out->angle_min = scan.angle_min;
  out->angle_increment = scan.angle_increment;
  out->circular = span >= kTwoPi - 1.5 * scan.angle_increment;
  out->ranges.resize(n);
  out->points.resize(n);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  BeamDefects local;
  BeamDefects& d = defects ? *defects : local;
  // Bearings by recurrence of a rotation: one sin/cos per scan instead of per beam.
  const double c_inc = std::cos(scan.angle_increment), s_inc = std::sin(scan.angle_increment);
  double c = std::cos(scan.angle_min), s = std::sin(scan.angle_min);
  for (int i = 0; i < n; ++i) {
    double r = scan.ranges[i];
    if (std::isnan(r)) {
      ++d.nan;
      r = kInf;
    } else if (r < 0.0) {
      ++d.negative;
      r = kInf;
    } else if (r < scan.range_min || r == 0.0) {
      ++d.below_range_min;
      r = kInf;
    } else if (r > scan.range_max && r != kInf) {
      ++d.above_range_max;
      r = kInf;
    }
    out->ranges[i] = r;
    if (r < kInf) {
      out->points[i] = Eigen::Vector2d(r * c, r * s);
    } else {
      out->points[i] = Eigen::Vector2d(nan, nan);
    }
    const double c_next = c * c_inc - s * s_inc;
    s = s * c_inc + c * s_inc;
    c = c_next;
    if ((i & 63) == 63) {  // re-anchor so rounding does not accumulate over long scans
      const double a = scan.angle_min + scan.angle_increment * (i + 1);
      c = std::cos(a);
      s = std::sin(a);
    }
  }
  return ScanRejection::kNone;
}

}  // namespace uavm
