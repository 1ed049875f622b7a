// noisy_scan_test.cc — The LiDAR detector on scans with about as many edges as beams
// (issue 10, found while making uavm_fuzz_lidar_detector fast: docs/fuzzing.md). Every
// edge used to search every final segment, and Alg. 4 tried every pair of candidates and
// walked every gap to its end: one scan of 16 384 beams alternating between two ranges took
// 1.6–1.8 s. The lookups and the shortcuts must give exactly what the searches gave; the
// time itself is a benchmark's business (BM_LidarDetectionNoisyScan).
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "drivers/synthetic/planar_scene.h"
#include "engine/common/angles.h"
#include "engine/perception/edge_candidates.h"
#include "engine/perception/lidar_window_detector.h"

namespace uavm {
namespace {

// What AssignSegmentLengths, RefineCorners and IterativeEndPointFit searched for before
// LeafIndex, written as those searches were.
struct Searched {
  int ends = 0, longest = -1, starting = -1, ending = -1;
};
Searched Search(const std::vector<ScanSegment>& leaves, int n, int beam) {
  Searched r;
  int longest = 0;
  for (int i = 0; i < static_cast<int>(leaves.size()); ++i) {
    const ScanSegment& s = leaves[i];
    r.ends += (s.first == beam) + (s.last(n) == beam);
    if ((s.first == beam || s.last(n) == beam) && s.count > longest) {
      longest = s.count;
      r.longest = i;
    }
    if (s.last(n) == beam) r.ending = i;
    if (s.first == beam) r.starting = i;
  }
  return r;
}

TEST(NoisyScans, LeafIndexFindsWhatASearchOfEverySegmentFound) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 200);
    std::vector<ScanSegment> leaves;
    const int count = static_cast<int>(rng() % 40);
    for (int i = 0; i < count; ++i) {
      // Segments that wrap round the array end, one-beam ones, equally long ones, the same
      // end shared by several.
      const int first = static_cast<int>(rng() % n);
      const int beams = 1 + static_cast<int>(rng() % std::min(n, 12));
      leaves.push_back({first, beams});
    }
    LeafIndex index;
    index.Build(leaves, n);
    for (int b = 0; b < n; ++b) {
      const Searched s = Search(leaves, n, b);
      ASSERT_EQ(index.ends[b], s.ends) << "trial " << trial << " beam " << b;
      ASSERT_EQ(index.longest[b], s.longest) << "trial " << trial << " beam " << b;
      ASSERT_EQ(index.starting[b], s.starting) << "trial " << trial << " beam " << b;
      ASSERT_EQ(index.ending[b], s.ending) << "trial " << trial << " beam " << b;
    }
  }
}

// A scan of 16 384 beams (ScanLimits::max_beams) alternating between 5 m and 6 m every
// `run` beams: every jump is an edge.
LaserScan Alternating(int run) {
  LaserScan scan;
  const int n = 16384;
  scan.angle_min = -kPi;
  scan.angle_increment = kTwoPi / n;
  scan.ranges.resize(n);
  for (int i = 0; i < n; ++i) scan.ranges[i] = (i / run) % 2 ? 5.0 : 6.0;
  return scan;
}

TEST(NoisyScans, EveryCandidateGetsTheLongestSegmentEndingAtIt) {
  for (int run : {1, 3, 8}) {
    LidarWindowDetector det;
    ASSERT_TRUE(det.ProcessScan(Alternating(run)));
    const int n = det.scan().size();
    ASSERT_GT(det.candidates().size(), 16384u / (4u * static_cast<unsigned>(run)));
    for (const EdgeCandidate& e : det.candidates()) {
      if (e.kind == EdgeKind::kCorner) continue;  // RefineCorners may move a corner's beam
      const Searched s = Search(det.segments(), n, e.beam);
      ASSERT_EQ(e.segment_beams, s.longest < 0 ? 0 : det.segments()[s.longest].count) << "beam " << e.beam;
    }
  }
}

// A facade with one 2 m window seen from 6 m, and the beams that miss the facade replaced
// by noise: the window is still found, and only once, among the thousands of pairs most
// of which the shortcuts (pairs without a long wall, gaps cut short) drop.
TEST(NoisyScans, AWindowAmongNoiseIsStillFound) {
  using synthetic::AddWall;
  std::vector<synthetic::PlanarSegment> scene;
  AddWall(&scene, {0, -3}, {0, 3}, {{2.0, 4.0, false}});
  AddWall(&scene, {5, -3}, {5, 3});
  Pose uav;
  uav.position = {-6.0, 0.0, 2.5};
  const synthetic::PlanarScannerModel model = synthetic::PlanarScannerModel::Sensitivity();
  LaserScan scan = synthetic::CastPlanarScan(scene, uav, model);
  std::mt19937_64 rng(3);
  int noisy = 0;
  for (int i = 0; i < static_cast<int>(scan.ranges.size()); ++i) {
    const double bearing = scan.angle_min + scan.angle_increment * i;
    if (std::abs(AngleDifference(bearing, 0.0)) < DegToRad(40.0)) continue;  // the facade
    scan.ranges[i] = 1.0 + static_cast<double>(rng() % 2000) * 1e-3 * (i % 2 ? 1.0 : 3.0);
    ++noisy;
  }
  ASSERT_GT(noisy, 800);
  LidarWindowDetector det;
  ASSERT_TRUE(det.ProcessScan(scan));
  EXPECT_GT(det.candidates().size(), 200u);
  LidarScanContext ctx;
  ctx.uav = uav;
  ctx.black_invisible = true;
  std::vector<LidarWindowDetection> out;
  det.DetectStandalone({{2.0, 2.0, 2.5}}, ctx, &out);
  int at_window = 0;
  for (const LidarWindowDetection& d : out) {
    const Eigen::Vector2d c = 0.5 * (d.e1 + d.e2);
    if (std::abs(c.x()) < 0.1 && std::abs(c.y()) < 0.1) {
      ++at_window;
      EXPECT_NEAR((d.e1 - d.e2).norm(), 2.0, 0.05);
    }
  }
  EXPECT_EQ(at_window, 1);
}

}  // namespace
}  // namespace uavm
