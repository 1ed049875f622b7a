// edge_candidates_test.cc — Algorithms 1 and 2 against known geometry.
#include "engine/perception/edge_candidates.h"

#include <gtest/gtest.h>

#include <limits>

#include "drivers/synthetic/planar_scene.h"
#include "engine/common/angles.h"
#include "engine/perception/lidar_window_detector.h"

namespace uavm {
namespace {

using synthetic::AddWall;
using synthetic::PlanarScannerModel;
using synthetic::PlanarSegment;

double NearestCandidate(const std::vector<EdgeCandidate>& c, const Eigen::Vector2d& p, EdgeCandidate* which = nullptr) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& e : c) {
    if ((e.point - p).norm() < best) {
      best = (e.point - p).norm();
      if (which) *which = e;
    }
  }
  return best;
}

// A wall at x = 5 m with a 2 m gap between y = -1 and y = 1, with and without a room
// behind it, seen from the origin at many sub-beam offsets of the scan.
TEST(SuccessiveEdgeFollowing, GapEdgesWithinTwoCentimetresFromFiveMetres) {
  for (bool room_behind : {false, true}) {
    std::vector<PlanarSegment> scene;
    AddWall(&scene, {5, -6}, {5, 6}, {{5.0, 7.0}});
    if (room_behind) AddWall(&scene, {9, -6}, {9, 6});
    for (int k = 0; k < 10; ++k) {
      PlanarScannerModel m = PlanarScannerModel::Sensitivity();
      m.angle_min = -kPi + k * (kTwoPi / m.beams) / 10.0;
      LidarWindowDetector det;
      ASSERT_TRUE(det.ProcessScan(synthetic::CastPlanarScan(scene, Pose{}, m)));
      EdgeCandidate right, left;
      EXPECT_LT(NearestCandidate(det.candidates(), {5, -1}, &right), 0.02) << "room " << room_behind << " k " << k;
      EXPECT_LT(NearestCandidate(det.candidates(), {5, 1}, &left), 0.02) << "room " << room_behind << " k " << k;
      // Bearings increase counter-clockwise: the range jumps up after the right edge.
      EXPECT_EQ(right.kind, EdgeKind::kStartEdge);
      EXPECT_EQ(left.kind, EdgeKind::kEndEdge);
    }
  }
}

TEST(SuccessiveEdgeFollowing, SegmentsAreTheWallPiecesBetweenJumps) {
  std::vector<PlanarSegment> scene;
  AddWall(&scene, {5, -6}, {5, 6}, {{5.0, 7.0}});
  LidarWindowDetector det;
  ASSERT_TRUE(det.ProcessScan(synthetic::CastPlanarScan(scene, Pose{}, PlanarScannerModel::Sensitivity())));
  PreparedScan scan = det.scan();
  std::vector<EdgeCandidate> edges;
  std::vector<ScanSegment> segments;
  SuccessiveEdgeFollowing(scan, 0.3, false, &edges, &segments);
  ASSERT_EQ(segments.size(), 2u);
  ASSERT_EQ(edges.size(), 4u);  // the gap's two sides and the wall's two ends
  for (const ScanSegment& s : segments) {
    EXPECT_TRUE(scan.HasReturn(s.first));
    EXPECT_TRUE(scan.HasReturn(s.last(scan.size())));
    EXPECT_NEAR(scan.points[s.first].x(), 5.0, 1e-6);
  }
}

