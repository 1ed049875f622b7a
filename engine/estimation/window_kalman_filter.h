// window_kalman_filter.h — The linear Kalman filter of one window (thesis 3.3.1-3.3.2).
//
// State x = [c_x, c_y, c_z, phi, w, h] (eq. 3.25), static model F = I, G = 0 (eq. 3.26),
// diagonal Q (eq. 3.27). Every measurement observes a subset of the states directly, so
// H is a selection matrix whose rows are built per update: a full depth detection is
// H = I (eq. 3.31), a partial one drops rows, LiDAR is eq. 3.41, both stacked is the
// 10x6 matrix of eq. 3.44. Fixed-capacity Eigen types keep updates off the heap.
#pragma once

#include <Eigen/Core>
#include <array>

namespace uavm {

using WindowState = Eigen::Matrix<double, 6, 1>;
using WindowCovariance = Eigen::Matrix<double, 6, 6>;

enum WindowStateIndex : int { kCx = 0, kCy = 1, kCz = 2, kPhi = 3, kWidth = 4, kHeight = 5 };

// Rows of z = H x + v with H a selection: which state each row measures, its value and
// its variance (the diagonal of R).
struct PartialMeasurement {
  static constexpr int kMaxRows = 10;
  int rows = 0;
  std::array<int, kMaxRows> state{};
  std::array<double, kMaxRows> value{};
  std::array<double, kMaxRows> variance{};

  // Adds a row; ignored (returns false) when full.
  bool Add(int state_index, double v, double var);
  bool Has(int state_index) const;
  double Get(int state_index) const;  // NaN when absent
  bool Append(const PartialMeasurement& other);
  bool AllFinite() const;
};

class WindowKalmanFilter {
 public:
  void Initialize(const WindowState& x0, const WindowCovariance& p0);
  // Eq. 3.18-3.19 with F = I, G = 0.
  void Predict(const WindowState& q_diagonal);
  // Eq. 3.20-3.24; phi innovations are wrapped to (-pi, pi]. Returns false and leaves
  // the filter unchanged if the update is not finite, S is not positive definite, or a
  // variance would not stay positive.
  bool Update(const PartialMeasurement& z);
  // Sets a state no measurement has observed, its variance untouched: the altitude and
  // height a LiDAR-only estimate takes from the a-priori windows.
  void Assign(int state_index, double value) { x_[state_index] = value; }

  const WindowState& x() const { return x_; }
  const WindowCovariance& P() const { return p_; }

 private:
  WindowState x_ = WindowState::Zero();
  WindowCovariance p_ = WindowCovariance::Identity();
};

}  // namespace uavm
