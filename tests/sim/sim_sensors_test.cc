// sim_sensors_test.cc — The simulated LiDAR, depth camera and rangefinders against geometry.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/sim/sensors.h"
#include "drivers/sim/world_loader.h"
#include "engine/perception/depth_window_detector.h"

namespace uavm::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A 20 m wall along x at y = 5 with a 2 x 2 m opening centred at x = 1, z = 2, in a
// world without ground, seen from the origin at z = 2 looking north (+y).
World WallWorld(const char* opening_state = "open", bool ground = false, const char* extra = "") {
  std::string src = std::string("return { ground = ") + (ground ? "{ z = 0 }" : "false") +
                    ", walls = { { center = {0, 5, 2}, size = {20, 0.2, 6}, openings = { { offset = 1, z = 2, width = 2,"
                    " height = 2, state = '" + opening_state + "' } } } }, start = { position = {0, 0, 2} }" + extra + " }";
  return LoadWorldString(src, "wall.lua");
}

// Bearing of body-frame direction -> beam index in the sensor convention (beam 0 at the back).
int BeamFor(const LaserScan& s, double body_bearing) {
  const double sensor = WrapAngle(body_bearing - kPi);
  double rel = sensor - s.angle_min;
  if (rel < 0) rel += kTwoPi;
  return static_cast<int>(std::lround(rel / s.angle_increment)) % static_cast<int>(s.ranges.size());
}

LaserScan Scan(const World& w, LidarMode mode, double yaw = 0.5 * kPi, double roll = 0.0, double pitch = 0.0,
               double noise = 0.01, std::uint64_t seed = 1) {
  Scene scene(w);
  LidarConfig cfg;
  cfg.noise_sigma = noise;
  cfg.offset.setZero();
  std::mt19937_64 rng(seed);
  return RenderLidar(scene, Eigen::Vector3d(0, 0, 2), BodyRotation(roll, pitch, yaw), mode, cfg, &rng);
}

TEST(SimLidar, RangesToAWallMatchGeometry) {
  const LaserScan s = Scan(WallWorld(), LidarMode::kSensitivity, 0.5 * kPi, 0, 0, 0.01);
  EXPECT_NEAR(s.angle_increment, DegToRad(0.3375), 1e-4);
  int checked = 0;
  for (double rel : {-0.9, -0.6, -0.4, -0.1, 0.5, 0.9}) {  // body bearings: 0 = north here
    const int i = BeamFor(s, rel);
    const double bearing = kPi + s.angle_min + i * s.angle_increment;  // body bearing of the beam
    const double world = WrapAngle(0.5 * kPi + bearing);
    const double expected = 4.9 / std::sin(world);  // wall face at y = 4.9
    const double x_hit = expected * std::cos(world);
    if (x_hit > -0.05 && x_hit < 2.05) continue;  // the opening
    EXPECT_NEAR(s.ranges[i], expected, 0.05) << rel;  // 5 sigma
    ++checked;
  }
  EXPECT_GE(checked, 5);
  // Through the opening: nothing behind, no return.
  EXPECT_EQ(s.ranges[BeamFor(s, std::atan2(-1.0, 5.0))], kInf);
}

TEST(SimLidar, ArrayStartsAtTheBack) {
  LaserScan s = Scan(WallWorld(), LidarMode::kSensitivity, 0.5 * kPi, 0, 0, 0.0);
  // The wall is ahead of the UAV: in the sensor's own array, ahead is the middle.
  const int left = BeamFor(s, 0.3);  // ahead-left, on plain wall (x = -1.5 m)
  EXPECT_GT(left, static_cast<int>(s.ranges.size()) / 2);
  const double bearing = kPi + s.angle_min + left * s.angle_increment;
  EXPECT_NEAR(s.ranges[left], 4.9 / std::cos(bearing), 1e-9);
  ApplyRplidarArrayConvention(s);
  PreparedScan p;
  ASSERT_EQ(PrepareScan(s, {}, &p, nullptr), ScanRejection::kNone);
  // In the UAV frame the same beam points ahead (x) and left (y).
  EXPECT_NEAR(p.points[left].x(), 4.9, 1e-9);
  EXPECT_NEAR(p.points[left].y(), 4.9 * std::tan(bearing), 1e-9);
  EXPECT_GT(p.points[left].y(), 1.4);
}

