// trajectory_test.cc — Line sampling (eq. 4.1-4.8, 4.12, 4.16) and flythrough goals (4.9-4.15).
#include "engine/planning/trajectory.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "engine/common/angles.h"
#include "engine/planning/flythrough_goals.h"

namespace uavm {
namespace {

TEST(LineTrajectory, PointsAreExactlyVDtApartAndEndAtTheGoal) {
  const Eigen::Vector3d start(1.0, 2.0, 3.0), goal(4.0, -2.0, 3.5);
  LineTrajectoryParams p;
  p.v_des = 0.7;
  p.dt = 0.2;
  TrajectoryReference ref;
  ASSERT_TRUE(SampleLineTrajectory(start, goal, HeadingRule::Fixed(0.3), p, &ref));
  EXPECT_DOUBLE_EQ(ref.dt, 0.2);
  const double s = (goal - start).norm();
  EXPECT_EQ(ref.size, static_cast<int>(std::ceil(s / (0.7 * 0.2))));
  Eigen::Vector3d prev = start;
  for (int i = 0; i < ref.size; ++i) {
    const Eigen::Vector3d q(ref.points[i].x, ref.points[i].y, ref.points[i].z);
    const double step = (q - prev).norm();
    if (i + 1 < ref.size) {
      EXPECT_NEAR(step, 0.14, 1e-9) << i;
    } else {
      EXPECT_LE(step, 0.14 + 1e-9);
    }
    EXPECT_DOUBLE_EQ(ref.points[i].heading, 0.3);  // eq. 4.8
    // On the line from start to goal.
    EXPECT_LT(((q - start).cross(goal - start)).norm() / s, 1e-9);
    prev = q;
  }
  EXPECT_NEAR((prev - goal).norm(), 0.0, 1e-12);
}

TEST(LineTrajectory, FacingAPointAndConstantAltitude) {
  const Eigen::Vector2d window(5.0, 0.0);
  LineTrajectoryParams p;
  p.constant_altitude = 2.0;
  TrajectoryReference ref;
  ASSERT_TRUE(SampleLineTrajectory({0, -3, 1.0}, {3, 3, 4.0}, HeadingRule::Facing(window), p, &ref));
  for (int i = 0; i < ref.size; ++i) {
    EXPECT_DOUBLE_EQ(ref.points[i].z, 2.0);  // eq. 4.16
    EXPECT_NEAR(ref.points[i].heading, std::atan2(0.0 - ref.points[i].y, 5.0 - ref.points[i].x), 1e-12);  // eq. 4.12
  }
}

TEST(LineTrajectory, EdgeCases) {
  TrajectoryReference ref;
  LineTrajectoryParams p;
  ASSERT_TRUE(SampleLineTrajectory({1, 1, 1}, {1, 1, 1}, HeadingRule::Fixed(0.0), p, &ref));
  EXPECT_EQ(ref.size, 1);  // already there: hold the goal
  p.max_points = 10;
  ASSERT_TRUE(SampleLineTrajectory({0, 0, 0}, {100, 0, 0}, HeadingRule::Fixed(0.0), p, &ref));
  EXPECT_EQ(ref.size, 10);
  EXPECT_NEAR(ref.back().x, 1.0, 1e-9);  // cut, not stretched
  p.max_points = TrajectoryReference::kMaxPoints;
  EXPECT_FALSE(SampleLineTrajectory({0, 0, std::nan("")}, {1, 0, 0}, HeadingRule::Fixed(0.0), p, &ref));
  EXPECT_TRUE(ref.empty());
  p.v_des = 0.0;
  EXPECT_FALSE(SampleLineTrajectory({0, 0, 0}, {1, 0, 0}, HeadingRule::Fixed(0.0), p, &ref));
  p.v_des = 1.0;
  p.dt = -0.2;
  EXPECT_FALSE(SampleLineTrajectory({0, 0, 0}, {1, 0, 0}, HeadingRule::Fixed(0.0), p, &ref));
}

WindowGeometry Window() {
  WindowGeometry w;
  w.center = {10.0, 5.0, 2.5};
  w.yaw = DegToRad(30.0);
  w.width = 2.0;
  w.height = 2.0;
  return w;
}

TEST(FlythroughGoals, ApproachPointIsInFrontOnTheUavsSide) {
  const WindowGeometry w = Window();
  const Eigen::Vector3d n(std::cos(w.yaw), std::sin(w.yaw), 0.0);
  for (double side : {-1.0, 1.0}) {
    const Eigen::Vector3d uav = w.center + side * 6.0 * n + Eigen::Vector3d(0.5, -1.0, 0.3);
    const int s = WindowSide(w, uav);
    EXPECT_EQ(s, side < 0 ? 1 : -1);  // eq. 4.10-4.11
    const Goal g = ApproachGoal(w, uav, 2.0);
    EXPECT_NEAR((g.position - w.center).norm(), 2.0, 1e-9);
    EXPECT_NEAR((g.position - w.center).dot(n), side * 2.0, 1e-9);  // on the UAV's side
    const Eigen::Vector2d to_c = w.center.head<2>() - g.position.head<2>();
    EXPECT_NEAR(g.heading, std::atan2(to_c.y(), to_c.x()), 1e-12);
    const Goal t = ThroughGoal(w, s, 3.0, 2.4);
    EXPECT_NEAR((t.position - w.center).head<2>().dot(n.head<2>()), -side * 3.0, 1e-9);  // behind
    EXPECT_DOUBLE_EQ(t.position.z(), 2.4);
    EXPECT_NEAR(std::abs(AngleDifference(t.heading, g.heading)), 0.0, 1e-9);  // facing through
  }
}

TEST(FlythroughGoals, ReferencesUseTheirSpeeds) {
  const WindowGeometry w = Window();
  const Eigen::Vector3d uav = w.center - 8.0 * Eigen::Vector3d(std::cos(w.yaw), std::sin(w.yaw), 0.0) +
                              Eigen::Vector3d(0, 0, 0.4);
  FlythroughParams p;
  TrajectoryReference ref;
  ASSERT_TRUE(ApproachTrajectory(w, uav, p, &ref));
  EXPECT_NEAR(std::hypot(ref.points[0].x - uav.x(), ref.points[0].y - uav.y(), ref.points[0].z - uav.z()),
              p.v_appr * p.dt, 1e-9);
  ASSERT_TRUE(HoverTrajectory(w, uav, p, &ref));
  EXPECT_NEAR(std::hypot(ref.points[0].x - uav.x(), ref.points[0].y - uav.y(), ref.points[0].z - uav.z()),
              p.v_hover * p.dt, 1e-9);
  ASSERT_TRUE(ThroughTrajectory(w, uav, WindowSide(w, uav), uav.z(), p, &ref));
  for (int i = 0; i < ref.size; ++i) EXPECT_DOUBLE_EQ(ref.points[i].z, uav.z());
  const Goal g = ThroughGoal(w, WindowSide(w, uav), p.d_beh, uav.z());
  EXPECT_NEAR(ref.back().x, g.position.x(), 1e-9);
  EXPECT_NEAR(ref.back().heading, g.heading, 1e-12);
}

}  // namespace
}  // namespace uavm
