// tick_clock.cc — Absolute-deadline sleeping (see tick_clock.h).
#include "runtime/tick_clock.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <ctime>

namespace uavm::runtime {

double TickClock::MonotonicNow() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

namespace {
void SleepUntilMonotonic(double t) {
  if (!std::isfinite(t) || t < 0 || t > 1e12) return;  // no time to sleep to
  timespec ts;
  ts.tv_sec = static_cast<time_t>(std::floor(t));
  ts.tv_nsec = static_cast<long>((t - std::floor(t)) * 1e9);
  // Again only when a signal interrupted the sleep: any other error must not spin here.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}
}  // namespace

double TickClock::Step(double period_s, double speed) {
  // A period or speed that is no number, or absurd, is clamped: the schedule below divides
  // by the step and counts missed deadlines in an int.
  if (!std::isfinite(period_s) || period_s <= 0) period_s = 0.02;
  if (!std::isfinite(speed) || speed <= 0) speed = 1.0;
  return std::clamp(period_s / speed, 1e-6, 3600.0);
}

TickClock::TickClock(double period_s, double speed, Now now, SleepUntil sleep_until)
    : step_(Step(period_s, speed)),
      now_(now ? std::move(now) : Now(MonotonicNow)),
      sleep_until_(sleep_until ? std::move(sleep_until) : SleepUntil(SleepUntilMonotonic)),
      start_(now_()) {}

int TickClock::WaitNext() {
  ++k_;
  double deadline = start_ + static_cast<double>(k_) * step_;
  const double now = now_();
  int missed = 0;
  if (now > deadline + step_) {
    // Deadlines k .. k + missed - 1 all passed: the next one still ahead is taken. (Late
    // by less than a period, the tick runs at once and the schedule holds.)
    missed = static_cast<int>(std::min(std::ceil((now - deadline) / step_), 1e9));
    k_ += missed;
    missed_ += missed;
    deadline = start_ + static_cast<double>(k_) * step_;
  }
  if (deadline > now) sleep_until_(deadline);
  return missed;
}

}  // namespace uavm::runtime
