// wall_following_test.cc — Wall approach and following in synthetic rooms (thesis 4.2).
#include "engine/planning/wall_following.h"

#include <gtest/gtest.h>

#include <limits>

#include "drivers/synthetic/planar_scene.h"
#include "engine/planning/trajectory.h"

namespace uavm {
namespace {

using synthetic::AddWall;
using synthetic::PlanarSegment;

double Clearance(const std::vector<PlanarSegment>& scene, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : scene) {
    const Eigen::Vector2d e = s.b - s.a;
    const double k = std::clamp((p - s.a).dot(e) / e.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (s.a + k * e - p).norm());
  }
  return best;
}

std::vector<PlanarSegment> SquareRoom(double half, std::vector<synthetic::Opening> east_openings = {}) {
  std::vector<PlanarSegment> s;
  AddWall(&s, {-half, -half}, {half, -half});
  AddWall(&s, {half, -half}, {half, half}, east_openings);
  AddWall(&s, {half, half}, {-half, half});
  AddWall(&s, {-half, half}, {-half, -half});
  return s;
}

// A point-mass UAV that follows the first point of a reference at its speed and turns
// towards the point's heading at a limited rate; the planner runs on every 13 Hz scan.
struct Flight {
  Pose uav;
  double min_clearance = std::numeric_limits<double>::infinity();
  void Follow(const TrajectoryReference& ref, double dt) {
    if (ref.empty()) return;
    const TrajectoryPoint& p = ref.points[0];
    const Eigen::Vector3d target(p.x, p.y, p.z);
    uav.position += (target - uav.position) * std::min(1.0, dt / ref.dt);
    const double dyaw = AngleDifference(p.heading, uav.yaw);
    uav.yaw = WrapAngle(uav.yaw + std::clamp(dyaw, -1.0 * dt, 1.0 * dt));
  }
};

TEST(WallApproach, GoalAtDesiredDistanceFromTheClosestWall) {
  const auto room = SquareRoom(4.0);
  Pose uav;
  uav.position = {1.0, 2.0, 1.5};  // closest wall: y = 4, 2 m away
  uav.yaw = 0.3;
  WallFollowParams p;
  WallApproach approach(p);
  PreparedScan scan;
  ASSERT_EQ(PrepareScan(synthetic::CastPlanarScan(room, uav, synthetic::PlanarScannerModel::Sensitivity()), {}, &scan, nullptr),
            ScanRejection::kNone);
  const auto g = approach.Update(scan, uav);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->position.y(), 4.0 - p.d_des, 0.01);  // eq. 4.17-4.19
  EXPECT_NEAR(g->position.x(), 1.0, 0.02);
  EXPECT_DOUBLE_EQ(g->position.z(), 1.5);
  // eq. 4.20: wall at bearing +90 deg in the world, CCW motion along it is -x (wall on
  // the right), and phi_des = 90 deg turns the UAV to face away from the wall (-y).
  EXPECT_NEAR(AngleDifference(g->heading, -0.5 * kPi), 0.0, 0.01);
  EXPECT_FALSE(approach.Reached(uav));
  Pose there = uav;
  there.position = g->position;
  there.yaw = g->heading;
  EXPECT_TRUE(approach.Reached(there));
}

TEST(WallApproach, HysteresisKeepsTheGoalBetweenEquallyCloseWalls) {
  const auto room = SquareRoom(4.0);
  WallFollowParams p;
  WallApproach approach(p);
  Pose uav;
  uav.position = {2.0, 2.0, 1.5};  // equally close to two walls
  PreparedScan scan;
  for (double dx : {0.01, -0.02, 0.03, -0.04}) {
    uav.position = {2.0 + dx, 2.0 - dx, 1.5};
    PrepareScan(synthetic::CastPlanarScan(room, uav, synthetic::PlanarScannerModel::Sensitivity()), {}, &scan, nullptr);
    approach.Update(scan, uav);
  }
  // The first goal stays: the others flip between the walls.
  ASSERT_TRUE(approach.goal().has_value());
  EXPECT_NEAR(approach.goal()->position.x(), 2.5, 0.1);
}