TEST(SimLidar, BlackCoversInvisibleOutdoorsVisibleIndoors) {
  const double through = std::atan2(-1.0, 5.0);  // a beam through the covered opening
  const LaserScan outdoor = Scan(WallWorld("covered"), LidarMode::kStability);
  EXPECT_EQ(outdoor.ranges[BeamFor(outdoor, through)], kInf);
  EXPECT_NEAR(outdoor.angle_increment, DegToRad(0.54), 1e-4);
  const LaserScan indoor = Scan(WallWorld("covered"), LidarMode::kSensitivity);
  EXPECT_NEAR(indoor.ranges[BeamFor(indoor, through)], std::hypot(1.0, 5.0), 0.06);
  // A closed (white) opening is a surface in both modes.
  const LaserScan closed = Scan(WallWorld("closed"), LidarMode::kStability);
  EXPECT_NEAR(closed.ranges[BeamFor(closed, through)], std::hypot(1.0, 5.0), 0.06);
}

TEST(SimLidar, DarkSurfacesRange) {
  // A dark wall at 12 m: beyond the indoor mode's 10 m for dark surfaces.
  const World w = LoadWorldString(
      "return { ground = false, obstacles = { { center = {0, 12, 2}, size = {30, 0.2, 6}, surface = 'dark' },"
      " { center = {0, -8, 2}, size = {30, 0.2, 6}, surface = 'dark' } }, start = { position = {0, 0, 2} } }",
      "dark.lua");
  const LaserScan in = Scan(w, LidarMode::kSensitivity);
  EXPECT_EQ(in.ranges[BeamFor(in, 0.0)], kInf);               // 11.9 m north: too far
  EXPECT_NEAR(in.ranges[BeamFor(in, kPi)], 7.9, 0.05);        // 7.9 m south: seen
  const LaserScan out = Scan(w, LidarMode::kStability);
  EXPECT_EQ(out.ranges[BeamFor(out, kPi)], kInf);             // dark is ~0 m outdoors
}

// Smoke between the UAV and the wall: the outdoor mode loses most returns, the indoor
// mode keeps most (thesis 6.4).
TEST(SimLidar, SmokeEatsOutdoorReturnsNotIndoor) {
  // A square room 8 x 8 m full of smoke of density 1/m; the UAV in the middle.
  const World room = LoadWorldString(
      "return { ground = false, walls = {"
      " { center = {0, -4, 2}, size = {8.2, 0.2, 6} }, { center = {0, 4, 2}, size = {8.2, 0.2, 6}, yaw = math.pi },"
      " { center = {4, 0, 2}, size = {8, 0.2, 6}, yaw = math.pi / 2 }, { center = {-4, 0, 2}, size = {8, 0.2, 6}, yaw = -math.pi / 2 } },"
      " smoke = { { center = {0, 0, 2}, size = {8, 8, 4}, density = 1.0 } }, start = { position = {0, 0, 2} } }",
      "room.lua");
  auto returns = [](const LaserScan& s) {
    int n = 0;
    for (double r : s.ranges) n += std::isfinite(r);
    return double(n) / s.ranges.size();
  };
  const double indoor = returns(Scan(room, LidarMode::kSensitivity));
  const double outdoor = returns(Scan(room, LidarMode::kStability));
  EXPECT_GT(indoor, 0.75);
  EXPECT_LT(outdoor, 0.05);
}

TEST(SimLidar, TiltMovesTheScanPlane) {
  // A low wall (z 0..2.5 m) 4.9 m north of the scanner at 2 m.
  const World w = LoadWorldString(
      "return { ground = { z = 0 }, walls = { { center = {0, 5, 1.25}, size = {20, 0.2, 2.5} } },"
      " start = { position = {0, 0, 2} } }",
      "low.lua");
  const LaserScan level = Scan(w, LidarMode::kSensitivity, 0.5 * kPi, 0, 0, 0.0);
  const int north = BeamFor(level, 0.0);
  EXPECT_NEAR(level.ranges[north], 4.9, 1e-3);
  // Nose up by 10 deg: ahead the plane rises 0.86 m over 4.9 m and passes over the 2.5 m top.
  const LaserScan up = Scan(w, LidarMode::kSensitivity, 0.5 * kPi, 0, -DegToRad(10.0), 0.0);
  EXPECT_EQ(up.ranges[north], kInf);
  // Behind, the plane dips and meets the ground 2 / tan(10 deg) = 11.3 m back.
  EXPECT_NEAR(up.ranges[BeamFor(up, kPi)], 2.0 / std::sin(DegToRad(10.0)), 0.01);
  // Rolled left-side-down by 15 deg: to the left the plane dips onto the ground.
  const LaserScan rolled = Scan(w, LidarMode::kSensitivity, 0.5 * kPi, -DegToRad(15.0), 0, 0.0);
  EXPECT_NEAR(rolled.ranges[BeamFor(rolled, 0.5 * kPi)], 2.0 / std::sin(DegToRad(15.0)), 0.01);
}

