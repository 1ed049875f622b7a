// altitude_filter.cc — Algorithm 5 and the inside/outside switching of the altitude filter.
#include "engine/estimation/altitude_filter.h"

#include <cmath>
#include <limits>

namespace uavm {

AltitudeFilter::AltitudeFilter(const AltitudeFilterParams& params)
    : params_(params),
      edge_(params.k_edge, params.delta_edge),
      stable_(params.k_stable, params.delta_stable),
      upper_(params.k_upper, params.delta_upper),
      r_out_(std::numeric_limits<double>::quiet_NaN()),
      r_low_last_(std::numeric_limits<double>::quiet_NaN()) {}

void AltitudeFilter::SetInside(bool inside) {
  if (inside == inside_) return;
  inside_ = inside;
  if (!inside && using_upper_) {
    // Thesis 4.3.3: after leaving, the offsets start from the last output computed inside.
    using_upper_ = false;
    reanchor_pending_ = true;
  }
  exit_decay_ = !inside && params_.exit_offset_decay > 0.0;
}

void AltitudeFilter::Reanchor(double r) {
  altitude_offset_ = r_out_ - r;
  stable_offset_ = altitude_offset_;
  r_stable_ = r;
  r_prev_ = r;  // the jump to r is already in the offset; the edge filter must not add it again
  ++stats_.reanchors;
}

double AltitudeFilter::LowerPath(double r) {
  // Alg. 5 flags an edge against the edge window's median. A step from the previous
  // reading larger than delta_step is an edge too, even where the median agrees: with the
  // UAV straddling a sill the readings alternate between the ground, the sill and the floor
  // inside, the median is one of those levels, and a reading that returned to it was taken
  // as flight — the offset of the excursion stayed and the output jumped by metres (4.4 m
  // in a generated two-storey building, then a collision).
  const bool median_agrees = edge_.Check(r, true);
  const bool step = have_prev_ && std::abs(r - r_prev_) > params_.delta_step;
  if ((!median_agrees || step) && have_prev_) {  // sharp edge detected
    altitude_offset_ += r_prev_ - r;
    ++stats_.edges;
    exit_decay_ = false;  // an obstacle below: its offset is meant to stay
  }
  if (stable_.Check(r, false)) {  // measured values are stable
    // r_stable and r are taken as medians of the stable window rather than single
    // readings: a re-anchored offset then carries a fraction of one reading's noise.
    const double r_now = stable_.median();
    if (std::abs(stable_offset_ - altitude_offset_) > params_.d_off_max) {
      altitude_offset_ = stable_offset_ + (r_stable_ - r_now);
      ++stats_.reanchors;
    }
    if (exit_decay_) {  // back towards the height above the ground, without a jump
      const double step = params_.exit_offset_decay;
      altitude_offset_ = std::abs(altitude_offset_) <= step ? 0.0 : altitude_offset_ - std::copysign(step, altitude_offset_);
      if (altitude_offset_ == 0.0) exit_decay_ = false;
    }
    stable_offset_ = altitude_offset_;
    r_stable_ = r_now;
  }
  r_prev_ = r;
  have_prev_ = true;
  return r + altitude_offset_;
}

double AltitudeFilter::Update(double r_lower, double r_upper, double roll, double pitch) {
  ++stats_.samples;
  const bool tilt_ok = std::isfinite(roll) && std::isfinite(pitch) &&
                       std::abs(roll) < params_.max_tilt && std::abs(pitch) < params_.max_tilt;
  const double c = tilt_ok ? std::cos(roll) * std::cos(pitch) : 0.0;
  auto usable = [&](double r) {
    return tilt_ok && std::isfinite(r) && r >= params_.range_min && r <= params_.range_max;
  };
  const bool low_ok = usable(r_lower), up_ok = usable(r_upper);
  if (!low_ok) ++stats_.lower_missing;
  if (!up_ok) ++stats_.upper_missing;
  const double r_low = r_lower * c, r_up = r_upper * c;  // vertical distances
  r_low_last_ = low_ok ? r_low : std::numeric_limits<double>::quiet_NaN();

  const bool upper_stable = up_ok && upper_.Check(r_up, false);
  if (!up_ok) upper_.Reset();

  if (inside_ && !using_upper_ && upper_stable && std::isfinite(r_out_) && have_up_prev_) {
    const bool room_fits = params_.room_height <= 0.0 || !low_ok ||
                           std::abs(r_low + r_up - params_.room_height) < params_.room_height_tol;
    if (room_fits) using_upper_ = true;
  }

  if (using_upper_ && upper_stable && have_up_prev_) {
    r_out_ -= r_up - r_up_prev_;  // eq. 4.30-4.31
    // Keep the lower filters current so a fallback starts from fresh medians.
    if (low_ok) {
      edge_.Check(r_low, true);
      stable_.Check(r_low, false);
      r_prev_ = r_low;
      have_prev_ = true;
      reanchor_pending_ = true;  // the lower path must continue from this output
    }
  } else if (low_ok) {
    if (!std::isfinite(r_out_)) {
      r_out_ = r_low;  // first reading: no offset yet
      r_stable_ = r_low;
    } else if (reanchor_pending_) {
      Reanchor(r_low);
    }
    reanchor_pending_ = false;
    r_out_ = LowerPath(r_low);
  }
  // else: no usable reading this sample; hold the last output.

  // Eq. 4.30 differences consecutive readings of the flat ceiling: only a stable reading
  // may be the one the next is differenced against. A reading the median filter refused
  // (a lintel, a beam, a lamp: one sample at 0.47 m under a 1.9 m ceiling) kept as the
  // previous one turned the next ceiling reading into a 1.4 m fall of the altitude.
  if (upper_stable) {
    r_up_prev_ = r_up;
    have_up_prev_ = true;
  } else {
    have_up_prev_ = false;
  }
  return r_out_;
}

}  // namespace uavm
