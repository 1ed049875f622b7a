// engine_pipeline.h — The C++ part of a tick: detectors on new data, the estimator at its
// rate, the altitude filter on every rangefinder reading.
//
// Drivers hand in what arrived (LiDAR scans in the UAV frame, depth frames with their
// camera pose, rangefinder readings); the pipeline runs the LiDAR detector (Alg. 3 or 4
// depending on the estimation mode), the depth detector, steps the window estimator at
// its fixed rate, and filters the rangefinders into the height the localisation should
// use (thesis 4.3). No Lua, no I/O: the runtime reads the estimates and gives them to the
// mission, and sends the altitude to the driver.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "engine/estimation/altitude_filter.h"
#include "engine/estimation/window_estimator.h"
#include "engine/perception/dark_gap_verifier.h"
#include "engine/perception/depth_window_detector.h"
#include "engine/perception/lidar_window_detector.h"
#include "engine/perception/opening_check.h"

namespace uavm {

struct EnginePipelineParams {
  LidarDetectorParams lidar;
  DepthDetectorParams depth;
  WindowEstimatorParams estimator;
  DarkGapParams dark_gaps;
  AltitudeFilterParams altitude;
  OpeningCheckParams opening;
};

// How the engine runs the LiDAR detector on a scan, as free functions so that the Lua
// uavm.LidarDetector (offline analysis) runs it exactly as EnginePipeline::OnScan does.
//
// The detector's context for a scan taken at `pose`: `sees_black` = taken in the
// sensitivity mode (cmd:lidar_mode "sensitivity"); `verified_open` the centres of dark
// gaps a scan seeing black found open (DarkGapVerifier::verified_open), or null.
LidarScanContext FlightScanContext(const Pose& pose, bool inside, std::optional<double> building_direction,
                                   bool sees_black, const std::vector<Eigen::Vector3d>* verified_open);
// What the estimator and the dark-gap verifier get of one detector run's output (*dets,
// from Alg. 4 when `standalone`, else Alg. 3, on lidar's last scan): every detection
// through CheckOpening (perpendicular SPACE_IS_EMPTY, passable parts only); from outside,
// neither a detection nor a dark gap seen through a nearer one, nor through a window
// already estimated (`estimates`, at the scan's altitude: the window just flown out of,
// too close to be a detection itself). *dets is replaced by the result, *gaps by the
// dark gaps to verify (standalone only); *scratch is working space.
void FilterFlightDetections(const LidarWindowDetector& lidar, const Pose& pose, bool inside, bool sees_black,
                            bool standalone, const std::vector<Eigen::Vector3d>& verified_open,
                            const OpeningCheckParams& opening, std::vector<LidarWindowDetection>* dets,
                            std::vector<LidarWindowDetection>* gaps, std::vector<LidarWindowDetection>* scratch,
                            OpeningCheckStats* opening_stats, std::uint64_t* seen_through,
                            const std::vector<EstimateForLinking>* estimates = nullptr);

class EnginePipeline {
 public:
  EnginePipeline(EstimationMode mode, std::vector<AprioriWindow> apriori, const EnginePipelineParams& params = {});

  // A scan in the UAV frame (RPLIDAR convention already applied), taken at `pose`.
  // `sees_black`: taken in the LiDAR's sensitivity (indoor) mode, which sees black covers
  // and through smoke; outside, such scans look at the dark gaps of the stability-mode
  // scans (DarkGapVerifier), and find openings in the sunlit facade lines the
  // stability-mode scans saw (FacadeLines, LidarWindowDetector::DetectInSunlitFacade).
  void OnScan(const LaserScan& scan, const Pose& pose, bool inside, std::optional<double> building_direction,
              bool sees_black = false);
  // A depth frame; ignored in lidar+apriori mode. Detection then estimator, in one call.
  void OnDepthFrame(const DepthImage& image, const CameraIntrinsics& k, const CameraPose& camera);
  // The same in two halves, for running the detector on another thread
  // (runtime/depth_worker.h): DetectDepth touches the depth detector only (false when the
  // frame is refused, or in lidar+apriori mode); AddDepthDetections feeds the estimator
  // (and last_depth_detections) on the tick's thread.
  bool DetectDepth(const DepthImage& image, const CameraIntrinsics& k, const CameraPose& camera,
                   std::vector<DepthWindowDetection>* out);
  void AddDepthDetections(const std::vector<DepthWindowDetection>& detections);
  // Rangefinder readings [m] (NaN = no return) with the UAV's tilt; returns the
  // filtered altitude (NaN before the first valid lower reading).
  double OnRangefinders(double lower, double upper, double roll, double pitch) {
    return altitude_.Update(lower, upper, roll, pitch);
  }
  // The mission says the UAV has flown in or out (the altitude filter's transition).
  void SetInside(bool inside) { altitude_.SetInside(inside); }
  // Steps the estimator when its period has elapsed; call every tick.
  void Tick(double t, const Eigen::Vector3d& uav);

  const WindowEstimator& estimator() const { return estimator_; }
  WindowEstimator& estimator() { return estimator_; }
  const LidarWindowDetector& lidar() const { return lidar_; }
  const DarkGapVerifier& dark_gaps() const { return dark_gaps_; }
  // The outdoor mode's wall lines outside, for the indoor mode's scans in the sun.
  const FacadeLines& facade_lines() const { return facade_; }
  const OpeningCheckStats& opening_stats() const { return opening_stats_; }
  // Detections and dark gaps dropped because they were seen through a nearer opening
  // from outside.
  std::uint64_t seen_through() const { return seen_through_; }
  const DepthWindowDetector& depth() const { return depth_; }
  const AltitudeFilter& altitude_filter() const { return altitude_; }
  double altitude() const { return altitude_.output(); }
  EstimationMode mode() const { return estimator_.mode(); }
  // Detections of the last scan / frame (for logging and reports).
  const std::vector<LidarWindowDetection>& last_lidar_detections() const { return lidar_dets_; }
  const std::vector<DepthWindowDetection>& last_depth_detections() const { return depth_dets_; }

 private:
  LidarWindowDetector lidar_;
  DepthWindowDetector depth_;
  WindowEstimator estimator_;
  DarkGapVerifier dark_gaps_;
  FacadeLines facade_;
  AltitudeFilter altitude_;
  std::vector<LidarWindowDetection> lidar_dets_;
  std::vector<DepthWindowDetection> depth_dets_;
  std::vector<EstimateForLinking> linkable_;
  std::vector<LidarWindowDetection> checked_, gaps_;  // scratch of FilterDetections
  OpeningCheckParams opening_;
  OpeningCheckStats opening_stats_;
  std::uint64_t seen_through_ = 0;
  double next_step_ = 0.0;

  // FilterFlightDetections on lidar_dets_ (gaps_ for the dark-gap verifier).
  void FilterDetections(const Pose& pose, bool inside, bool sees_black, bool standalone);
};

}  // namespace uavm
