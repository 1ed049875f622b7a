// window_kalman_filter_test.cc — The per-window LKF: selection updates, angle wrapping, refusal.
#include "engine/estimation/window_kalman_filter.h"

#include <gtest/gtest.h>

#include "engine/common/angles.h"

namespace uavm {
namespace {

WindowKalmanFilter Initialised() {
  WindowKalmanFilter f;
  WindowState x0;
  x0 << 1.0, 2.0, 3.0, 0.5, 2.0, 1.5;
  f.Initialize(x0, WindowCovariance::Identity());
  return f;
}

TEST(WindowKalmanFilter, PredictAddsProcessNoiseOnly) {
  WindowKalmanFilter f = Initialised();
  WindowState q = WindowState::Constant(0.01);
  f.Predict(q);
  EXPECT_NEAR(f.P()(0, 0), 1.01, 1e-12);
  EXPECT_NEAR(f.x()[0], 1.0, 1e-12);  // F = I
}

TEST(WindowKalmanFilter, UpdateMovesOnlyMeasuredStatesOfADiagonalPrior) {
  WindowKalmanFilter f = Initialised();
  PartialMeasurement z;
  z.Add(kCx, 1.5, 1.0);
  z.Add(kWidth, 2.4, 1.0);
  ASSERT_TRUE(f.Update(z));
  EXPECT_NEAR(f.x()[kCx], 1.25, 1e-12);  // equal variances: half way
  EXPECT_NEAR(f.x()[kWidth], 2.2, 1e-12);
  EXPECT_DOUBLE_EQ(f.x()[kCy], 2.0);
  EXPECT_DOUBLE_EQ(f.x()[kCz], 3.0);
  EXPECT_DOUBLE_EQ(f.x()[kPhi], 0.5);
  EXPECT_DOUBLE_EQ(f.x()[kHeight], 1.5);
  EXPECT_NEAR(f.P()(kCx, kCx), 0.5, 1e-12);
  EXPECT_NEAR(f.P()(kCy, kCy), 1.0, 1e-12);
  EXPECT_TRUE(f.P().isApprox(f.P().transpose()));
}

TEST(WindowKalmanFilter, StackedUpdateEqualsSequentialForIndependentRows) {
  // Eq. 3.43-3.45: stacking depth and LiDAR rows is the same as applying them in turn
  // when R is diagonal.
  WindowKalmanFilter a = Initialised(), b = Initialised();
  PartialMeasurement depth, lidar, both;
  for (int i = 0; i < 6; ++i) depth.Add(i, a.x()[i] + 0.3, 0.05);
  lidar.Add(kCx, 0.9, 0.0025);
  lidar.Add(kCy, 2.1, 0.0025);
  lidar.Add(kPhi, 0.45, 0.0025);
  lidar.Add(kWidth, 1.95, 0.0025);
  both = depth;
  ASSERT_TRUE(both.Append(lidar));
  EXPECT_EQ(both.rows, 10);
  ASSERT_TRUE(a.Update(both));
  ASSERT_TRUE(b.Update(depth));
  ASSERT_TRUE(b.Update(lidar));
  EXPECT_LT((a.x() - b.x()).norm(), 1e-9);
  EXPECT_LT((a.P() - b.P()).norm(), 1e-9);
}

TEST(WindowKalmanFilter, YawInnovationIsWrapped) {
  WindowKalmanFilter f;
  WindowState x0 = WindowState::Zero();
  x0[kPhi] = kPi - 0.02;
  f.Initialize(x0, WindowCovariance::Identity());
  for (int i = 0; i < 50; ++i) {
    PartialMeasurement z;
    z.Add(kPhi, -kPi + 0.02, 0.01);  // 0.04 rad away across the seam, not 2 pi - 0.04
    ASSERT_TRUE(f.Update(z));
    EXPECT_GT(std::abs(f.x()[kPhi]), kPi - 0.05) << i;  // never swings through 0
  }
  EXPECT_LT(std::abs(AngleDifference(f.x()[kPhi], -kPi + 0.02)), 0.005);
}

TEST(WindowKalmanFilter, RefusesNonFiniteMeasurements) {
  WindowKalmanFilter f = Initialised();
  const WindowState before = f.x();
  PartialMeasurement z;
  z.Add(kCx, std::nan(""), 0.1);
  EXPECT_FALSE(f.Update(z));
  PartialMeasurement neg;
  neg.Add(kCx, 1.0, -0.1);
  EXPECT_FALSE(f.Update(neg));
  EXPECT_EQ(f.x(), before);
  PartialMeasurement full;
  for (int i = 0; i < PartialMeasurement::kMaxRows; ++i) EXPECT_TRUE(full.Add(0, 0.0, 1.0));
  EXPECT_FALSE(full.Add(0, 0.0, 1.0));
}

}  // namespace
}  // namespace uavm
