// median_filter.cc — Sliding-window median over a fixed ring buffer.
#include "engine/estimation/median_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uavm {

MedianFilter::MedianFilter(int k, double delta_max)
    : k_(std::clamp(k, 1, kMaxWindow)), delta_max_(delta_max) {}

double MedianFilter::median() const {
  if (count_ == 0) return std::numeric_limits<double>::quiet_NaN();
  std::array<double, kMaxWindow> tmp;
  std::copy(ring_.begin(), ring_.begin() + count_, tmp.begin());
  const int mid = count_ / 2;
  std::nth_element(tmp.begin(), tmp.begin() + mid, tmp.begin() + count_);
  double m = tmp[mid];
  if (count_ % 2 == 0) {
    const double lower = *std::max_element(tmp.begin(), tmp.begin() + mid);
    m = 0.5 * (m + lower);
  }
  return m;
}

bool MedianFilter::Check(double v, bool when_filling) {
  bool valid = when_filling;
  if (full()) valid = std::abs(v - median()) <= delta_max_;  // eq. 4.29
  ring_[head_] = v;
  head_ = (head_ + 1) % k_;
  if (count_ < k_) ++count_;
  return valid;
}

void MedianFilter::Reset() {
  head_ = 0;
  count_ = 0;
}

}  // namespace uavm
