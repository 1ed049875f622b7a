// sunlit_openings_test.cc — Issue 12, smoke outside in the sun: a window behind a smoke
// plume on a sunlit facade, found from the two LiDAR modes together (FacadeLines from
// the outdoor mode's scans, LidarWindowDetector::DetectInSunlitFacade on the indoor
// mode's), and never a covered or closed one.
//
// The scene, a 2D ray cast of its own: a facade y = 5 (outer face) from x = -8 to 8,
// 0.3 m thick, a 2 m window at x in [-1, 1] with its reveals, the room's back wall at
// y = 10; optionally a black cover or a white shutter in the opening's middle plane
// (y = 5.15). Outdoor mode: black returns nothing, and a smoke plume before the facade
// (|x| < 3, y in [3.5, 4.9]) swallows every beam crossing it. Indoor mode: black seen to
// 10 m, smoke crossed; in the sun the facade's outer face (sunlit) returns nothing, the
// reveals (under the lintel), the cover, the shutter and the room (shaded) do.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "engine/common/angles.h"
#include "engine/engine_pipeline.h"
#include "engine/perception/facade_lines.h"
#include "engine/perception/lidar_window_detector.h"

namespace uavm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

enum class Fill { kOpen, kBlackCover, kShutter };
enum class Mode { kOutdoor, kIndoor };

struct Segment {
  Eigen::Vector2d a, b;
  bool sunlit = false;  // the facade's outer face
  bool black = false;
};

std::vector<Segment> Scene(Fill fill) {
  std::vector<Segment> s;
  s.push_back({{-8, 5}, {-1, 5}, true, false});     // facade, left of the window
  s.push_back({{1, 5}, {8, 5}, true, false});       // and right of it
  s.push_back({{-1, 5}, {-1, 5.3}, false, false});  // reveals
  s.push_back({{1, 5}, {1, 5.3}, false, false});
  s.push_back({{-8, 5.3}, {-1, 5.3}, false, false});  // the wall's inner face
  s.push_back({{1, 5.3}, {8, 5.3}, false, false});
  s.push_back({{-8, 10}, {8, 10}, false, false});   // the room's back wall
  if (fill != Fill::kOpen) s.push_back({{-1, 5.15}, {1, 5.15}, false, fill == Fill::kBlackCover});
  return s;
}

// Range along unit `u` from `o` to segment s, or infinity.
double Hit(const Eigen::Vector2d& o, const Eigen::Vector2d& u, const Segment& s) {
  const Eigen::Vector2d d = s.b - s.a, w = s.a - o;
  const double den = u.x() * d.y() - u.y() * d.x();
  if (std::abs(den) < 1e-12) return kInf;
  const double t = (w.x() * d.y() - w.y() * d.x()) / den;
  const double k = (w.x() * u.y() - w.y() * u.x()) / den;
  return t > 1e-6 && k >= 0.0 && k <= 1.0 ? t : kInf;
}

// A 1067-beam scan from `uav` (yaw 0), deterministic range noise of +-5 mm.
LaserScan Render(const std::vector<Segment>& scene, const Eigen::Vector2d& uav, Mode mode, bool sun,
                 bool plume = true) {
  LaserScan scan;
  const int n = 1067;
  scan.angle_min = -kPi;
  scan.angle_increment = kTwoPi / n;
  scan.range_min = 0.15;
  scan.range_max = 25.0;
  for (int i = 0; i < n; ++i) {
    const double a = scan.angle_min + i * scan.angle_increment;
    const Eigen::Vector2d u(std::cos(a), std::sin(a));
    double best = kInf;
    const Segment* hit = nullptr;
    for (const Segment& s : scene) {
      const double t = Hit(uav, u, s);
      if (t < best) best = t, hit = &s;
    }
    double r = best;
    if (hit) {
      if (mode == Mode::kOutdoor && hit->black) r = kInf;
      if (mode == Mode::kIndoor && hit->black && best > 10.0) r = kInf;
      if (mode == Mode::kIndoor && sun && hit->sunlit) r = kInf;
      // The plume: a beam crossing y = 4.9 at |x| < 3 (coming from y < 3.5) in the outdoor mode.
      if (mode == Mode::kOutdoor && plume && u.y() > 0.0) {
        const double x = uav.x() + (4.9 - uav.y()) / u.y() * u.x();
        if (std::abs(x) < 3.0 && best > (4.9 - uav.y()) / u.y()) r = kInf;
      }
      if (std::isfinite(r)) r += 0.005 * std::sin(37.0 * i);
    }
    scan.ranges.push_back(r);
  }
  return scan;
}

Pose At(double x, double y, double z = 2.0) {
  Pose p;
  p.position = {x, y, z};
  p.yaw = 0.0;
  return p;
}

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
