// bumper_test.cc — Trajectories cut short before LiDAR returns.
#include "engine/planning/bumper.h"

#include "engine/common/angles.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace uavm {
namespace {

// A scan from the origin (UAV frame = world frame) of a straight wall x = wall_x.
PreparedScan WallScan(double wall_x) {
  PreparedScan s;
  s.angle_min = -(kPi / 2);
  const int n = 721;
  s.angle_increment = kPi / (n - 1);
  for (int i = 0; i < n; ++i) {
    const double a = s.angle_min + i * s.angle_increment;
    const double c = std::cos(a);
    const double r = c > 1e-3 ? wall_x / c : std::numeric_limits<double>::infinity();
    s.ranges.push_back(r);
    s.points.push_back(std::isfinite(r) ? Eigen::Vector2d(r * c, r * std::sin(a)) : Eigen::Vector2d::Zero());
  }
  return s;
}

TrajectoryReference Line(Eigen::Vector3d a, Eigen::Vector3d b) {
  TrajectoryReference ref;
  LineTrajectoryParams p;
  p.v_des = 0.5;
  EXPECT_TRUE(SampleLineTrajectory(a, b, HeadingRule::Fixed(0.0), p, &ref));
  return ref;
}

BumperResult Cut(Bumper& bumper, const PreparedScan& scan, const Pose& at, const Eigen::Vector3d& uav,
                 TrajectoryReference* ref) {
  bumper.SetScan(scan, at);
  return bumper.Cut(uav, ref);
}

TEST(Bumper, CutsBeforeTheFirstPointInsideTheRadius) {
  const PreparedScan scan = WallScan(3.0);
  Pose at;  // scan taken at the origin, height 0
  Bumper bumper;
  TrajectoryReference ref = Line({0, 0, 0}, {5, 0, 0});
  const int before = ref.size;
  const BumperResult r = Cut(bumper, scan, at, {0, 0, 0}, &ref);
  ASSERT_GE(r.first_violation, 0);
  EXPECT_LT(r.kept, before);
  EXPECT_EQ(ref.size, r.kept);
  EXPECT_LT(r.clearance, bumper.params().radius);
  // Every point kept keeps the radius; the first one cut does not.
  for (int k = 0; k < ref.size; ++k) EXPECT_LE(ref.points[k].x, 3.0 - bumper.params().radius + 1e-9);
  EXPECT_GT(ref.back().x, 3.0 - bumper.params().radius - 0.1 - 1e-9);  // stops within one step of it
}

TEST(Bumper, LeavesSafeAndUncheckableTrajectoriesAlone) {
  const PreparedScan scan = WallScan(3.0);
  Pose at;
  Bumper bumper;
  // Along the wall, 1 m off it.
  TrajectoryReference along = Line({2, -2, 0}, {2, 2, 0});
  EXPECT_EQ(Cut(bumper, scan, at, {2, -2, 0}, &along).first_violation, -1);
  // Through the wall but well above the scan plane: the planar scan cannot vouch for it
  // either way (a window above the wall seen).
  TrajectoryReference above = Line({0, 0, 2}, {5, 0, 2});
  const int n = above.size;
  EXPECT_EQ(Cut(bumper, scan, at, {0, 0, 2}, &above).first_violation, -1);
  EXPECT_EQ(above.size, n);
  // Already inside the radius (pushed by wind): flying away or along is allowed ...
  TrajectoryReference away = Line({2.8, 0, 0}, {1.0, 0, 0});
  EXPECT_EQ(Cut(bumper, scan, at, {2.8, 0, 0}, &away).first_violation, -1);
  // ... closer is not, from the first point on: the UAV holds.
  TrajectoryReference closer = Line({2.8, 0, 0}, {2.95, 1.0, 0});
  const BumperResult r = Cut(bumper, scan, at, {2.8, 0, 0}, &closer);
  EXPECT_GE(r.first_violation, 0);
}

TEST(Bumper, ATiltedScanPlaneSeesTheGroundNotAnObstacle) {
  // Pitched 0.5 rad to accelerate: the returns 3 m ahead lie 1.4 m below the UAV (the
  // ground), not in its way.
  const PreparedScan scan = WallScan(3.0);
  Pose at;
  at.pitch = 0.5;
  Bumper bumper;
  TrajectoryReference ref = Line({0, 0, 0}, {5, 0, 0});
  EXPECT_EQ(Cut(bumper, scan, at, {0, 0, 0}, &ref).first_violation, -1);
  at.pitch = 0.05;  // nearly level: the same returns are a wall
  EXPECT_GE(Cut(bumper, scan, at, {0, 0, 0}, &ref).first_violation, 0);
}

TEST(Bumper, UsesThePoseTheScanWasTakenAt) {
  // The same wall seen from a UAV at (10, 5) turned by 90 degrees: the wall is at y = 8.
  const PreparedScan scan = WallScan(3.0);
  Pose at;
  at.position = {10, 5, 1.5};
  at.yaw = (kPi / 2);
  Bumper bumper;
  TrajectoryReference ref = Line({10, 5, 1.5}, {10, 10, 1.5});
  const BumperResult r = Cut(bumper, scan, at, {10, 5, 1.5}, &ref);
  ASSERT_GE(r.first_violation, 0);
  EXPECT_LE(ref.back().y, 8.0 - bumper.params().radius + 1e-9);
}

}  // namespace
}  // namespace uavm
