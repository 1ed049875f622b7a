// frontier_exploration_test.cc — The occupancy grid and the frontier explorer on
// synthetic floor plans: an L-shaped room (with an opening onto the outside), a hall with
// a column, two rooms joined by a doorway. A point UAV with a 360-beam scanner flies the
// explorer's waypoints until it says explored; every free cell of the plan must then be
// mapped free, and the flight must have kept the clearance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "engine/planning/frontier_exploration.h"
#include "engine/planning/occupancy_grid.h"
#include "engine/parameters.h"

namespace uavm {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Rect {
  double x0, y0, x1, y1;
};

// A floor plan: axis-aligned solid rectangles; `inside` bounds the area that should be
// explored (the rooms).
struct Plan2D {
  std::vector<Rect> solids;
  Rect inside;
  Eigen::Vector2d start;
};

bool InSolid(const Plan2D& w, const Eigen::Vector2d& p) {
  for (const Rect& r : w.solids)
    if (p.x() >= r.x0 && p.x() <= r.x1 && p.y() >= r.y0 && p.y() <= r.y1) return true;
  return false;
}

double DistanceToSolids(const Plan2D& w, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Rect& r : w.solids) {
    const double dx = std::max({r.x0 - p.x(), 0.0, p.x() - r.x1});
    const double dy = std::max({r.y0 - p.y(), 0.0, p.y() - r.y1});
    best = std::min(best, std::hypot(dx, dy));
  }
  return best;
}

// Slab intersection of a ray with each rectangle: the nearest entry within max_range.
double Cast(const Plan2D& w, const Eigen::Vector2d& o, const Eigen::Vector2d& d, double max_range) {
  double best = std::numeric_limits<double>::infinity();
  for (const Rect& r : w.solids) {
    double t0 = 0, t1 = max_range;
    const double lo[2] = {r.x0, r.y0}, hi[2] = {r.x1, r.y1};
    bool miss = false;
    for (int a = 0; a < 2 && !miss; ++a) {
      if (std::abs(d[a]) < 1e-12) {
        miss = o[a] < lo[a] || o[a] > hi[a];
        continue;
      }
      double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      miss = t0 > t1;
    }
    if (!miss) best = std::min(best, t0);
  }
  return best;
}

PreparedScan ScanAt(const Plan2D& w, const Eigen::Vector2d& p, int beams = 360) {
  PreparedScan s;
  s.angle_min = -kPi;
  s.angle_increment = 2 * kPi / beams;
  s.circular = true;
  for (int i = 0; i < beams; ++i) {
    const double a = s.Bearing(i);
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    const double r = Cast(w, p, d, 20.0);
    s.ranges.push_back(r);
    s.points.push_back(std::isfinite(r) ? Eigen::Vector2d(r * d) : Eigen::Vector2d::Constant(std::nan("")));
  }
  return s;
}

// Walls 0.2 m thick along axis-aligned segments.
Rect WallX(double x0, double x1, double y) { return {x0 - 0.1, y - 0.1, x1 + 0.1, y + 0.1}; }
Rect WallY(double x, double y0, double y1) { return {x - 0.1, y0 - 0.1, x + 0.1, y1 + 0.1}; }

// An L: 10 x 4 m along x and 4 x 10 m along y, with a 1.6 m opening onto the outside in
// its east wall (nothing out there: no returns).
Plan2D LRoom() {
  Plan2D w;
  w.solids = {WallX(0, 10, 0),   WallY(10, 0, 1.2), WallY(10, 2.8, 4), WallX(4, 10, 4),
              WallY(4, 4, 10),   WallX(0, 4, 10),   WallY(0, 0, 10)};
  w.inside = {0, 0, 10, 10};
  w.start = {2.0, 2.0};
  return w;
}

Plan2D HallWithColumn() {
  Plan2D w;
  w.solids = {WallX(0, 12, 0), WallX(0, 12, 8), WallY(0, 0, 8), WallY(12, 0, 8), {5.75, 3.75, 6.25, 4.25}};
  w.inside = {0, 0, 12, 8};
  w.start = {2.0, 2.0};
  return w;
}

// Two 6 x 6 m rooms, the wall between them at x = 6 with a 1.8 m doorway.
Plan2D TwoRooms() {
  Plan2D w;
  w.solids = {WallX(0, 12, 0), WallX(0, 12, 6), WallY(0, 0, 6), WallY(12, 0, 6), WallY(6, 0, 2.0), WallY(6, 4.0, 6)};
  w.inside = {0, 0, 12, 6};
  w.start = {2.0, 3.0};
  return w;
}

