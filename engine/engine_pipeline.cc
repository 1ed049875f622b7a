// engine_pipeline.cc — Feeding detections to the estimator per estimation mode.
#include "engine/engine_pipeline.h"

namespace uavm {

EnginePipeline::EnginePipeline(EstimationMode mode, std::vector<AprioriWindow> apriori,
                               const EnginePipelineParams& params)
    : lidar_(params.lidar),
      depth_(params.depth),
      estimator_(mode, params.estimator, std::move(apriori)),
      dark_gaps_(params.dark_gaps),
      altitude_(params.altitude) {
  lidar_dets_.reserve(32);
  depth_dets_.reserve(16);
  linkable_.reserve(static_cast<std::size_t>(std::max(1, params.estimator.max_estimates)));
}

void EnginePipeline::OnScan(const LaserScan& scan, const Pose& pose, bool inside,
                            std::optional<double> building_direction, bool sees_black) {
  lidar_dets_.clear();
  dark_gaps_.NextScan();
  if (!lidar_.ProcessScan(scan)) return;
  LidarScanContext ctx;
  ctx.uav = pose;
  ctx.inside = inside;
  ctx.building_direction = building_direction;
  ctx.black_invisible = !sees_black;
  ctx.verified_open = &dark_gaps_.verified_open();
  if (UsesApriori(estimator_.mode())) {
    if (!inside && sees_black) dark_gaps_.Look(lidar_.scan(), pose);
    lidar_.DetectStandalone(estimator_.apriori(), ctx, &lidar_dets_);
    dark_gaps_.AddCandidates(lidar_.dark_gaps());
  } else {
    linkable_.clear();
    for (const WindowEstimate& e : estimator_.estimates()) linkable_.push_back({e.id, e.Geometry()});
    lidar_.LinkToEstimates(linkable_, ctx, &lidar_dets_);
  }
  for (const auto& d : lidar_dets_) estimator_.AddLidarDetection(d);
}

void EnginePipeline::OnDepthFrame(const DepthImage& image, const CameraIntrinsics& k, const CameraPose& camera) {
  depth_dets_.clear();
  if (!DetectDepth(image, k, camera, &depth_dets_)) return;
  for (const auto& d : depth_dets_) estimator_.AddDepthDetection(d);
}

bool EnginePipeline::DetectDepth(const DepthImage& image, const CameraIntrinsics& k, const CameraPose& camera,
                                 std::vector<DepthWindowDetection>* out) {
  if (estimator_.mode() == EstimationMode::kLidarApriori) return false;
  return depth_.Detect(image, k, camera, out);
}

void EnginePipeline::AddDepthDetections(const std::vector<DepthWindowDetection>& detections) {
  depth_dets_.assign(detections.begin(), detections.end());
  for (const auto& d : depth_dets_) estimator_.AddDepthDetection(d);
}

void EnginePipeline::Tick(double t, const Eigen::Vector3d& uav) {
  if (t + 1e-9 < next_step_) return;
  next_step_ = std::max(next_step_ + 1.0 / estimator_.params().rate_hz, t);
  estimator_.Step(uav, t);
}

}  // namespace uavm
