// explored_area_test.cc — The rooms, reachable and explored area of ExploredArea on a small
// hand-made world, and the figure of the shipped MBZIRC world's whole mission.
//
// The world: two 6 x 5 m rooms side by side (x 0-6 and 6.2-12.2, y 0-5, 3 m high) under
// one ceiling, the wall between them with a doorway (y 3-4.6, 1.6 m, with a lintel from
// 2.2 m or without one), a 0.4 m column in the west room at (3, 2.5). Scans are cast in
// the scene as the LiDAR would see them (720 level beams, returns to 25 m).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "drivers/sim/scene.h"
#include "programs/explored_area.h"
#include "programs/sim_mission.h"

namespace uavm::programs {
namespace {

sim::Box Solid(double x0, double y0, double x1, double y1, double z0, double z1) {
  sim::Box b;
  b.center = Eigen::Vector3d(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * (z0 + z1));
  b.size = Eigen::Vector3d(x1 - x0, y1 - y0, z1 - z0);
  return b;
}

struct TwoRooms {
  double door_width = 1.6;
  bool lintel = true;
  bool column = true;
};

sim::World MakeWorld(const TwoRooms& o) {
  sim::World w;
  w.name = "two rooms";
  const double h = 3.0, t = 0.2;
  auto wall = [&](double x0, double y0, double x1, double y1, double z0 = 0.0, double z1 = 3.0) {
    sim::Wall wl;
    wl.box = Solid(x0, y0, x1, y1, z0, z1);
    w.walls.push_back(wl);
  };
  wall(-t, -t, 12.2 + t, 0);    // south
  wall(-t, 5, 12.2 + t, 5 + t);  // north
  wall(-t, 0, 0, 5);             // west
  wall(12.2, 0, 12.2 + t, 5);    // east
  const double d0 = 3.0, d1 = 3.0 + o.door_width;
  wall(6, 0, 6.2, d0);  // the wall between, around its doorway
  wall(6, d1, 6.2, 5);
  if (o.lintel) wall(6, d0, 6.2, d1, 2.2, h);
  w.ceilings.push_back(Solid(-t, -t, 12.2 + t, 5 + t, h, h + 0.1));
  if (o.column) w.obstacles.push_back(Solid(2.8, 2.3, 3.2, 2.7, 0, h));
  w.bounds_min = Eigen::Vector3d(-20, -20, -1);
  w.bounds_max = Eigen::Vector3d(30, 30, 10);
  return w;
}

// A level scan from (x, y, 1.5) as the engine gets it: +inf where nothing is within 25 m.
PreparedScan ScanFrom(const sim::Scene& scene, double x, double y, Pose* pose) {
  pose->position = Eigen::Vector3d(x, y, 1.5);
  pose->yaw = 0.3;  // not the world's axes: the bearings must be turned by it
  PreparedScan s;
  s.angle_min = -M_PI;
  s.angle_increment = 2 * M_PI / 720;
  s.circular = true;
  for (int i = 0; i < 720; ++i) {
    const double a = pose->yaw + s.angle_min + i * s.angle_increment;
    sim::SceneHit hit;
    const bool got = scene.Cast(pose->position, Eigen::Vector3d(std::cos(a), std::sin(a), 0), 25.0, &hit);
    s.ranges.push_back(got ? hit.range : std::numeric_limits<double>::infinity());
  }
  return s;
}

void Feed(const sim::Scene& scene, ExploredArea* area, double x, double y) {
  Pose p;
  const PreparedScan s = ScanFrom(scene, x, y, &p);
  area->OnScan(s, p);
}

TEST(ExploredArea, TwoRoomsJoinedByADoorwaySeenFromTheWestRoomOnly) {
  const sim::Scene scene(MakeWorld({}));
  ExploredArea area(scene);
  Feed(scene, &area, 1.5, 1.0);  // the entry: south-west of the column
  const ExploredSummary& s = area.Summary();
  ASSERT_EQ(s.rooms.size(), 2u);
  const RoomCoverage& west = s.rooms[0].centre.x() < 6 ? s.rooms[0] : s.rooms[1];
  const RoomCoverage& east = s.rooms[0].centre.x() < 6 ? s.rooms[1] : s.rooms[0];
  // Reachable: the free floor (30 m2 less the column, a cell's margin round every solid,
  // the corners the body cannot sweep) and, through the 1.6 m doorway, the east room.
  EXPECT_GT(west.reachable_m2, 27.0);
  EXPECT_LT(west.reachable_m2, 29.9);
  EXPECT_GT(east.reachable_m2, 26.5);
  EXPECT_LT(east.reachable_m2, 29.9);
  // The column's shadow is not seen; the east room only through the doorway.
  EXPECT_GT(west.fraction, 0.8);
  EXPECT_LT(west.fraction, 0.99);
  EXPECT_GT(east.fraction, 0.02);
  EXPECT_LT(east.fraction, 0.5);
  EXPECT_NEAR(west.explored_m2 / west.reachable_m2, west.fraction, 1e-9);
  EXPECT_NEAR(s.mean_fraction, 0.5 * (west.fraction + east.fraction), 1e-9);
  EXPECT_EQ(s.scans, 1);
  EXPECT_TRUE(west.entry);
  EXPECT_FALSE(east.entry);
  EXPECT_TRUE(west.visited);
  EXPECT_FALSE(east.visited);
}

TEST(ExploredArea, ScansFromBothSidesOfTheColumnAndTheEastRoomSeeEverything) {
  const sim::Scene scene(MakeWorld({}));
  ExploredArea area(scene);
  Feed(scene, &area, 1.5, 1.0);
  Feed(scene, &area, 4.5, 4.0);  // north-east of the column
  Feed(scene, &area, 9.0, 2.5);  // in the east room
  const ExploredSummary& s = area.Summary();
  ASSERT_EQ(s.rooms.size(), 2u);
  for (const RoomCoverage& r : s.rooms) EXPECT_GT(r.fraction, 0.99) << "room at x " << r.centre.x();
  EXPECT_GT(s.mean_fraction, 0.99);
}

TEST(ExploredArea, AWestRoomEntryDoesNotReachTheEastRoomThroughADoorwayTooNarrowForTheBody) {
  TwoRooms o;
  o.door_width = 1.0;  // < 2 x 0.6 m of clearance
  const sim::Scene scene(MakeWorld(o));
  ExploredArea area(scene);
  Feed(scene, &area, 1.5, 1.0);
  const ExploredSummary& s = area.Summary();
  ASSERT_EQ(s.rooms.size(), 1u);  // the east room is not reachable: not counted
  EXPECT_LT(s.rooms[0].centre.x(), 6.0);
}

TEST(ExploredArea, ADoorwayWithoutLintelStillSeparatesTheRooms) {
  TwoRooms o;
  o.lintel = false;
  o.column = false;
  const sim::Scene scene(MakeWorld(o));
  ExploredArea area(scene);
  Feed(scene, &area, 1.5, 1.0);
  Feed(scene, &area, 9.0, 2.5);
  const ExploredSummary& s = area.Summary();
  ASSERT_EQ(s.rooms.size(), 2u);
  // Without the column the west room is seen whole from one place.
  EXPECT_GT(s.rooms[0].fraction, 0.99);
  EXPECT_GT(s.rooms[1].fraction, 0.99);
}

TEST(ExploredArea, ScansOutsideCountForNothing) {
  const sim::Scene scene(MakeWorld({}));
  ExploredArea area(scene);
  Feed(scene, &area, 3.0, -4.0);  // south of the building, no roof above
  const ExploredSummary& s = area.Summary();
  EXPECT_EQ(s.scans, 0);
  EXPECT_TRUE(s.rooms.empty());
  EXPECT_TRUE(std::isnan(s.mean_fraction));
}

TEST(ExploredArea, SquaredDistanceIsExact) {
  std::vector<std::uint8_t> src(7 * 5, 0);
  src[2 * 7 + 1] = 1;  // (1, 2)
  const std::vector<float> d = explored_detail::SquaredDistance(src, 7, 5);
  EXPECT_EQ(d[2 * 7 + 1], 0.0f);
  EXPECT_EQ(d[0], 1.0f + 4.0f);          // (0, 0)
  EXPECT_EQ(d[4 * 7 + 6], 25.0f + 4.0f); // (6, 4)
}

// The shipped MBZIRC world's whole mission, seed 1: the ground floor's one room, its
// reachable area seen whole (measured: 215.5 m2, all of it, in 87.7 s of flight).
TEST(ExploredAreaMission, MbzircGroundFloorIsExploredWhole) {
  SimMissionOptions o;
  o.mission = std::string(UAVM_SOURCE_DIR) + "/missions/enter_explore_exit.lua";
  o.world = std::string(UAVM_SOURCE_DIR) + "/examples/worlds/mbzirc_building.lua";
  o.library_dirs = {std::string(UAVM_SOURCE_DIR) + "/missions"};
  o.seed = 1;
  SimMission m(o);
  std::string error;
  ASSERT_TRUE(m.Start(&error)) << error;
  while (m.Tick()) {
  }
  const SimSummary r = m.Summary();
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.explored.rooms.size(), 1u);
  const RoomCoverage& c = r.explored.rooms[0];
  EXPECT_NEAR(c.ceiling_z, 4.8, 1e-9);
  EXPECT_TRUE(c.entry);
  EXPECT_TRUE(c.visited);
  EXPECT_GT(c.reachable_m2, 205.0);  // 19.4 x 11.4 m less the margins (the cupboards are below the UAV)
  EXPECT_LT(c.reachable_m2, 221.2);
  EXPECT_GE(c.fraction, 0.99);
  EXPECT_GE(r.explored.mean_fraction, 0.99);
  const Json j = r.ToJson();
  ASSERT_TRUE(j["explored"].is_object());
  EXPECT_EQ(j["explored"]["rooms"].size(), 1u);
  EXPECT_GE(j["explored"]["mean_fraction"].get<double>(), 0.99);
}

}  // namespace
}  // namespace uavm::programs
