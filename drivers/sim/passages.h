// passages.h — Counting the UAV's passages through open windows, from the truth.
//
// A passage is the UAV's centre crossing an open window's plane within half the window's
// smaller side of its centre: a flight through it, not past its edge or through a wall.
#pragma once

#include <string>
#include <vector>

#include "drivers/sim/simulator.h"

namespace uavm::sim {

class PassageCounter {
 public:
  explicit PassageCounter(const Simulator& simulator);
  // After each physics step: the window passed through in this step, or null.
  const WorldWindow* Update(const Simulator& simulator);
  int count() const { return count_; }

 private:
  std::vector<double> side_;  // signed distance to each window's plane at the last step
  int count_ = 0;
};

}  // namespace uavm::sim
