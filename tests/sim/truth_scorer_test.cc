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

}  // namespace
}  // namespace uavm::programs