TEST(SimLidar, SunBlindsTheIndoorModeOutside) {
  const World sunny = WallWorld("open", false, ", sun = true");
  const LaserScan in = Scan(sunny, LidarMode::kSensitivity);
  int returns = 0;
  for (double r : in.ranges) returns += std::isfinite(r);
  // The sunlit facade returns nothing in the indoor mode; only the shaded sides of the
  // opening, under its lintel, may.
  EXPECT_LE(returns, 6);
  EXPECT_EQ(in.ranges[BeamFor(in, 0.3)], kInf);
  const LaserScan out = Scan(sunny, LidarMode::kStability);
  EXPECT_NEAR(out.ranges[BeamFor(out, 0.0)], 4.9, 0.05);
}

TEST(SimDepth, DetectorFindsTheWindowWithEdgesCutByTheFieldOfView) {
  const World w = WallWorld("open", true);
  Scene scene(w);
  DepthCameraConfig cfg;
  std::mt19937_64 rng(3);
  const CameraIntrinsics k = CameraIntrinsics::FromFov(cfg.width, cfg.height, cfg.hfov);
  DepthWindowDetector det;
  std::vector<DepthWindowDetection> out;
  // 4 m in front of the window centre: all edges valid.
  Pose uav;
  uav.position = {1.0, 0.8, 2.0};
  uav.yaw = 0.5 * kPi;
  CameraPose cam = CameraPose::FromUav(uav);
  ASSERT_TRUE(det.Detect(RenderDepth(scene, cam, k, cfg, &rng), k, cam, &out));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].valid.All());
  EXPECT_NEAR(out[0].center.x(), 1.0, 0.08);
  EXPECT_NEAR(out[0].center.z(), 2.0, 0.08);
  EXPECT_NEAR(out[0].width, 2.0, 0.15);
  // 2.5 m away and to the east: the window's west (camera-left) side is out of view.
  uav.position = {2.6, 2.4, 2.0};
  cam = CameraPose::FromUav(uav);
  ASSERT_TRUE(det.Detect(RenderDepth(scene, cam, k, cfg, &rng), k, cam, &out));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out[0].valid.left);
  EXPECT_TRUE(out[0].valid.right && out[0].valid.top && out[0].valid.bottom);
  // The seen right edge is the window's east side, x = 2.
  EXPECT_NEAR(out[0].corners[DepthWindowDetection::kTopRight].x(), 2.0, 0.06);
  EXPECT_NEAR(out[0].height, 2.0, 0.12);
  // 1.6 m away and low: the top is out of view, the rest seen.
  uav.position = {1.0, 3.3, 1.4};
  cam = CameraPose::FromUav(uav);
  ASSERT_TRUE(det.Detect(RenderDepth(scene, cam, k, cfg, &rng), k, cam, &out));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out[0].valid.top);
  EXPECT_TRUE(out[0].valid.left && out[0].valid.right && out[0].valid.bottom);
  EXPECT_NEAR(out[0].width, 2.0, 0.12);
}

TEST(SimDepth, SmokeFillsTheWindowWithSpeckle) {
  const World clear = WallWorld("open", true);
  const World smoky = WallWorld("open", true, ", smoke = { { center = {1, 7, 2}, size = {4, 4, 4}, density = 3.0 } }");
  DepthCameraConfig cfg;
  const CameraIntrinsics k = CameraIntrinsics::FromFov(cfg.width, cfg.height, cfg.hfov);
  Pose uav;
  uav.position = {1.0, 0.8, 2.0};
  uav.yaw = 0.5 * kPi;
  const CameraPose cam = CameraPose::FromUav(uav);
  DepthWindowDetector det;
  std::vector<DepthWindowDetection> out;
  std::mt19937_64 rng(4);
  ASSERT_TRUE(det.Detect(RenderDepth(Scene(clear), cam, k, cfg, &rng), k, cam, &out));
  EXPECT_EQ(out.size(), 1u);
  const DepthImage img = RenderDepth(Scene(smoky), cam, k, cfg, &rng);
  // The centre pixel looks through the window into the smoke: a false surface just
  // behind the window (the wall's face is 4.1 m from the camera, the smoke starts at 4.2 m).
  const float centre = img.depth[(cfg.height / 2) * cfg.width + cfg.width / 2];
  EXPECT_GT(centre, 4.1f);
  EXPECT_LT(centre, 5.5f);
  ASSERT_TRUE(det.Detect(img, k, cam, &out));
  EXPECT_TRUE(out.empty());  // thesis 6.3: the detector cannot see a smoke-filled window
}

TEST(SimRangefinder, LimitsAndNoise) {
  const World w = WallWorld("open", true);
  Scene scene(w);
  RangefinderConfig cfg;
  std::mt19937_64 rng(5);
  EXPECT_NEAR(RenderRangefinder(scene, {0, 0, 2}, {0, 0, -1}, cfg, &rng), 2.0, 0.05);
  EXPECT_TRUE(std::isnan(RenderRangefinder(scene, {0, 0, 2}, {0, 0, 1}, cfg, &rng)));   // sky
  EXPECT_TRUE(std::isnan(RenderRangefinder(scene, {0, 0, 41}, {0, 0, -1}, cfg, &rng)));  // beyond 40 m
}

}  // namespace
}  // namespace uavm::sim