// The wall in front straddles the array end when the scan starts at bearing 0: the
// segment must wrap around instead of being cut in two or lost.
TEST(SuccessiveEdgeFollowing, SegmentWrapsAroundTheArrayEnd) {
  std::vector<PlanarSegment> scene;
  AddWall(&scene, {5, -3}, {5, 3});
  PlanarScannerModel m = PlanarScannerModel::Sensitivity();
  m.angle_min = 0.0;  // beam 0 points at the middle of the wall
  LidarWindowDetector det;
  ASSERT_TRUE(det.ProcessScan(synthetic::CastPlanarScan(scene, Pose{}, m)));
  const PreparedScan& scan = det.scan();
  std::vector<EdgeCandidate> edges;
  std::vector<ScanSegment> segments;
  SuccessiveEdgeFollowing(scan, 0.3, false, &edges, &segments);
  ASSERT_EQ(segments.size(), 1u);
  const ScanSegment& s = segments[0];
  EXPECT_GT(s.first, s.last(scan.size()));  // wraps
  const int expected = 2 * static_cast<int>(std::atan2(3.0, 5.0) / scan.angle_increment) + 1;
  EXPECT_NEAR(s.count, expected, 2);
  // Both wall ends are edges (next to "no return"); nothing at the array seam.
  ASSERT_EQ(edges.size(), 2u);
  for (const auto& e : edges) EXPECT_NEAR(std::abs(e.point.y()), 3.0, 0.05);
}

TEST(SuccessiveEdgeFollowing, ClosedRoomIsOneRingSegment) {
  std::vector<PlanarSegment> scene;
  AddWall(&scene, {-3, -3}, {3, -3});
  AddWall(&scene, {3, -3}, {3, 3});
  AddWall(&scene, {3, 3}, {-3, 3});
  AddWall(&scene, {-3, 3}, {-3, -3});
  LidarWindowDetector det;
  ASSERT_TRUE(det.ProcessScan(synthetic::CastPlanarScan(scene, Pose{}, PlanarScannerModel::Sensitivity())));
  std::vector<EdgeCandidate> edges;
  std::vector<ScanSegment> segments;
  SuccessiveEdgeFollowing(det.scan(), 0.3, false, &edges, &segments);
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_EQ(segments[0].count, det.scan().size());
  EXPECT_TRUE(edges.empty());
  // IEPF splits it at the room's corners, none of which sticks out towards the UAV.
  EXPECT_GE(det.segments().size(), 4u);
  EXPECT_TRUE(det.candidates().empty());
}

// A window at the corner of a room, its jamb flush with the room's side wall: from
// outside the range grows gradually from the jamb along the side wall, so SEF finds no
// jump there and the edge must come from an IEPF corner (thesis 3.2.1, Fig. 3.4).
TEST(IterativeEndPointFit, WindowBesidePerpendicularWallFoundAsCorner) {
  std::vector<PlanarSegment> scene;
  AddWall(&scene, {5, -6}, {5, 6}, {{6.0, 8.0}});  // facade, window y in [0, 2]
  AddWall(&scene, {5, 2}, {9, 2});                 // room side wall flush with the left jamb
  AddWall(&scene, {9, 2}, {9, -6});                // room back wall
  LidarWindowDetector det;
  ASSERT_TRUE(det.ProcessScan(synthetic::CastPlanarScan(scene, Pose{}, PlanarScannerModel::Sensitivity())));
  EdgeCandidate left, right;
  EXPECT_LT(NearestCandidate(det.candidates(), {5, 2}, &left), 0.04);
  EXPECT_EQ(left.kind, EdgeKind::kCorner);
  EXPECT_LT(NearestCandidate(det.candidates(), {5, 0}, &right), 0.02);
  EXPECT_EQ(right.kind, EdgeKind::kStartEdge);
  EXPECT_GT(left.segment_beams, 8);
}

TEST(IterativeEndPointFit, StraightWallIsNotSplit) {
  std::vector<PlanarSegment> scene;
  AddWall(&scene, {4, -5}, {4, 5});
  LidarWindowDetector det;
  ASSERT_TRUE(det.ProcessScan(synthetic::CastPlanarScan(scene, Pose{}, PlanarScannerModel::Sensitivity())));
  EXPECT_EQ(det.segments().size(), 1u);
  for (const auto& e : det.candidates()) EXPECT_NE(e.kind, EdgeKind::kCorner);
}

}  // namespace
}  // namespace uavm
