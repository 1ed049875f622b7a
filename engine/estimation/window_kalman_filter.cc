// window_kalman_filter.cc — Predict and selection-matrix update of the window LKF.
#include "engine/estimation/window_kalman_filter.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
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

namespace {

// The update for exactly M measured rows: fixed-size Eigen types are unrolled and stay
// on the stack, where Eigen's dynamic-size solvers would run their blocked kernels.
template <int M>
bool UpdateRows(const PartialMeasurement& z, WindowState* x, WindowCovariance* p) {
  Eigen::Matrix<double, M, 1> y;
  Eigen::Matrix<double, M, M> s;
  Eigen::Matrix<double, 6, M> pht;  // P H^T: the columns of P of the measured states
  for (int i = 0; i < M; ++i) {
    const int si = z.state[i];
    y[i] = z.value[i] - (*x)[si];
    if (si == kPhi) y[i] = WrapAngle(y[i]);
    pht.col(i) = p->col(si);
  }
  for (int i = 0; i < M; ++i) {
    for (int j = 0; j < M; ++j) s(i, j) = (*p)(z.state[i], z.state[j]);
    s(i, i) += z.variance[i];
  }
  const Eigen::LLT<Eigen::Matrix<double, M, M>> llt(s);
  if (llt.info() != Eigen::Success) return false;  // S must be positive definite
  Eigen::Matrix<double, 6, M> k;                    // K = P H^T S^-1
  if constexpr (M <= 4) {
    k.noalias() = pht * s.inverse();  // closed form for small fixed sizes
  } else {
    k = llt.solve(pht.transpose()).transpose();
  }
  const WindowState x_new = *x + k * y;
  // P - K S K^T = P - K (P H^T)^T, symmetrised: every row observes a state directly, so
  // S is far from singular and the short form keeps P positive definite; a non-positive
  // variance is still refused below.
  WindowCovariance p_new = *p;
  p_new.noalias() -= k * pht.transpose();
  p_new = (0.5 * (p_new + p_new.transpose())).eval();
  if ((p_new.diagonal().array() <= 0.0).any()) return false;
  if (!x_new.allFinite() || !p_new.allFinite()) return false;
  *x = x_new;
  (*x)[kPhi] = WrapAngle((*x)[kPhi]);
  *p = p_new;
  return true;
}

}  // namespace

bool WindowKalmanFilter::Update(const PartialMeasurement& z) {
  if (z.rows == 0) return true;
  if (!z.AllFinite()) return false;
  switch (z.rows) {
    case 1: return UpdateRows<1>(z, &x_, &p_);
    case 2: return UpdateRows<2>(z, &x_, &p_);
    case 3: return UpdateRows<3>(z, &x_, &p_);
    case 4: return UpdateRows<4>(z, &x_, &p_);
    case 5: return UpdateRows<5>(z, &x_, &p_);
    case 6: return UpdateRows<6>(z, &x_, &p_);
    case 7: return UpdateRows<7>(z, &x_, &p_);
    case 8: return UpdateRows<8>(z, &x_, &p_);
    case 9: return UpdateRows<9>(z, &x_, &p_);
    case 10: return UpdateRows<10>(z, &x_, &p_);
    default: return false;
  }
}

}  // namespace uavm
