// fuzz_input.h — Shared helpers of the fuzz targets: numbers drawn from the input that are
// mostly plausible (so the fuzzer reaches deep code) and sometimes hostile (NaN, inf,
// huge, negative), and the invariant check that turns a violation into a crash libFuzzer
// reports.
#pragma once

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <limits>

namespace uavm::fuzz {

inline void Check(bool ok) {
  if (!ok) __builtin_trap();
}

// A value in [lo, hi] most of the time; one time in eight any double, or NaN / +-inf.
inline double Number(FuzzedDataProvider& in, double lo, double hi) {
  const unsigned char how = in.ConsumeIntegral<unsigned char>();
  switch (how & 7u) {
    case 0:
      switch ((how >> 3) & 3u) {
        case 0: return std::numeric_limits<double>::quiet_NaN();
        case 1: return std::numeric_limits<double>::infinity();
        case 2: return -std::numeric_limits<double>::infinity();
        default: return in.ConsumeFloatingPoint<double>();
      }
    default:
      return in.ConsumeFloatingPointInRange<double>(lo, hi);
  }
}

// A value in [lo, hi] always (for what the engine has validated before it gets here).
inline double Finite(FuzzedDataProvider& in, double lo, double hi) {
  return in.ConsumeFloatingPointInRange<double>(lo, hi);
}

}  // namespace uavm::fuzz
