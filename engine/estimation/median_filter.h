// median_filter.h — A sliding-window median test for abrupt changes (thesis 4.3.1).
//
// Keeps the last k values; a new value is "valid" when it lies within delta_max of the
// median of the window (eq. 4.29). Every value enters the window, valid or not, so the
// median follows a real change after k/2 samples. Fixed capacity, no allocation.
#pragma once

#include <array>

namespace uavm {

class MedianFilter {
 public:
  static constexpr int kMaxWindow = 101;

  // k is clamped to [1, kMaxWindow].
  MedianFilter(int k = 5, double delta_max = 0.1);

  // Tests v against the current window, then adds it. A filter whose window is not yet
  // full reports `when_filling` (the caller decides what "no evidence yet" means).
  bool Check(double v, bool when_filling);

  bool full() const { return count_ == k_; }
  double median() const;  // NaN while empty
  void Reset();
  int k() const { return k_; }
  double delta_max() const { return delta_max_; }

 private:
  int k_;
  double delta_max_;
  std::array<double, kMaxWindow> ring_{};
  int head_ = 0;
  int count_ = 0;
};

}  // namespace uavm