struct Flight {
  ExplorationStatus status = ExplorationStatus::kGoal;
  double min_distance = std::numeric_limits<double>::infinity();  // to the solids, over the flight
  double max_x = -std::numeric_limits<double>::infinity();
  int plans = 0;
};

// Scans, plans and moves 0.25 m along the plan per step until the explorer stops.
Flight Fly(const Plan2D& w, FrontierExplorer* ex, int max_steps = 4000) {
  Flight f;
  Eigen::Vector2d p = w.start;
  ex->Reset(p);
  Pose pose;
  for (int step = 0; step < max_steps; ++step) {
    pose.position = {p.x(), p.y(), 1.5};
    ex->Update(ScanAt(w, p), pose);
    const ExplorationPlan plan = ex->Plan(p);
    ++f.plans;
    if (plan.status != ExplorationStatus::kGoal) {
      f.status = plan.status;
      return f;
    }
    const Eigen::Vector2d to = plan.waypoints.front();
    const Eigen::Vector2d d = to - p;
    p = d.norm() <= 0.25 ? to : Eigen::Vector2d(p + 0.25 * d.normalized());
    f.min_distance = std::min(f.min_distance, DistanceToSolids(w, p));
    f.max_x = std::max(f.max_x, p.x());
  }
  return f;
}

// Share of the plan's free cells (inside, at least 0.15 m from a solid: the cell next to
// a wall holds its return) that the grid has as free, within `area`.
double MappedShare(const Plan2D& w, const OccupancyGrid& g, const Rect& area) {
  int free = 0, mapped = 0;
  for (double y = area.y0 + 0.05; y < area.y1; y += 0.1)
    for (double x = area.x0 + 0.05; x < area.x1; x += 0.1) {
      const Eigen::Vector2d p(x, y);
      if (InSolid(w, p) || DistanceToSolids(w, p) < 0.15) continue;
      if (x > 4.1 && y > 4.1 && area.x1 == 10 && area.y1 == 10) continue;  // the L's notch
      ++free;
      mapped += g.State(g.CellOf(p)) == CellState::kFree;
    }
  return free ? static_cast<double>(mapped) / free : 0.0;
}

TEST(OccupancyGrid, BeamClearsItsPathAndMarksItsReturn) {
  OccupancyGrid g;
  g.Reset({0, 0});
  PreparedScan s;
  s.angle_min = 0;
  s.angle_increment = kPi / 2;
  s.ranges = {3.0, std::numeric_limits<double>::infinity()};
  s.points = {{3.0, 0.0}, Eigen::Vector2d::Constant(std::nan(""))};
  Pose pose;
  for (int k = 0; k < 3; ++k) g.Integrate(s, pose);
  EXPECT_EQ(g.State(g.CellOf({1.5, 0.05})), CellState::kFree);
  EXPECT_EQ(g.State(g.CellOf({3.02, 0.05})), CellState::kOccupied);
  EXPECT_EQ(g.State(g.CellOf({4.0, 0.05})), CellState::kUnknown);  // behind the return
  EXPECT_EQ(g.State(g.CellOf({0.05, 2.0})), CellState::kUnknown);  // no return: nothing marked
  EXPECT_NEAR(g.OccupiedArea(), 0.01, 1e-9);
}

TEST(OccupancyGrid, FarReturnsClearOnlyMaxRange) {
  OccupancyGridParams p;
  p.max_range = 5.0;
  OccupancyGrid g(p);
  g.Reset({0, 0});
  PreparedScan s;
  s.angle_min = 0;
  s.angle_increment = 1;
  s.ranges = {9.0};
  s.points = {{9.0, 0.0}};
  Pose pose;
  for (int k = 0; k < 3; ++k) g.Integrate(s, pose);
  EXPECT_EQ(g.State(g.CellOf({4.8, 0.05})), CellState::kFree);
  EXPECT_EQ(g.State(g.CellOf({6.0, 0.05})), CellState::kUnknown);
  EXPECT_EQ(g.State(g.CellOf({9.02, 0.05})), CellState::kUnknown);
}

TEST(OccupancyGrid, AVirtualWallStaysAndStopsBeams) {
  OccupancyGrid g;
  g.Reset({0, 0});
  g.MarkSegmentOccupied({2.0, -1.0}, {2.0, 1.0});  // the entry window
  PreparedScan s;
  s.angle_min = 0;
  s.angle_increment = 1;
  s.ranges = {5.0};
  s.points = {{5.0, 0.0}};
  Pose pose;
  for (int k = 0; k < 20; ++k) g.Integrate(s, pose);
  EXPECT_EQ(g.State(g.CellOf({2.02, 0.05})), CellState::kOccupied) << "cleared by the beams through it";
  EXPECT_EQ(g.State(g.CellOf({1.0, 0.05})), CellState::kFree);
  EXPECT_EQ(g.State(g.CellOf({3.5, 0.05})), CellState::kUnknown) << "mapped past the virtual wall";
  EXPECT_EQ(g.State(g.CellOf({5.02, 0.05})), CellState::kUnknown);
}

