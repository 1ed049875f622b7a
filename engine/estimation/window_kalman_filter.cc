// window_kalman_filter.cc — Predict and selection-matrix update of the window LKF.
#include "engine/estimation/window_kalman_filter.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "engine/common/angles.h"

namespace uavm {

bool PartialMeasurement::Add(int state_index, double v, double var) {
  if (rows >= kMaxRows) return false;
  state[rows] = state_index;
  value[rows] = v;
  variance[rows] = var;
  ++rows;
  return true;
}

bool PartialMeasurement::Has(int state_index) const {
  for (int i = 0; i < rows; ++i)
    if (state[i] == state_index) return true;
  return false;
}

double PartialMeasurement::Get(int state_index) const {
  for (int i = 0; i < rows; ++i)
    if (state[i] == state_index) return value[i];
  return std::numeric_limits<double>::quiet_NaN();
}

bool PartialMeasurement::Append(const PartialMeasurement& other) {
  if (rows + other.rows > kMaxRows) return false;
  for (int i = 0; i < other.rows; ++i) Add(other.state[i], other.value[i], other.variance[i]);
  return true;
}

bool PartialMeasurement::AllFinite() const {
  for (int i = 0; i < rows; ++i)
    if (!std::isfinite(value[i]) || !std::isfinite(variance[i]) || variance[i] <= 0.0) return false;
  return true;
}

void WindowKalmanFilter::Initialize(const WindowState& x0, const WindowCovariance& p0) {
  x_ = x0;
  x_[kPhi] = WrapAngle(x_[kPhi]);
  p_ = p0;
}

void WindowKalmanFilter::Predict(const WindowState& q_diagonal) { p_.diagonal() += q_diagonal; }

bool WindowKalmanFilter::Update(const PartialMeasurement& z) {
  const int m = z.rows;
  if (m == 0) return true;
  if (!z.AllFinite()) return false;
  using MatM = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, PartialMeasurement::kMaxRows,
                             PartialMeasurement::kMaxRows>;
  using VecM = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, PartialMeasurement::kMaxRows, 1>;
  using MatK = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, PartialMeasurement::kMaxRows>;

  VecM y(m);
  MatM s(m, m);
  MatK pht(6, m);  // P H^T: the columns of P selected by the measured states
  for (int i = 0; i < m; ++i) {
    const int si = z.state[i];
    y[i] = z.value[i] - x_[si];
    if (si == kPhi) y[i] = WrapAngle(y[i]);
    pht.col(i) = p_.col(si);
  }
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) s(i, j) = p_(z.state[i], z.state[j]);
    s(i, i) += z.variance[i];
  }
  Eigen::LLT<MatM> llt(s);
  if (llt.info() != Eigen::Success) return false;
  const MatK k = llt.solve(pht.transpose()).transpose();  // K = P H^T S^-1 (S symmetric)

  WindowState x_new = x_ + k * y;
  // Joseph form (I - KH) P (I - KH)^T + K R K^T keeps P symmetric positive definite.
  WindowCovariance i_kh = WindowCovariance::Identity();
  for (int i = 0; i < m; ++i) i_kh.col(z.state[i]) -= k.col(i);
  WindowCovariance p_new = i_kh * p_ * i_kh.transpose();
  for (int i = 0; i < m; ++i) p_new += z.variance[i] * k.col(i) * k.col(i).transpose();
  p_new = 0.5 * (p_new + p_new.transpose());
  if (!x_new.allFinite() || !p_new.allFinite()) return false;
  x_new[kPhi] = WrapAngle(x_new[kPhi]);
  x_ = x_new;
  p_ = p_new;
  return true;
}

}  // namespace uavm
