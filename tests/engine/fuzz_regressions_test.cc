// fuzz_regressions_test.cc — Engine crashes the long fuzz runs found (docs/fuzzing.md,
// "Long runs to 10^6"), each as the input that reached it.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "engine/perception/depth_window_detector.h"
#include "engine/planning/trajectory.h"

namespace uavm {
namespace {

// uavm_fuzz_depth_detector, after 9 969 executions (a UBSan report): a frame wider than
// the working width and fewer rows high than the downsampling block (1280 x 5 at the
// working width 160: blocks of 8) has no row at working resolution. The detector read
// the first frame's empty column table at index 159: a null pointer's offset, a
// segmentation fault in a release build. Such a frame is accepted and finds nothing.
TEST(FuzzRegressions, AFrameWithNoRowAtWorkingResolutionFindsNothing) {
  for (const int height : {1, 5, 7}) {
    DepthWindowDetector detector;  // a fresh one: its tables empty, as on the first frame
    DepthImage image;
    image.width = 1280;
    image.height = height;
    image.depth.assign(static_cast<std::size_t>(image.width) * height, 3.0f);
    const CameraIntrinsics k = CameraIntrinsics::FromFov(image.width, image.height, 1.5);
    std::vector<DepthWindowDetection> out(3);
    EXPECT_TRUE(detector.Detect(image, k, CameraPose{}, &out)) << "height " << height;
    EXPECT_TRUE(out.empty()) << "height " << height;
  }
  // And after a frame that filled the tables, then the flat one, then a normal one again.
  DepthWindowDetector detector;
  for (const int height : {720, 4, 720}) {
    DepthImage image;
    image.width = 1280;
    image.height = height;
    image.depth.assign(static_cast<std::size_t>(image.width) * height, 3.0f);
    std::vector<DepthWindowDetection> out;
    EXPECT_TRUE(detector.Detect(image, CameraIntrinsics::FromFov(1280, height, 1.5), CameraPose{}, &out));
    EXPECT_TRUE(out.empty()) << "a flat wall has no window";
  }
}

}  // namespace
}  // namespace uavm

namespace uavm {
namespace {

// uavm_fuzz_mission_host, after 486 431 executions (a UBSan report):
// cmd:line({x = ctx.pose.x + 1.1e114, ...}) made SampleLineTrajectory count 1e114 steps
// as an int (undefined behaviour; any count in practice). Now the count is capped at
// max_points first: the line is cut there, as every long line is.
TEST(FuzzRegressions, ALineToAGoalFarBeyondAnIntOfStepsIsCut) {
  TrajectoryReference out;
  LineTrajectoryParams p;
  ASSERT_TRUE(SampleLineTrajectory({0, 0, 1.5}, {1.1e114, 0, 1.5}, HeadingRule::Fixed(0.0), p, &out));
  EXPECT_EQ(out.size, std::clamp(p.max_points, 1, TrajectoryReference::kMaxPoints));
  EXPECT_NEAR(out.points[1].x - out.points[0].x, p.v_des * p.dt, 1e-9);
}

}  // namespace
}  // namespace uavm
