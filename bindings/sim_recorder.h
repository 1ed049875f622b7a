// sim_recorder.h — Records a simulated flight for its report (drivers/report).
//
// SimMission feeds it as it flies: scans (their returns, thinned on a 10 cm grid),
// detections, and each tick's state. The path, the estimates and the mission state are
// sampled at 10 Hz, the altitude at the rangefinders' rate; events as they happen. Memory
// grows with the flight's length (about 1 MB a minute), not with the sensors' rates.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_set>
#include <vector>

#include "drivers/report/flight_record.h"
#include "drivers/sim/simulator.h"
#include "engine/estimation/window_estimator.h"
#include "engine/perception/window_detections.h"

namespace uavm {

class SimRecorder {
 public:
  SimRecorder(const sim::World& world, const sim::Simulator& simulator);

  void OnScan(const PreparedScan& scan, const Pose& pose);
  void OnLidarDetections(double t, const std::vector<LidarWindowDetection>& detections);
  void OnDepthDetections(double t, const std::vector<DepthWindowDetection>& detections);
  // Once per tick, after the mission's command.
  void OnTick(const sim::Simulator& simulator, const WindowEstimator& estimator, const std::string& state,
              const std::optional<sim::SimRangefinders>& rangefinders);
  bool WantsState(double t) const { return t >= next_sample_ - 1e-9; }
  void Event(double t, const std::string& kind, const std::string& text, const Eigen::Vector3d& where = Eigen::Vector3d::Zero());

  // The record, with the final estimates and the windows flown through (estimate ids, in
  // the order the mission committed to them).
  report::FlightRecord Finish(const sim::Simulator& simulator, const WindowEstimator& estimator, const std::vector<int>& used_estimates,
                              std::vector<std::pair<std::string, std::string>> summary, std::string title);

 private:
  report::FlightRecord record_;
  std::unordered_set<std::int64_t> seen_cells_;
  double next_sample_ = 0.0;
  std::string last_lidar_mode_;
  static constexpr double kSamplePeriod = 0.1;   // [s]
  static constexpr double kReturnCell = 0.1;     // [m]
  static constexpr std::size_t kMaxReturns = 200000;
};

}  // namespace uavm
