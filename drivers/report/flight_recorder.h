// flight_recorder.h — Fills a FlightRecord as a flight goes, whatever flies it.
//
// The simulator (SimRecorder) and the LCM engine (a replay, a live run) feed it the same
// way: the world once, then scans, detections, samples and events as they come. The
// path, the estimates and the mission state are sampled at 10 Hz, the altitude as often
// as it is given; scan returns are thinned to one per 10 cm cell. Memory grows with the
// flight's length (about 1 MB a minute), not with the sensors' rates.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_set>
#include <vector>

#include "drivers/report/flight_record.h"
#include "engine/command/mission_command.h"
#include "engine/common/pose.h"
#include "engine/estimation/window_estimator.h"
#include "engine/perception/laser_scan.h"
#include "engine/perception/window_detections.h"

namespace uavm::report {

class FlightRecorder {
 public:
  // The map's content (walls, obstacles, smoke, true windows), if known.
  void SetWorld(std::vector<MapBox> walls, std::vector<MapBox> obstacles, std::vector<MapBox> smoke,
                std::vector<MapWindow> windows);

  void OnScan(const PreparedScan& scan, const Pose& pose);
  void OnLidarDetections(double t, const std::vector<LidarWindowDetection>& detections);
  void OnDepthDetections(double t, const std::vector<DepthWindowDetection>& detections);
  void OnAltitude(double t, double lower, double upper, double output, double truth);
  void OnLidarMode(double t, const std::string& mode);  // records changes only
  // Whether a 10 Hz sample is due at t (then OnSample, with the mission's state).
  bool SampleDue(double t) const { return t >= next_sample_ - 1e-9; }
  void OnSample(double t, const Eigen::Vector3d& truth, const Eigen::Vector3d& estimate, const std::string& state,
                const WindowEstimator& estimator);
  // What was commanded in the tick under way and the heading and altitude then: kept
  // with the next 10 Hz sample (flight.csv).
  void OnCommand(const MissionCommand& command, double yaw, double altitude);
  void Event(double t, const std::string& kind, const std::string& text, const Eigen::Vector3d& where = Eigen::Vector3d::Zero());
  // A window flown through (estimate id), once.
  void UsedWindow(int estimate_id);

  // The record: the final estimates, the windows flown through matched to the true ones.
  FlightRecord Finish(const WindowEstimator& estimator, std::vector<std::pair<std::string, std::string>> summary,
                      std::string title) const;

 private:
  FlightRecord record_;
  std::vector<int> used_;
  std::unordered_set<std::int64_t> seen_cells_;
  double next_sample_ = 0.0;
  PathSample extras_;  // the command, heading and altitude for the next sample
  static constexpr double kSamplePeriod = 0.1;  // [s]
  static constexpr double kReturnCell = 0.1;    // [m]
  static constexpr std::size_t kMaxReturns = 200000;
};

}  // namespace uavm::report
