// truth_scorer_test.cc — What the scorer counts as a SAFE estimate in an open window.
#include "programs/truth_scorer.h"

#include <gtest/gtest.h>

namespace uavm::programs {
namespace {

// Generated obstacle_behind 37: a 2.58 m open window, a cabinet behind 1.1 m of it. The
// detector reports the free part (CheckOpening), ~1.45 m wide, centred 0.57 m off the
// window's centre: in the window, yet scored by the distance to its centre it was a false
// SAFE estimate.
TEST(TruthScorer, APassablePartOfAnOpenWindowIsInIt) {
  sim::WorldWindow w;
  w.geometry.center = {0, 0, 1.7};
  w.geometry.yaw = 0.0;  // normal +x, the wall along y
  w.geometry.width = 2.58;
  w.geometry.height = 1.67;
  w.thickness = 0.15;
  const Eigen::Vector3d part(0.05, 0.57, 1.7);
  EXPECT_GT(sim::ApertureDistance(w, part), TruthScorer::kFalseSafeDistance);  // by its centre: false
  EXPECT_TRUE(TruthScorer::PassablePartOf(w, part, 1.45));
  EXPECT_TRUE(TruthScorer::PassablePartOf(w, part, 1.45 + 2 * 0.09));  // edges 0.09 m past the jambs
  EXPECT_FALSE(TruthScorer::PassablePartOf(w, part, 2.0));              // reaches 0.42 m into the wall
  EXPECT_FALSE(TruthScorer::PassablePartOf(w, {0.8, 0.57, 1.7}, 1.45));  // 0.73 m off the wall: the cabinet
  EXPECT_FALSE(TruthScorer::PassablePartOf(w, {0.0, 0.57, 2.3}, 1.45));  // at another altitude
  EXPECT_FALSE(TruthScorer::PassablePartOf(w, {0.0, 2.0, 1.7}, 1.3));    // beside the window
}

// Generated windy 20: a 1.95 m high open window (1.03-2.98 m) and a 1.48 m high a-priori
// window whose opening overlaps its lower part; the estimate is the band common to both,
// 1.03-1.95 m, centred 0.52 m below the window's centre. Within the opening, it is in it;
// a band reaching beyond the sill or the lintel, or off the wall, is not.
TEST(TruthScorer, ABandOfAnOpenWindowsHeightIsInIt) {
  sim::WorldWindow w;
  w.geometry.center = {0, 0, 2.0071};
  w.geometry.yaw = 0.0;
  w.geometry.width = 1.857;
  w.geometry.height = 1.9525;
  w.thickness = 0.35;
  const Eigen::Vector3d band(-0.3, 0.2, 1.49);
  EXPECT_GT(sim::ApertureDistance(w, band), TruthScorer::kFalseSafeDistance);  // by its centre: false
  EXPECT_LE(TruthScorer::BandDistance(w, band, 0.92), TruthScorer::kFalseSafeDistance);
  EXPECT_GT(TruthScorer::BandDistance(w, band, 1.2), 1e9);  // reaches 0.18 m below the sill
  EXPECT_GT(TruthScorer::BandDistance(w, {-0.3, 0.2, 0.9}, 0.5), 1e9);  // below the window
  EXPECT_GT(TruthScorer::BandDistance(w, {-1.2, 0.2, 1.49}, 0.92), TruthScorer::kFalseSafeDistance);  // off the wall
}

}  // namespace
}  // namespace uavm::programs
