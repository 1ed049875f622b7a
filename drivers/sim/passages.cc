// passages.cc — Window passages from the true path (see passages.h).
#include "drivers/sim/passages.h"

#include <algorithm>
#include <cmath>

namespace uavm::sim {

namespace {
double Side(const WorldWindow& w, const Eigen::Vector3d& p) {
  return Eigen::Vector3d(std::cos(w.geometry.yaw), std::sin(w.geometry.yaw), 0.0).dot(p - w.geometry.center);
}
}  // namespace

PassageCounter::PassageCounter(const Simulator& s) {
  for (const WorldWindow& w : s.windows()) side_.push_back(Side(w, s.truth().position));
}

const WorldWindow* PassageCounter::Update(const Simulator& s) {
  const Eigen::Vector3d p = s.truth().position;
  const WorldWindow* passed = nullptr;
  for (std::size_t k = 0; k < side_.size(); ++k) {
    const WorldWindow& w = s.windows()[k];
    const double now = Side(w, p);
    if (w.state == OpeningState::kOpen && now * side_[k] < 0.0 &&
        ApertureDistance(w, p) < 0.5 * std::min(w.geometry.width, w.geometry.height)) {
      ++count_;
      passed = &w;
    }
    side_[k] = now;
  }
  return passed;
}

}  // namespace uavm::sim