TEST(OccupancyGrid, ATiltedBeamIsTrustedOnlyNearTheUavsHeight) {
  OccupancyGrid g;  // max_drop 0.4 m
  g.Reset({0, 0});
  PreparedScan s;
  s.angle_min = 0;
  s.angle_increment = 1;
  s.ranges = {6.0};  // pitched down 0.1 rad: the floor, 0.6 m below at 6 m
  s.points = {{6.0, 0.0}};
  Pose pose;
  pose.pitch = 0.1;
  for (int k = 0; k < 3; ++k) g.Integrate(s, pose);
  EXPECT_EQ(g.State(g.CellOf({3.0, 0.05})), CellState::kFree);
  EXPECT_EQ(g.State(g.CellOf({5.0, 0.05})), CellState::kUnknown);
  EXPECT_EQ(g.State(g.CellOf({6.02, 0.05})), CellState::kUnknown) << "a floor return taken for a wall";
  // The same beam level is a wall.
  pose.pitch = 0.0;
  for (int k = 0; k < 3; ++k) g.Integrate(s, pose);
  EXPECT_EQ(g.State(g.CellOf({6.02, 0.05})), CellState::kOccupied);
}

TEST(OccupancyGrid, ABeamThroughAnOpeningClearsOnlyTheRoomSide) {
  OccupancyGrid g;
  g.Reset({0, 0});
  PreparedScan s;  // three beams ahead: wall returns either side of a beam with no return
  s.angle_min = -0.2;
  s.angle_increment = 0.2;
  s.ranges = {3.0 / std::cos(0.2), std::numeric_limits<double>::infinity(), 3.0 / std::cos(0.2)};
  s.points = {{3.0, -3.0 * std::tan(0.2)}, Eigen::Vector2d::Constant(std::nan("")), {3.0, 3.0 * std::tan(0.2)}};
  Pose pose;
  for (int k = 0; k < 3; ++k) g.Integrate(s, pose);
  EXPECT_EQ(g.State(g.CellOf({2.5, 0.05})), CellState::kFree);
  EXPECT_EQ(g.State(g.CellOf({3.5, 0.05})), CellState::kUnknown) << "the outside was mapped";
}

TEST(OccupancyGrid, ScansOutsideTheSquareAreClipped) {
  OccupancyGridParams p;
  p.size = 4.0;
  OccupancyGrid g(p);
  g.Reset({0, 0});
  PreparedScan s;
  s.angle_min = 0;
  s.angle_increment = 1;
  s.ranges = {6.0};
  s.points = {{6.0, 0.0}};
  Pose pose;
  g.Integrate(s, pose);
  EXPECT_EQ(g.width(), 40);
  EXPECT_EQ(g.State(g.CellOf({1.5, 0.05})), CellState::kFree);
  EXPECT_EQ(g.State(Cell{100, 20}), CellState::kUnknown);
}

void ExpectExplored(const Plan2D& w, const Flight& f, const FrontierExplorer& ex) {
  EXPECT_EQ(f.status, ExplorationStatus::kExplored) << ToString(f.status) << " after " << f.plans << " plans";
  // Distances are kept from the cells holding the returns, on the walls' faces: up to a
  // cell and a half off.
  EXPECT_GE(f.min_distance, ex.params().clearance - 0.15) << "the flight came nearer to a wall than the clearance";
  EXPECT_GE(MappedShare(w, ex.grid(), w.inside), 0.97);
  EXPECT_NEAR(ex.ExploredFraction(), 1.0, 1e-9);
}

TEST(FrontierExplorer, ExploresAnLShapedRoomAndGivesUpTheOpeningOntoTheOutside) {
  const Plan2D w = LRoom();
  FrontierExplorer ex;
  const Flight f = Fly(w, &ex);
  ExpectExplored(w, f, ex);
  // Both wings, far ends included (a wall follower looped at the convex corner).
  EXPECT_GE(MappedShare(w, ex.grid(), {7, 0, 10, 4}), 0.97);
  EXPECT_FALSE(ex.given_up().empty()) << "the opening onto the outside stays a frontier: given up once visited";
  // Nothing outside was mapped free: no beam came back from there.
  EXPECT_NE(ex.grid().State(ex.grid().CellOf({11.0, 2.0})), CellState::kFree);
}