namespace uavm::sim {
namespace {

// The rasteriser must give the depth of the ray through each pixel centre: compare with
// one ray cast per pixel from several poses in the MBZIRC world (no noise, no smoke).
TEST(SimDepth, RasterisedDepthEqualsRayCastDepth) {
  World w = LoadWorldFile(std::string(UAVM_SOURCE_DIR) + "/examples/worlds/mbzirc_building.lua");
  w.smoke.clear();
  const Scene scene(w);
  DepthCameraConfig cfg;
  cfg.noise_k = 0.0;
  const CameraIntrinsics k = CameraIntrinsics::FromFov(cfg.width, cfg.height, cfg.hfov);
  int compared = 0, differing = 0;
  const Pose poses[] = {
      [] { Pose p; p.position = {-2.5, -9.0, 2.2}; p.yaw = 0.5 * kPi; return p; }(),           // facing a window
      [] { Pose p; p.position = {-2.5, -6.2, 2.2}; p.yaw = 0.5 * kPi + 0.3; p.pitch = 0.1; return p; }(),  // in it
      [] { Pose p; p.position = {0.0, 0.0, 2.0}; p.yaw = -2.0; p.roll = 0.1; return p; }(),    // inside
      [] { Pose p; p.position = {12.0, -14.0, 6.0}; p.yaw = 2.3; return p; }(),                // a corner, high
  };
  for (const Pose& uav : poses) {
    const CameraPose cam = CameraPose::FromUav(uav, cfg.offset);
    std::mt19937_64 r1(1), r2(1);
    const DepthImage a = RenderDepth(scene, cam, k, cfg, &r1);
    const DepthImage b = RenderDepthRaycast(scene, cam, k, cfg, &r2);
    ASSERT_EQ(a.depth.size(), b.depth.size());
    for (std::size_t i = 0; i < a.depth.size(); ++i) {
      ++compared;
      if (std::abs(a.depth[i] - b.depth[i]) > 1e-3) ++differing;  // pixels exactly on an edge may differ
    }
  }
  EXPECT_LT(differing, compared / 200) << differing << " of " << compared;
}

}  // namespace
}  // namespace uavm::sim

namespace uavm::sim {
namespace {

// RenderLidar only tests the boxes whose bearing arc a beam falls in; the result must be
// the nearest hit over all boxes, as a plain ray cast through the BVH finds it.
TEST(SimLidar, BinnedCastEqualsFullRayCast) {
  World w = LoadWorldFile(std::string(UAVM_SOURCE_DIR) + "/examples/worlds/mbzirc_building.lua");
  w.smoke.clear();
  w.sun = false;
  const Scene scene(w);
  LidarConfig cfg;
  cfg.noise_sigma = 0.0;
  int compared = 0;
  for (const auto& [pos, rpy] : std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>{
           {{-2.5, -12.0, 2.2}, {0.0, 0.0, 1.57}}, {{-2.5, -6.0, 2.2}, {0.05, -0.1, 1.2}},
           {{3.0, 1.0, 7.0}, {-0.2, 0.15, -2.0}}, {{9.5, 5.5, 12.0}, {0.0, 0.3, 0.4}}}) {
    const Eigen::Matrix3d r = BodyRotation(rpy.x(), rpy.y(), rpy.z());
    for (LidarMode mode : {LidarMode::kSensitivity, LidarMode::kStability}) {
      std::mt19937_64 rng(1);
      const LaserScan s = RenderLidar(scene, pos, r, mode, cfg, &rng);
      const Eigen::Vector3d origin = pos + r * cfg.offset;
      for (std::size_t i = 0; i < s.ranges.size(); ++i) {
        const double b = s.angle_min + i * s.angle_increment + kPi;
        const Eigen::Vector3d dir = std::cos(b) * r.col(0) + std::sin(b) * r.col(1);
        SceneHit hit;
        const bool found = scene.Cast(origin, dir, s.range_max, &hit);
        const bool visible = found && (hit.surface == Surface::kWhite ||
                                       (mode == LidarMode::kSensitivity && hit.range <= cfg.range_dark_sensitivity));
        if (!visible || hit.range < cfg.range_min) {
          EXPECT_EQ(s.ranges[i], kInf) << i;
        } else {
          EXPECT_NEAR(s.ranges[i], hit.range, 1e-6) << i;
        }
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 6000);
}

}  // namespace
}  // namespace uavm::sim
