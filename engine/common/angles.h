// angles.h — Angle arithmetic on the circle: wrapping and differences.
//
// Every yaw and bearing in uavm lives in (-pi, pi]. Kalman innovations of an angle
// must be wrapped too, otherwise an estimate near +-pi jumps by 2*pi.
#pragma once

#include <cmath>

namespace uavm {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;

// Wraps an angle into (-pi, pi]. Non-finite input comes back unchanged so that callers
// can still detect it.
inline double WrapAngle(double a) {
  if (!std::isfinite(a)) return a;
  a = std::fmod(a, kTwoPi);      // (-2pi, 2pi)
  if (a <= -kPi) a += kTwoPi;
  if (a > kPi) a -= kTwoPi;
  return a;
}

// The signed smallest rotation that takes `from` to `to`, in (-pi, pi].
inline double AngleDifference(double to, double from) { return WrapAngle(to - from); }

inline double DegToRad(double deg) { return deg * kPi / 180.0; }
inline double RadToDeg(double rad) { return rad * 180.0 / kPi; }

}  // namespace uavm
