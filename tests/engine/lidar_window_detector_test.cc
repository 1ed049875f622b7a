// lidar_window_detector_test.cc — Algorithms 3 and 4 and SPACE_IS_EMPTY on synthetic scenes.
#include "engine/perception/lidar_window_detector.h"

#include <gtest/gtest.h>

#include "drivers/synthetic/planar_scene.h"
#include "engine/common/angles.h"

namespace uavm {
namespace {

using synthetic::AddWall;
using synthetic::PlanarScannerModel;
using synthetic::PlanarSegment;

// A facade x = 0 facing the UAV at x < 0, three 2 m windows at y = -6, 0, 6; the
// outer two closed by black covers; a room 5 m deep behind.
std::vector<PlanarSegment> Facade() {
  std::vector<PlanarSegment> scene;
  AddWall(&scene, {0, -15}, {0, 15}, {{8.0, 10.0, true}, {14.0, 16.0, false}, {20.0, 22.0, true}});
  AddWall(&scene, {5, -15}, {5, 15});
  return scene;
}

Pose At(double x, double y, double yaw = 0.0) {
  Pose p;
  p.position = {x, y, 2.5};
  p.yaw = yaw;
  return p;
}

const std::vector<AprioriWindow> kApriori = {{2.0, 2.0, 2.5}};

std::vector<LidarWindowDetection> Standalone(const std::vector<PlanarSegment>& scene, const Pose& uav,
                                             const PlanarScannerModel& model, bool inside = false) {
  LidarWindowDetector det;
  EXPECT_TRUE(det.ProcessScan(synthetic::CastPlanarScan(scene, uav, model)));
  LidarScanContext ctx;
  ctx.uav = uav;
  ctx.inside = inside;
  ctx.black_invisible = !model.black_visible;  // the scan's mode
  std::vector<LidarWindowDetection> out;
  det.DetectStandalone(kApriori, ctx, &out);
  return out;
}

TEST(StandaloneDetection, OnlyTheOpenWindowOfAFacadeWithBlackCovers) {
  for (double y : {-4.0, 0.0, 3.0}) {
    for (double yaw : {0.0, 1.0, -2.5}) {
      // Outdoor (stability) mode: covers return nothing, like open air.
      const auto dets = Standalone(Facade(), At(-6.0, y, yaw), PlanarScannerModel::Stability());
      ASSERT_EQ(dets.size(), 1u) << "y " << y << " yaw " << yaw;
      const LidarMeasurement m = dets[0].Measurement();
      EXPECT_NEAR(m.cx, 0.0, 0.03);
      EXPECT_NEAR(m.cy, 0.0, 0.03);
      // Each edge is within half a beam spacing of the truth: at 7 m and 0.54 deg,
      // seen 35 deg off the normal, the spacing on the wall is 8 cm.
      EXPECT_NEAR(m.w, 2.0, 0.08);
      // Normal away from the UAV, into the building (+x).
      EXPECT_NEAR(AngleDifference(m.phi, 0.0), 0.0, DegToRad(2.0));
      EXPECT_EQ(dets[0].apriori_index, 0);
      EXPECT_DOUBLE_EQ(dets[0].z, 2.5);
    }
  }
}

TEST(StandaloneDetection, CoversAreWallInIndoorMode) {
  const auto dets = Standalone(Facade(), At(-6.0, 0.0), PlanarScannerModel::Sensitivity());
  ASSERT_EQ(dets.size(), 1u);
  EXPECT_NEAR(dets[0].Measurement().cy, 0.0, 0.03);
}

TEST(StandaloneDetection, WrongAltitudeOrWidthFindsNothing) {
  Pose high = At(-6.0, 0.0);
  high.position.z() = 5.0;  // above the window band (2.5 +- 1 + h_tol)
  EXPECT_TRUE(Standalone(Facade(), high, PlanarScannerModel::Stability()).empty());
  std::vector<PlanarSegment> narrow;
  AddWall(&narrow, {0, -15}, {0, 15}, {{14.5, 15.5}});  // a 1 m gap
  AddWall(&narrow, {5, -15}, {5, 15});
  EXPECT_TRUE(Standalone(narrow, At(-6.0, 0.0), PlanarScannerModel::Stability()).empty());
}

TEST(StandaloneDetection, FromInsideNeedsEmptySpaceOutside) {
  // The UAV inside the room looks out through the open window; outside is empty.
  std::vector<PlanarSegment> room;
  AddWall(&room, {0, -3}, {0, 3}, {{2.0, 4.0}});
  AddWall(&room, {0, 3}, {5, 3});
  AddWall(&room, {5, 3}, {5, -3});
  AddWall(&room, {5, -3}, {0, -3});
  auto dets = Standalone(room, At(3.0, 0.5, kPi), PlanarScannerModel::Sensitivity(), true);
  ASSERT_EQ(dets.size(), 1u);
  const LidarMeasurement m = dets[0].Measurement();
  EXPECT_NEAR(m.cx, 0.0, 0.03);
  EXPECT_NEAR(m.cy, 0.0, 0.03);
  EXPECT_NEAR(std::abs(AngleDifference(m.phi, kPi)), 0.0, DegToRad(2.0));  // away from the UAV: -x
  // A shed right outside the window (closer than d_empty) makes it no exit.
  AddWall(&room, {-0.5, -2}, {-0.5, 2});
  EXPECT_TRUE(Standalone(room, At(3.0, 0.5, kPi), PlanarScannerModel::Sensitivity(), true).empty());
}

TEST(StandaloneDetection, BuildingDirectionSkipsTheOtherHalfPlane) {
  // A second facade behind the UAV.
  std::vector<PlanarSegment> scene = Facade();
  AddWall(&scene, {-12, -15}, {-12, 15}, {{14.0, 16.0}});
  AddWall(&scene, {-17, -15}, {-17, 15});
  LidarWindowDetector det;
  const Pose uav = At(-6.0, 0.0);
  ASSERT_TRUE(det.ProcessScan(synthetic::CastPlanarScan(scene, uav, PlanarScannerModel::Stability())));
  LidarScanContext ctx;
  ctx.uav = uav;
  std::vector<LidarWindowDetection> all, towards;
  det.DetectStandalone(kApriori, ctx, &all);
  ctx.building_direction = 0.0;  // the building is at +x
  det.DetectStandalone(kApriori, ctx, &towards);
  EXPECT_EQ(all.size(), 2u);
  ASSERT_EQ(towards.size(), 1u);
  EXPECT_GT(towards[0].Measurement().cx, -1.0);
}

TEST(StandaloneDetection, WindowBesidePerpendicularWall) {
  std::vector<PlanarSegment> scene;
  AddWall(&scene, {0, -6}, {0, 6}, {{6.0, 8.0}});
  AddWall(&scene, {0, 2}, {4, 2});
  AddWall(&scene, {4, 2}, {4, -6});
  const auto dets = Standalone(scene, At(-5.0, -0.5), PlanarScannerModel::Sensitivity());
  ASSERT_EQ(dets.size(), 1u);
  EXPECT_NEAR(dets[0].Measurement().cy, 1.0, 0.03);
  EXPECT_NEAR(dets[0].Measurement().w, 2.0, 0.06);
}

// Generated annex 47: a pillar 0.64 m deep stands before the facade beside a 1.36 m
// window. The pair from the pillar's outer corner to the window's far jamb is 1.9 m, the
// width of another a-priori window, and turns 19° from the facade, within
// max_misalignment; both its edges end walls along it (the pillar's face, the facade).
// Not a window in one wall (max_jamb_offset); the window itself is still found.
TEST(StandaloneDetection, APairFromAPillarsFaceToAJambIsNoWindow) {
  std::vector<PlanarSegment> scene;
  AddWall(&scene, {0, -8}, {0, 8}, {{8.0, 9.36}});     // the window: y in [0, 1.36]
  AddWall(&scene, {0, -1.08}, {-0.64, -1.08});          // the pillar, 0.65 x 0.64 m
  AddWall(&scene, {-0.64, -1.08}, {-0.64, -0.43});
  AddWall(&scene, {-0.64, -0.43}, {0, -0.43});
  AddWall(&scene, {5, -8}, {5, 8});                     // the room's back wall
  const std::vector<AprioriWindow> apriori = {{1.9, 1.5, 2.5}, {1.36, 2.0, 2.5}};
  int pillar_pairs = 0, windows = 0, views = 0;
  for (double y : {-6.0, -4.0, -2.0, 0.0}) {
    for (double x : {-9.0, -7.0, -5.0}) {
      LidarWindowDetector det;
      const Pose uav = At(x, y);
      ASSERT_TRUE(det.ProcessScan(synthetic::CastPlanarScan(scene, uav, PlanarScannerModel::Stability())));
      LidarScanContext ctx;
      ctx.uav = uav;
      ctx.black_invisible = true;
      std::vector<LidarWindowDetection> out;
      det.DetectStandalone(apriori, ctx, &out);
      ++views;
      for (const LidarWindowDetection& d : out) {
        const double cy = d.Measurement().cy, w = d.Measurement().w;
        if (d.apriori_index == 0) {
          ++pillar_pairs;
          ADD_FAILURE() << "a " << w << " m pair at y " << cy << " from " << x << ", " << y;
        }
        if (d.apriori_index == 1 && std::abs(cy - 0.68) < 0.1) ++windows;
      }
    }
  }
  EXPECT_EQ(pillar_pairs, 0);
  // From y = -6 and -4 the pillar hides part of the window; from the others it is found
  // (6 of the 12 views, as without the test of the jambs' faces).
  EXPECT_GE(windows, views / 2) << windows << " of " << views;
}

TEST(LinkToEstimates, FindsTheEdgesOfAnOffsetEstimate) {
  LidarWindowDetector det;
  const Pose uav = At(-5.0, 0.5, 0.3);
  ASSERT_TRUE(det.ProcessScan(synthetic::CastPlanarScan(Facade(), uav, PlanarScannerModel::Stability())));
  EstimateForLinking est;
  est.id = 7;
  est.geometry.center = {0.2, -0.25, 2.6};  // a depth-initialised estimate, off by 0.3 m
  est.geometry.yaw = DegToRad(5.0);
  est.geometry.width = 2.2;
  est.geometry.height = 1.8;
  LidarScanContext ctx;
  ctx.uav = uav;
  std::vector<LidarWindowDetection> out;
  det.LinkToEstimates({est}, ctx, &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].estimate_id, 7);
  const LidarMeasurement m = out[0].Measurement();
  EXPECT_NEAR(m.cx, 0.0, 0.03);
  EXPECT_NEAR(m.cy, 0.0, 0.03);
  EXPECT_NEAR(m.w, 2.0, 0.05);
  // An estimate of a covered window links to nothing: its covers return nothing, but
  // the estimate's corners sit on the wall pieces beside the cover ... which are 2 m
  // apart with no returns between them in outdoor mode. SPACE_IS_EMPTY passes, so the
  // cover is only caught by the outside filters of Alg. 4 (f_min_finite), not here.
  est.geometry.center = {0.0, 0.0, 6.0};  // out of the scan plane
  out.clear();
  det.LinkToEstimates({est}, ctx, &out);
  EXPECT_TRUE(out.empty());
}

TEST(LinkToEstimates, EstimateTooFarFromAnyEdgeIsNotLinked) {
  LidarWindowDetector det;
  const Pose uav = At(-5.0, 0.0);
  ASSERT_TRUE(det.ProcessScan(synthetic::CastPlanarScan(Facade(), uav, PlanarScannerModel::Stability())));
  EstimateForLinking est;
  est.geometry.center = {0.0, 3.0, 2.5};  // on plain wall
  est.geometry.width = 2.0;
  est.geometry.height = 2.0;
  LidarScanContext ctx;
  ctx.uav = uav;
  std::vector<LidarWindowDetection> out;
  det.LinkToEstimates({est}, ctx, &out);
  EXPECT_TRUE(out.empty());
}

// Generated multi_floor 4 and 6 others: braking after a descent (roll 0.2, pitch 0.1 rad)
// the scan plane met the facade 9 m away 2 m above the UAV, in the open window of the
// storey above; matched at the UAV's altitude (within h_tol of the lower window's
// lintel) it became a SAFE estimate on the covered window below.
TEST(StandaloneDetection, ATiltedScanPlaneMatchesTheWindowWhereItMeetsTheWall) {
  std::vector<PlanarSegment> scene;
  AddWall(&scene, {0, -15}, {0, 15}, {{14.0, 16.0}});  // one 2 m opening at y = 0
  AddWall(&scene, {5, -15}, {5, 15});
  // Two storeys' windows of one width: 0.5-2.5 m and 3.5-5.5 m.
  const std::vector<AprioriWindow> storeys = {{2.0, 2.0, 1.5}, {2.0, 2.0, 4.5}};
  auto detect = [&](double pitch) {
    Pose uav;
    uav.position = {-9.0, 0.0, 2.9};  // within h_tol of the lower window only
    uav.pitch = pitch;
    LidarWindowDetector det;
    EXPECT_TRUE(det.ProcessScan(synthetic::CastPlanarScan(scene, uav, PlanarScannerModel::Stability())));
    LidarScanContext ctx;
    ctx.uav = uav;
    ctx.black_invisible = true;
    std::vector<LidarWindowDetection> out;
    det.DetectStandalone(storeys, ctx, &out);
    return out;
  };
  const auto level = detect(0.0);
  ASSERT_EQ(level.size(), 1u);
  EXPECT_EQ(level[0].apriori_index, 0);
  EXPECT_NEAR(level[0].scan_z, 2.9, 1e-9);
  // Nose up 0.2 rad (Z-Y-X: a negative pitch lifts the plane ahead): 9 m ahead the plane
  // is 1.8 m higher, in the upper window.
  const auto tilted = detect(-0.2);
  ASSERT_EQ(tilted.size(), 1u);
  EXPECT_EQ(tilted[0].apriori_index, 1);
  EXPECT_DOUBLE_EQ(tilted[0].z, 4.5);
  EXPECT_NEAR(tilted[0].scan_z, 2.9 + 9.0 * std::sin(0.2), 0.05);
}

}  // namespace
}  // namespace uavm