TEST(FrontierExplorer, ExploresAHallAroundAColumn) {
  const Plan2D w = HallWithColumn();
  FrontierExplorer ex;
  const Flight f = Fly(w, &ex);
  ExpectExplored(w, f, ex);
  // The column's far side is seen (it shadows the start's view).
  EXPECT_GE(MappedShare(w, ex.grid(), {6.3, 3.0, 9.0, 5.0}), 0.97);
}

TEST(FrontierExplorer, GoesThroughADoorwayIntoTheSecondRoom) {
  const Plan2D w = TwoRooms();
  FrontierExplorer ex;
  const Flight f = Fly(w, &ex);
  ExpectExplored(w, f, ex);
  EXPECT_GE(MappedShare(w, ex.grid(), {6.3, 0, 12, 6}), 0.97);
}

TEST(FrontierExplorer, PlansBackToTheEntryThroughTheDoorway) {
  const Plan2D w = TwoRooms();
  FrontierExplorer ex;
  ASSERT_EQ(Fly(w, &ex).status, ExplorationStatus::kExplored);
  Eigen::Vector2d p(9.0, 3.0);  // in the second room
  double min_distance = std::numeric_limits<double>::infinity();
  int steps = 0;
  for (; steps < 400 && (p - w.start).norm() > 0.5; ++steps) {
    const ExplorationPlan plan = ex.PlanTo(p, w.start);
    ASSERT_EQ(plan.status, ExplorationStatus::kGoal) << ToString(plan.status);
    const Eigen::Vector2d d = plan.waypoints.front() - p;
    p = d.norm() <= 0.25 ? plan.waypoints.front() : Eigen::Vector2d(p + 0.25 * d.normalized());
    min_distance = std::min(min_distance, DistanceToSolids(w, p));
  }
  EXPECT_LE((p - w.start).norm(), 0.5) << "not back after " << steps << " steps";
  EXPECT_GE(min_distance, ex.params().clearance - 0.15);
  EXPECT_EQ(ex.PlanTo(p, {20.0, 3.0}).status, ExplorationStatus::kBlocked);  // outside: no way there
}

TEST(FrontierExplorer, DefaultsAreValid) {
  EXPECT_EQ(Validate(Description<OccupancyGridParams>(), OccupancyGridParams{}, ""), "");
  EXPECT_EQ(Validate(Description<FrontierParams>(), FrontierParams{}, ""), "");
  FrontierParams p;
  p.view_radius = 3.0;
  EXPECT_EQ(Validate(Description<FrontierParams>(), p, ""), "FrontierParams: expected view_radius <= give_up_radius");
}

TEST(FrontierExplorer, ADoorwayNarrowerThanTwiceTheClearanceIsNotPassed) {
  Plan2D w = TwoRooms();
  w.solids = {WallX(0, 12, 0), WallX(0, 12, 6), WallY(0, 0, 6), WallY(12, 0, 6), WallY(6, 0, 2.6), WallY(6, 3.4, 6)};
  FrontierExplorer ex;  // 0.6 m of gap (1.2 m between wall centres less the walls): no path
  const Flight f = Fly(w, &ex);
  EXPECT_EQ(f.status, ExplorationStatus::kExplored);
  EXPECT_GE(f.min_distance, ex.params().clearance - 0.15);
  EXPECT_LT(f.max_x, 5.5) << "the UAV flew into the doorway";
}

TEST(FrontierExplorer, TheBudgetEndsTheExplorationAndSaysSo) {
  const Plan2D w = TwoRooms();
  FrontierParams p;
  p.budget_m = 3.0;
  FrontierExplorer ex({}, p);
  const Flight f = Fly(w, &ex);
  EXPECT_EQ(f.status, ExplorationStatus::kBudgetSpent);
  EXPECT_GE(ex.flown(), 3.0);
  EXPECT_LT(ex.flown(), 3.5);
}

TEST(FrontierExplorer, FromNearAWallThePathFirstClimbsAwayFromIt) {
  const Plan2D w = HallWithColumn();
  FrontierExplorer ex;
  const Eigen::Vector2d p(0.45, 4.0);  // 0.35 m from the west wall: inside the clearance
  ex.Reset(p);
  Pose pose;
  pose.position = {p.x(), p.y(), 1.5};
  ex.Update(ScanAt(w, p), pose);
  const ExplorationPlan plan = ex.Plan(p);
  ASSERT_EQ(plan.status, ExplorationStatus::kGoal) << ToString(plan.status);
  EXPECT_GT(plan.waypoints.front().x(), p.x());
}

TEST(FrontierExplorer, OutsideTheMapSaysSo) {
  FrontierExplorer ex;
  ex.Reset({0, 0});
  EXPECT_EQ(ex.Plan({100, 0}).status, ExplorationStatus::kNotInMap);
}

}  // namespace
}  // namespace uavm
