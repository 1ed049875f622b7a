// sunlit_openings_test.cc — Issue 12, smoke outside in the sun: a window behind a smoke
// plume on a sunlit facade, found from the two LiDAR modes together (FacadeLines from
// the outdoor mode's scans, LidarWindowDetector::DetectInSunlitFacade on the indoor
// mode's), and never a covered or closed one.
//
// The scene and its two modes: tests/support/sunlit_scene.h.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "engine/common/angles.h"
#include "engine/engine_pipeline.h"
#include "engine/perception/facade_lines.h"
#include "engine/perception/lidar_window_detector.h"
#include "tests/support/sunlit_scene.h"

namespace uavm {
namespace {

using namespace test::sunlit;  // Scene, Render, At: the scene above

const std::vector<AprioriWindow> kApriori = {{2.0, 2.0, 2.0}};

// Facade lines from outdoor scans at x = -2.5 ... 2.5, y = 1 (the search line beyond the plume).
FacadeLines SeenFacade(const std::vector<Segment>& scene, bool plume = true) {
  FacadeLines lines;
  LidarWindowDetector det;
  for (double x = -2.5; x <= 2.5; x += 0.5) {
    const Pose p = At(x, 1.0);
    EXPECT_TRUE(det.ProcessScan(Render(scene, p.position.head<2>(), Mode::kOutdoor, true, plume)));
    lines.NextScan();
    lines.AddScan(det.scan(), det.segments(), p);
  }
  return lines;
}

std::vector<LidarWindowDetection> IndoorLook(const std::vector<Segment>& scene, const FacadeLines& lines,
                                             const Eigen::Vector2d& uav, bool sun) {
  LidarWindowDetector det;
  const Pose p = At(uav.x(), uav.y());
  EXPECT_TRUE(det.ProcessScan(Render(scene, uav, Mode::kIndoor, sun)));
  std::vector<LidarWindowDetection> out;
  det.DetectInSunlitFacade(kApriori, FlightScanContext(p, false, std::nullopt, true, nullptr), lines.lines(), &out);
  return out;
}

TEST(SunlitOpenings, TheOutdoorModeSeesTheWallBesideThePlumeAsOneFacadeLine) {
  const FacadeLines lines = SeenFacade(Scene(Fill::kOpen));
  int facade = 0;
  for (const FacadeLine& l : lines.lines()) {
    if (!l.confirmed || std::abs(l.direction.y()) > 0.02) continue;
    EXPECT_NEAR(l.point.y(), 5.0, 0.02);
    EXPECT_LT(l.outward.y(), -0.99);  // towards the UAV
    // Both sides of the plume, merged: the line spans it.
    EXPECT_LT(std::min(l.point.x(), l.point.x() + l.length * l.direction.x()), -3.0);
    EXPECT_GT(std::max(l.point.x(), l.point.x() + l.length * l.direction.x()), 3.0);
    ++facade;
  }
  EXPECT_EQ(facade, 1);
}

TEST(SunlitOpenings, NeitherModeAloneSeesBothJambsButTogetherTheyDo) {
  const std::vector<Segment> scene = Scene(Fill::kOpen);
  // Alg. 4 alone finds nothing: the outdoor mode loses the window and the walls beside
  // it in the plume, the indoor mode has no wall either side in the sun.
  for (const Mode mode : {Mode::kOutdoor, Mode::kIndoor}) {
    LidarWindowDetector det;
    const Pose p = At(0.5, 1.0);
    ASSERT_TRUE(det.ProcessScan(Render(scene, p.position.head<2>(), mode, true)));
    std::vector<LidarWindowDetection> out;
    det.DetectStandalone(kApriori, FlightScanContext(p, false, std::nullopt, mode == Mode::kIndoor, nullptr), &out);
    EXPECT_TRUE(out.empty()) << (mode == Mode::kIndoor ? "indoor" : "outdoor");
  }
  const FacadeLines lines = SeenFacade(scene);
  for (const Eigen::Vector2d& uav : {Eigen::Vector2d(0.5, 1.0), Eigen::Vector2d(-2.0, 2.0), Eigen::Vector2d(2.5, 0.5)}) {
    const std::vector<LidarWindowDetection> out = IndoorLook(scene, lines, uav, true);
    ASSERT_EQ(out.size(), 1u) << uav.transpose();
    const LidarWindowDetection& d = out[0];
    // On the jambs' outer edges, within a couple of beam spacings (~3 cm at 5 m).
    const Eigen::Vector2d left = d.e1.x() < d.e2.x() ? d.e1 : d.e2, right = d.e1.x() < d.e2.x() ? d.e2 : d.e1;
    EXPECT_NEAR(left.x(), -1.0, 0.06) << uav.transpose();
    EXPECT_NEAR(right.x(), 1.0, 0.06) << uav.transpose();
    EXPECT_NEAR(left.y(), 5.0, 0.03);
    EXPECT_NEAR(right.y(), 5.0, 0.03);
    EXPECT_EQ(d.apriori_index, 0);
    EXPECT_DOUBLE_EQ(d.z, 2.0);
    EXPECT_FALSE(d.inside);
    // The normal of eq. 3.39 points away from the UAV (into the building, +y).
    EXPECT_GT(d.Measurement().phi, 0.0);
    EXPECT_GT(d.edge_var1, 0.0);
  }
}

TEST(SunlitOpenings, NeverACoveredOrClosedWindow) {
  // A black cover in the sun: the outdoor mode sees nothing of it, the indoor mode sees it
  // at the line (shaded, within 10 m) or nothing (beyond). A shutter: at the line in both.
  for (const Fill fill : {Fill::kBlackCover, Fill::kShutter}) {
    const std::vector<Segment> scene = Scene(fill);
    const FacadeLines lines = SeenFacade(scene);
    for (const Eigen::Vector2d& uav : {Eigen::Vector2d(0.5, 1.0), Eigen::Vector2d(-2.0, 2.0), Eigen::Vector2d(0.0, -6.0)})
      EXPECT_TRUE(IndoorLook(scene, lines, uav, true).empty()) << uav.transpose();
  }
}

TEST(SunlitOpenings, NothingWhereTheIndoorModeSeesTheFacade) {
  // Without sun the indoor mode sees the wall: a beam without return is no wall there
  // (Alg. 4 finds the window in that scan).
  const std::vector<Segment> scene = Scene(Fill::kOpen);
  const FacadeLines lines = SeenFacade(scene);
  EXPECT_TRUE(IndoorLook(scene, lines, {0.5, 1.0}, false).empty());
}

TEST(SunlitOpenings, NothingWithoutAFacadeLine) {
  // No outdoor scans yet, or only from one place (a tilted plane's ground line moves with
  // the UAV; a wall does not).
  const std::vector<Segment> scene = Scene(Fill::kOpen);
  EXPECT_TRUE(IndoorLook(scene, FacadeLines(), {0.5, 1.0}, true).empty());
  FacadeLines once;
  LidarWindowDetector det;
  ASSERT_TRUE(det.ProcessScan(Render(scene, {0.0, 1.0}, Mode::kOutdoor, true)));
  once.AddScan(det.scan(), det.segments(), At(0.0, 1.0));
  ASSERT_FALSE(once.lines().empty());
  EXPECT_TRUE(IndoorLook(scene, once, {0.5, 1.0}, true).empty());
}

TEST(SunlitOpenings, TheGroundInATiltedScanIsNoFacade) {
  // Pitched 10 deg nose down at 1.5 m, the plane meets the ground 8.5 m ahead: returns
  // there lie on a straight line across the scan.
  LaserScan scan;
  const int n = 1067;
  scan.angle_min = -kPi;
  scan.angle_increment = kTwoPi / n;
  scan.range_max = 25.0;
  const double pitch = DegToRad(10.0), h = 1.5;
  for (int i = 0; i < n; ++i) {
    const double a = scan.angle_min + i * scan.angle_increment;
    const double fall = std::sin(pitch) * std::cos(a);
    scan.ranges.push_back(fall > 0.05 && h / fall < 20.0 ? h / fall : kInf);
  }
  LidarWindowDetector det;
  ASSERT_TRUE(det.ProcessScan(scan));
  Pose p = At(0, 0, h);
  FacadeLines lines;
  for (double x = 0.0; x < 3.0; x += 0.5) {  // flying along it: a fixed line would be confirmed
    p.position.y() = x;
    p.pitch = pitch;
    lines.AddScan(det.scan(), det.segments(), p);
  }
  EXPECT_TRUE(lines.lines().empty());
  p.pitch = 0.0;  // the same returns from a level plane are a wall
  lines.AddScan(det.scan(), det.segments(), p);
  EXPECT_FALSE(lines.lines().empty());
}

// The mouth of a U-shaped building: the arms' ends (x in [-8, -4] and [4, 8], y = 5,
// sunlit) are one facade line across the 8 m between them, and there is no wall there.
// Behind it the courtyard: its side walls (x = -4, 4) and a broken back wall at y = 12-12.4
// (pieces too short to be a facade line), sunlit but for x in [-3, 3]. The indoor mode's
// returns from that shaded stretch, between the silent sunlit ones, were an opening on
// the line, 2.2 m wide: a window in the air (generated multi_floor 8, u_shape 55, 79,
// no_open 44; past a corner, corner 69). The outdoor mode saw through the whole mouth.
TEST(SunlitOpenings, NoneWhereTheOutdoorModeSawThroughTheLineWiderThanAWindow) {
  std::vector<Segment> scene;
  scene.push_back({{-8, 5}, {-4, 5}, true, false});
  scene.push_back({{4, 5}, {8, 5}, true, false});
  scene.push_back({{-4, 5}, {-4, 12}, false, false});
  scene.push_back({{4, 5}, {4, 12}, false, false});
  for (int k = 0; k < 10; ++k) {
    const double x0 = -4.0 + 0.8 * k, x1 = x0 + 0.8, y = k % 2 == 0 ? 12.0 : 12.4;
    const bool shaded = x0 >= -3.0 - 1e-9 && x1 <= 3.0 + 1e-9;
    if (shaded) {
      scene.push_back({{x0, y}, {x1, y}, false, false});
    } else if (x0 < -3.0 && x1 > -3.0) {
      scene.push_back({{x0, y}, {-3.0, y}, true, false});
      scene.push_back({{-3.0, y}, {x1, y}, false, false});
    } else if (x0 < 3.0 && x1 > 3.0) {
      scene.push_back({{x0, y}, {3.0, y}, false, false});
      scene.push_back({{3.0, y}, {x1, y}, true, false});
    } else {
      scene.push_back({{x0, y}, {x1, y}, true, false});
    }
  }
  const FacadeLines lines = SeenFacade(scene, false);
  bool across = false;  // the arms' ends are one line, spanning the mouth
  for (const FacadeLine& l : lines.lines())
    if (l.confirmed && std::abs(l.direction.y()) < 0.02 && std::abs(l.point.y() - 5.0) < 0.05 && l.length > 12.0) {
      across = true;
      EXPECT_TRUE(l.SeenThrough(l.direction.dot(Eigen::Vector2d(-1.0, 5.0) - l.point) - 0.1,
                                l.direction.dot(Eigen::Vector2d(1.0, 5.0) - l.point) + 0.1));
    }
  ASSERT_TRUE(across);
  for (const Eigen::Vector2d& uav : {Eigen::Vector2d(0.5, 1.0), Eigen::Vector2d(-0.5, 1.5), Eigen::Vector2d(0.0, 0.0)})
    EXPECT_TRUE(IndoorLook(scene, lines, uav, true).empty()) << uav.transpose();
}

TEST(SunlitOpenings, ThePipelineFeedsThemToTheEstimator) {
  const std::vector<Segment> scene = Scene(Fill::kOpen);
  EnginePipeline pipeline(EstimationMode::kLidarApriori, kApriori);
  for (double x = -2.5; x <= 2.5; x += 0.5)
    pipeline.OnScan(Render(scene, {x, 1.0}, Mode::kOutdoor, true), At(x, 1.0), false, std::nullopt, false);
  EXPECT_TRUE(pipeline.estimator().estimates().empty());
  for (int k = 0; k < 5; ++k)
    pipeline.OnScan(Render(scene, {0.5, 1.0}, Mode::kIndoor, true), At(0.5, 1.0), false, std::nullopt, true);
  EXPECT_EQ(pipeline.last_lidar_detections().size(), 1u);
  // Off: nothing.
  EnginePipelineParams off;
  off.lidar.sun_openings = false;
  EnginePipeline without(EstimationMode::kLidarApriori, kApriori, off);
  for (double x = -2.5; x <= 2.5; x += 0.5)
    without.OnScan(Render(scene, {x, 1.0}, Mode::kOutdoor, true), At(x, 1.0), false, std::nullopt, false);
  without.OnScan(Render(scene, {0.5, 1.0}, Mode::kIndoor, true), At(0.5, 1.0), false, std::nullopt, true);
  EXPECT_TRUE(without.last_lidar_detections().empty());
}

}  // namespace
}  // namespace uavm
