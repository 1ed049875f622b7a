// tick_clock.h — Drift-free pacing of the engine's ticks on a monotonic clock.
//
// Tick k is due at start + k * period / speed: deadlines are computed from the start, not
// from when the previous tick ended, so the rate does not drift however long ticks take.
// A tick that ends after the next deadline has passed is an overrun: the schedule then
// skips the deadlines already missed (it does not burst to catch up: a tracker fed ten
// references in a millisecond is worse off than one fed them late) and counts them.
#pragma once

#include <cstdint>
#include <functional>

namespace uavm::runtime {

class TickClock {
 public:
  // `now` returns monotonic seconds; `sleep_until` sleeps to an absolute monotonic time.
  // Both default to CLOCK_MONOTONIC and clock_nanosleep(TIMER_ABSTIME); tests inject fakes.
  using Now = std::function<double()>;
  using SleepUntil = std::function<void(double)>;
  explicit TickClock(double period_s, double speed = 1.0, Now now = {}, SleepUntil sleep_until = {});

  // Waits until the next tick is due. Returns the number of deadlines that were missed
  // since the previous call (0 when on time).
  int WaitNext();
  std::int64_t ticks() const { return k_; }
  std::int64_t missed() const { return missed_; }
  double next_deadline() const { return start_ + static_cast<double>(k_ + 1) * step_; }

  static double MonotonicNow();
  // The step between deadlines [s]: period / speed, with a period or speed that is not a
  // positive number taken as 20 ms or 1, and the result clamped to [1 us, 1 h].
  static double Step(double period_s, double speed);

 private:
  double step_;
  Now now_;
  SleepUntil sleep_until_;
  double start_;
  std::int64_t k_ = 0, missed_ = 0;
};

}  // namespace uavm::runtime
