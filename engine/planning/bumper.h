// bumper.h — Cutting a trajectory short before it passes too close to a LiDAR return.
//
// The last line of defence between a mission's plan and the tracker, like the MRS
// bumper: the reference is checked against the latest scans, and where it would bring the
// UAV's centre within `radius` of a return it is cut before that point, so the UAV stops
// short and holds there. The scan is planar, so only points near its plane are checked
// (within `vertical_band` of the height it was taken at), each against the returns within
// the band of its own height (the plane tilts with the UAV); what lies above or below it
// the scan cannot vouch for either way.
//
// The latest scans of both LiDAR modes are checked, one memory: the stability mode
// cannot see black covers and the sensitivity mode outside is blinded by sunlit
// surfaces, so after a switch the other mode's latest scans still stand (for
// max_age_scans scans of either mode).
//
// A point is only a violation when it is also closer to the returns than the UAV is now:
// a UAV already inside the radius (squeezing through a window, or pushed by wind) may
// still fly away from or along the obstacle, just not further into it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "engine/common/pose.h"
#include "engine/perception/laser_scan.h"
#include "engine/planning/trajectory.h"

namespace uavm {

struct BumperParams {
  // [m] from the UAV's centre to a return: the simulated 0.8 m frame's half-diagonal
  // (0.57 m, the UAV may be turned any way) plus a little tracking error. Windows need
  // to be wider than twice this to be flown through with the bumper on.
  double radius = 0.6;
  double vertical_band = 0.5;  // [m] points further from the scan plane are not checked
  // The returns of this many latest scans are checked, not the last one's only: a thin
  // obstacle (a mullion, one or two beams wide) is missed by some scans, and a UAV cut
  // short by one scan must not fly on at the next that happens to miss it.
  int scans_kept = 3;  // of each LiDAR mode
  // A scan's returns are checked until this many scans (of either mode) came after it
  // (3 s at 13 Hz): the other mode's latest scans stand after a switch, not for ever.
  int max_age_scans = 40;
};

struct BumperResult {
  int kept = 0;             // points left; 0 = the UAV should hold where it is
  int first_violation = -1; // index of the first point cut, -1 when nothing was cut
  double clearance = 0.0;   // [m] planar distance from that point to the nearest return
};

class Bumper {
 public:
  explicit Bumper(const BumperParams& params = {});
  // The latest scan (UAV frame) and the pose it was taken at, `sees_black` when taken in
  // the sensitivity mode: its returns are put in the world frame once here, not for every
  // trajectory checked against them.
  void SetScan(const PreparedScan& scan, const Pose& pose, bool sees_black = false);
  // Cuts `ref` in place; `uav` is the UAV's position now. Only the returns inside the
  // trajectory's bounding box are compared with its points; allocation-free once warm.
  // Without a scan nothing is cut.
  BumperResult Cut(const Eigen::Vector3d& uav, TrajectoryReference* ref);
  const BumperParams& params() const { return params_; }

 private:
  BumperParams params_;
  // One scan's returns, world frame, z on the tilted scan plane.
  struct Slot {
    std::vector<Eigen::Vector3d> returns;
    std::uint64_t seq = 0;  // its number among all scans (0: empty)
    double z = 0.0;         // [m] the height it was taken at
  };
  bool Counts(const Slot& slot) const;  // recent enough to be checked
  // The latest scans of each mode (0 stability, 1 sensitivity): rings of scans_kept slots,
  // each reused.
  std::array<std::vector<Slot>, 2> rings_;
  std::array<int, 2> next_slot_{};
  std::uint64_t scans_ = 0;
  std::vector<Eigen::Vector3d> near_;     // those inside the box (scratch)
};

}  // namespace uavm