// Approach, then follow the walls of the room once round; never closer to a wall than
// d_des - 0.3 m once following, never out through the window in the east wall, and done
// back at the start.
void FlyRound(const std::vector<PlanarSegment>& room, double half, bool counter_clockwise, double min_allowed) {
  WallFollowParams p;
  p.counter_clockwise = counter_clockwise;
  WallApproach approach(p);
  WallFollower follower(p);
  RoundCompletion done(p.done_radius);
  Flight f;
  f.uav.position = {0.5, -0.7, 1.5};
  PreparedScan scan;
  TrajectoryReference ref;
  LineTrajectoryParams lp;
  lp.v_des = p.v_des;
  bool following = false, complete = false;
  const double dt = 0.02;
  int ticks = 0;
  for (; ticks < 50 * 200 && !complete; ++ticks) {
    if (ticks % 4 == 0) {  // ~13 Hz scans
      ASSERT_EQ(PrepareScan(synthetic::CastPlanarScan(room, f.uav, synthetic::PlanarScannerModel::Sensitivity()), {},
                            &scan, nullptr),
                ScanRejection::kNone);
      if (!following) {
        const auto g = approach.Update(scan, f.uav);
        ASSERT_TRUE(g.has_value());
        SampleLineTrajectory(f.uav.position, g->position, HeadingRule::Fixed(g->heading), lp, &ref);
        if (approach.Reached(f.uav)) {
          following = true;
          done.Start(f.uav);
        }
      } else {
        const auto step = follower.Update(scan, f.uav);
        ASSERT_TRUE(step.has_value()) << "lost the wall at tick " << ticks;
        SampleLineTrajectory(f.uav.position, step->goal.position, HeadingRule::Fixed(step->goal.heading), lp, &ref);
      }
    }
    f.Follow(ref, dt);
    if (following) {
      complete = done.Update(f.uav);
      f.min_clearance = std::min(f.min_clearance, Clearance(room, f.uav.position.head<2>()));
      ASSERT_LT(std::abs(f.uav.position.x()), half) << "left the room at tick " << ticks;
      ASSERT_LT(std::abs(f.uav.position.y()), half) << "left the room at tick " << ticks;
    }
  }
  EXPECT_TRUE(complete) << "turned " << done.turned() << " rad in " << ticks * dt << " s";
  EXPECT_GT(f.min_clearance, min_allowed);
}

TEST(WallFollower, GoesRoundASquareRoomCounterClockwise) { FlyRound(SquareRoom(4.0), 4.0, true, 1.2); }

TEST(WallFollower, GoesRoundClockwise) { FlyRound(SquareRoom(4.0), 4.0, false, 1.2); }

TEST(WallFollower, StepsOverAWindowInTheWall) {
  FlyRound(SquareRoom(4.0, {{3.0, 5.0}}), 4.0, true, 1.2);  // a 2 m opening in the east wall
}

TEST(WallFollower, KeepsClearOfAnObstacleByTheWall) {
  auto room = SquareRoom(5.0);
  AddWall(&room, {5.0, -1.0}, {4.4, -1.0});  // a 0.6 x 1.2 m cupboard against the east wall
  AddWall(&room, {4.4, -1.0}, {4.4, 0.2});
  AddWall(&room, {4.4, 0.2}, {5.0, 0.2});
  FlyRound(room, 5.0, true, 0.9);
}

TEST(RoundCompletion, NeedsAFullTurnAndTheStart) {
  RoundCompletion r(1.0);
  Pose p;
  r.Start(p);
  EXPECT_FALSE(r.Update(p));  // at the start, but not turned
  for (int i = 1; i <= 72; ++i) {
    p.yaw = WrapAngle(i * DegToRad(5.0));
    p.position = {0.1, 0.0, 0.0};
    const bool done = r.Update(p);
    if (i < 70) {
      EXPECT_FALSE(done) << i;
    }
  }
  EXPECT_NEAR(r.turned(), kTwoPi, 1e-9);
  EXPECT_TRUE(r.Update(p));
  p.position = {3.0, 0.0, 0.0};
  EXPECT_FALSE(r.Update(p));
}

}  // namespace
}  // namespace uavm
