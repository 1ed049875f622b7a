// carmen_log.h — Reader for CARMEN FLASER laser logs (the real scans in shared/data).
//
// Test support only: the engine never reads files. Each FLASER line holds n ranges over
// 180 deg (first at -90 deg) and the corrected laser pose. Readings at the file's
// maximum range mean "no return" and become +inf.
#pragma once

#include <string>
#include <vector>

#include "engine/common/pose.h"
#include "engine/perception/laser_scan.h"

namespace uavm::testing {

struct CarmenScan {
  LaserScan scan;
  Pose pose;  // x, y, yaw of the laser in the world; z = 0
  double timestamp = 0.0;
};

// Reads a .log or .log.gz file. Returns false with a message naming file and line on
// a malformed FLASER line or an unreadable file.
bool ReadCarmenLog(const std::string& path, std::vector<CarmenScan>* out, std::string* error);

// The folder with the real scans (../shared/data/real-scans beside the checkout, or
// $UAVM_REAL_SCANS); empty when absent.
std::string RealScansDir();

}  // namespace uavm::testing
