// altitude_filter.h — Height from the up/down rangefinders, without jumps (thesis 4.3).
//
// Outside, the lower rangefinder is used and every abrupt change (an obstacle's edge, a
// window sill) is absorbed into altitude_offset by an edge median filter; a second,
// slower median filter re-anchors the offset whenever readings are stable (Alg. 5).
// Inside, the height follows the changes of the upper rangefinder (eq. 4.30-4.31),
// because the ceiling is flat and the floor is cluttered. Readings are tilt-compensated
// first. Defaults assume one reading per 50 Hz engine tick.
#pragma once

#include <cstdint>

#include "engine/estimation/median_filter.h"

namespace uavm {

struct AltitudeFilterParams {
  int k_edge = 5;              // edge median filter window [samples]
  double delta_edge = 0.25;    // [m] a change larger than this is an edge, not flight
  // [m] a step from the previous reading larger than this is an edge as well, whatever
  // the edge median says (readings alternating between surfaces below: a sill straddled)
  double delta_step = 0.1;
  int k_stable = 15;           // stable median filter window [samples]
  double delta_stable = 0.04;  // [m] readings within this of the median are stable
  double d_off_max = 0.15;     // [m] Alg. 5: stable vs edge offset disagreement that re-anchors
  int k_upper = 7;             // upper median filter window [samples]
  double delta_upper = 0.08;   // [m]
  // Expected floor-to-ceiling height of the room being entered [m]; <= 0 when unknown,
  // which skips the "lower + upper ~ room height" test of the transition.
  double room_height = 0.0;
  double room_height_tol = 0.4;  // [m]
  double range_min = 0.05;       // [m] Garmin LIDAR-Lite v3 limits
  double range_max = 40.0;       // [m]
  double max_tilt = 0.6;         // [rad] readings at larger roll/pitch are not used
  // [m per reading] after flying out, the offset carried over from inside (thesis 4.3.3:
  // continuity at the passage) is taken back to zero this fast while the lower readings
  // are stable (0.1 m/s at 50 Hz), as the thesis' flight did once outside (5.3): outside,
  // the height above the ground is what the tracker must fly on. An edge (an obstacle
  // below) ends it. 0: keep the offset.
  double exit_offset_decay = 0.002;
};

struct AltitudeFilterStats {
  std::uint64_t samples = 0;
  std::uint64_t lower_missing = 0;  // NaN, out of range, or too tilted
  std::uint64_t upper_missing = 0;
  std::uint64_t edges = 0;          // abrupt changes absorbed into the offset
  std::uint64_t reanchors = 0;      // stable-filter corrections of Alg. 5, line 7
};

class AltitudeFilter {
 public:
  explicit AltitudeFilter(const AltitudeFilterParams& params = {});

  // One pair of readings [m] along the rangefinder axes (NaN or out of range = no
  // reading) with the UAV's roll and pitch [rad]. Returns the filtered altitude; before
  // the first valid lower reading it is NaN.
  double Update(double r_lower, double r_upper, double roll, double pitch);

  // The mission tells the filter when the UAV has flown in or out through a window.
  void SetInside(bool inside);
  void set_room_height(double h) { params_.room_height = h; }

  double output() const { return r_out_; }
  // The last lower reading as a vertical distance [m] (tilt-compensated), NaN when the last
  // sample had none usable: the height above whatever is below, unfiltered (for landing).
  double lower_reading() const { return r_low_last_; }
  bool inside() const { return inside_; }
  bool using_upper() const { return using_upper_; }
  double altitude_offset() const { return altitude_offset_; }
  const AltitudeFilterStats& stats() const { return stats_; }
  const AltitudeFilterParams& params() const { return params_; }

 private:
  double LowerPath(double r);  // Algorithm 5
  void Reanchor(double r);     // offsets chosen so that r + offset continues r_out

  AltitudeFilterParams params_;
  MedianFilter edge_, stable_, upper_;
  double altitude_offset_ = 0.0, stable_offset_ = 0.0;
  double r_prev_ = 0.0, r_stable_ = 0.0, r_up_prev_ = 0.0;
  bool have_prev_ = false, have_up_prev_ = false;
  double r_out_;
  double r_low_last_;
  bool inside_ = false, using_upper_ = false, reanchor_pending_ = false, exit_decay_ = false;
  AltitudeFilterStats stats_;
};

}  // namespace uavm
