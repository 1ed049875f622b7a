// engine_pipeline.h — The C++ part of a tick: detectors on new data, the estimator at its rate.
//
// Drivers hand in what arrived (LiDAR scans in the UAV frame, depth frames with their
// camera pose); the pipeline runs the LiDAR detector (Alg. 3 or 4 depending on the
// estimation mode), the depth detector, and steps the window estimator at its fixed rate.
// No Lua, no I/O: the host reads the estimates and gives them to the mission.
#pragma once

#include <optional>
#include <vector>

#include "engine/estimation/window_estimator.h"
#include "engine/perception/dark_gap_verifier.h"
#include "engine/perception/depth_window_detector.h"
#include "engine/perception/lidar_window_detector.h"

namespace uavm {

struct EnginePipelineParams {
  LidarDetectorParams lidar;
  DepthDetectorParams depth;
  WindowEstimatorParams estimator;
  DarkGapParams dark_gaps;
};

class EnginePipeline {
 public:
  EnginePipeline(EstimationMode mode, std::vector<AprioriWindow> apriori, const EnginePipelineParams& params = {});

  // A scan in the UAV frame (RPLIDAR convention already applied), taken at `pose`.
  // `sees_black`: taken in the LiDAR's sensitivity (indoor) mode, which sees black covers
  // and through smoke; outside, such scans look at the dark gaps of the stability-mode
  // scans (DarkGapVerifier).
  void OnScan(const LaserScan& scan, const Pose& pose, bool inside, std::optional<double> building_direction,
              bool sees_black = false);
  // A depth frame; ignored in lidar+apriori mode.
  void OnDepthFrame(const DepthImage& image, const CameraIntrinsics& k, const CameraPose& camera);
  // Steps the estimator when its period has elapsed; call every tick.
  void Tick(double t, const Eigen::Vector3d& uav);

  const WindowEstimator& estimator() const { return estimator_; }
  WindowEstimator& estimator() { return estimator_; }
  const LidarWindowDetector& lidar() const { return lidar_; }
  const DarkGapVerifier& dark_gaps() const { return dark_gaps_; }
  const DepthWindowDetector& depth() const { return depth_; }
  EstimationMode mode() const { return estimator_.mode(); }
  // Detections of the last scan / frame (for logging and reports).
  const std::vector<LidarWindowDetection>& last_lidar_detections() const { return lidar_dets_; }
  const std::vector<DepthWindowDetection>& last_depth_detections() const { return depth_dets_; }

 private:
  LidarWindowDetector lidar_;
  DepthWindowDetector depth_;
  WindowEstimator estimator_;
  DarkGapVerifier dark_gaps_;
  std::vector<LidarWindowDetection> lidar_dets_;
  std::vector<DepthWindowDetection> depth_dets_;
  std::vector<EstimateForLinking> linkable_;
  double next_step_ = 0.0;
};

}  // namespace uavm
