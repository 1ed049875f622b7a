// truth_scorer.h — What the simulator's truth says of a flight, beyond what the engine sees.
//
// Fed after every engine tick, it keeps:
//   - the estimates the mission flew through (cmd:use_window), as they were when chosen,
//     scored against the nearest true window: `window_errors`;
//   - every estimate that was ever SAFE, with the opening nearest to it and how far it
//     was, at its worst moment while SAFE: `safe_estimates`, and `false_safe_estimates`,
//     those that were not within 0.5 m of an open window's aperture (DESIGN: a SAFE
//     estimate is an open window) nor a passable part of one (PassablePartOf: a window
//     with an obstacle behind part of it is reported as its free part);
//   - what the UAV did after the mission's first error: how many ticks were hovers, how
//     far it drifted and how fast it still moved: `after_first_error`.
// Estimates live in the frame of the UAV's localisation; each is shifted by the
// localisation's error at its last correction (the error its latest detections carried;
// in altitude only when depth detections made it: a-priori altitudes are true), so that
// the estimator itself is scored. Shared by
// SimMission (uavm sim / repl / test, uavm.Sim) and the simulator on LCM, so both
// summaries come from the same code.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "drivers/sim/simulator.h"
#include "engine/estimation/window_estimator.h"
#include "programs/summary_json.h"

namespace uavm::programs {

// One window the mission flew through, scored against the nearest true window.
struct WindowScore {
  int estimate_id = -1;
  std::string window, state;  // the true window's name and open/covered/closed
  double position_m = 0, yaw_rad = 0, width_m = 0, height_m = 0;
};

// An estimate that was SAFE at some tick, at the moment it was farthest from an open window.
struct SafeEstimateScore {
  int id = -1;
  double t_first_s = 0;             // [s] when it first turned SAFE
  Eigen::Vector3d x = Eigen::Vector3d::Zero();  // [m] its centre then (true frame)
  std::string nearest, state;       // the opening nearest to it (any state), and its state
  double distance_m = 0;            // [m] from that opening's aperture
  // [m] from the nearest open window's aperture (inf: none; 0 for a passable part of one)
  double open_distance_m = 0;
  bool false_safe = false;          // open_distance_m > kFalseSafeDistance
  double t_worst_s = 0;             // [s] the moment x, nearest and distance_m were taken
  // [m] the shift taken off the estimate at t_worst_s to put it in the true frame: the
  // localisation's error (estimated minus true UAV position) at its last correction, in
  // z only if depth detections made it (TruthScorer::FrameError).
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
};

// What the UAV did after the mission's first error (from the truth).
struct AfterFirstError {
  double t_s = 0;                   // [s] simulated time of the first error
  int ticks = 0, hover_ticks = 0;   // engine ticks since, and those whose command was a hover
  double drift_m = 0;               // [m] farthest the UAV got from where it was at the error
  double max_speed_after_1s_mps = 0;  // [m/s] fastest it moved from 1 s after the error on
};

class TruthScorer {
 public:
  static constexpr double kFalseSafeDistance = 0.5;  // [m] DESIGN: "within 0.5 m of an open window"
  static constexpr double kPartTolerance = 0.1;      // [m] a part's edges beyond the window's jambs
  // Whether an estimate centred at c (true frame), `width` wide, is a passable part of the
  // open window w: its width within the aperture, in the wall, at the window's altitude.
  static bool PassablePartOf(const sim::WorldWindow& w, const Eigen::Vector3d& c, double width);
  // [m] How far an estimate centred at c, `height` high, is from the open window w's
  // aperture when its whole height lies within the window's (to kPartTolerance): measured
  // at the window's altitude, since a band of the opening is in it (CommonAprioriOpening
  // reports the part of the openings common to several a-priori windows). Infinity otherwise.
  static double BandDistance(const sim::WorldWindow& w, const Eigen::Vector3d& c, double height);

  // After each engine tick. `estimates` as the engine has them (localisation frame),
  // `used_window` the id the command flies through (-1: none), `hover` the command sent
  // was a hover, `mission_errors` the mission's errors so far (-1: not known).
  void OnTick(const sim::Simulator& s, const std::vector<WindowEstimate>& estimates, int used_window, bool hover,
              int mission_errors);

  std::vector<WindowScore> WindowScores(const sim::Simulator& s) const;
  std::vector<SafeEstimateScore> SafeEstimates() const;
  int FalseSafeCount() const;
  const std::optional<AfterFirstError>& after_first_error() const { return after_error_; }

 private:
  struct Used {
    int id;
    WindowEstimate estimate;  // as it was when the mission committed to it, true frame
  };
  // The localisation error `e` carries (at its last correction), given the current one.
  Eigen::Vector3d FrameError(const WindowEstimate& e, const Eigen::Vector3d& shift);

  struct Frame {
    double corrected_at = 0;  // [s] the estimate's last_correction_time when error was taken
    Eigen::Vector3d error = Eigen::Vector3d::Zero();
  };
  std::map<int, Frame> frames_;  // by estimate id
  std::vector<Used> used_;
  std::map<int, SafeEstimateScore> safe_;  // by estimate id
  std::optional<AfterFirstError> after_error_;
  Eigen::Vector3d error_position_ = Eigen::Vector3d::Zero();
};

// The JSON of each (the summary's `window_errors`, `safe_estimates`, `after_first_error`).
Json ToJson(const std::vector<WindowScore>& scores);
Json ToJson(const std::vector<SafeEstimateScore>& estimates);
Json ToJson(const std::optional<AfterFirstError>& after);

}  // namespace uavm::programs
