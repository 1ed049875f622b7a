// engine_loop.cc — The tick: pipeline, mission, command check, bumper (see engine_loop.h).
#include "runtime/engine_loop.h"

#include <cstdio>

namespace uavm::runtime {

EngineLoop::EngineLoop(const EngineLoopConfig& config)
    : config_(config),
      pipeline_(config.mode, config.apriori, config.pipeline),
      depth_worker_(config.depth_worker && config.mode != EstimationMode::kLidarApriori
                        ? std::make_unique<DepthWorker>(&pipeline_)
                        : nullptr),
      host_(std::make_unique<lua::MissionHost>(config.mission, config.library_dirs, config.sandbox)),
      bumper_(config.bumper) {}

lua::MissionInput EngineLoop::Input(const TickInput& uav) const {
  lua::MissionInput in;
  in.t = uav.t;
  in.pose = uav.pose;
  in.velocity = uav.velocity;
  in.windows = &pipeline_.estimator().estimates();
  in.best_id = pipeline_.estimator().best_id();
  in.altitude = uav.altitude;
  in.range_down = uav.range_down;
  in.inside = inside_;
  in.lidar_mode = uav.lidar_mode;
  in.dark_gaps = pipeline_.dark_gaps().pending();
  in.apriori = &pipeline_.estimator().apriori();
  if (pipeline_.lidar().scan().size() > 0) {
    in.scan = &pipeline_.lidar().scan();
    in.scan_pose = scan_pose_;
    in.scan_seq = scans_;
  }
  return in;
}

bool EngineLoop::Start(const TickInput& uav, std::string* error) {
  last_uav_ = uav;
  return host_->Load(config_.params, Input(uav), error);
}

void EngineLoop::OnScan(const LaserScan& scan, const Pose& pose, bool sensitivity) {
  pipeline_.OnScan(scan, pose, inside_, std::nullopt, sensitivity);
  scan_pose_ = pose;
  ++scans_;
  if (pipeline_.lidar().scan().size() > 0) bumper_.SetScan(pipeline_.lidar().scan(), pose);
}

void EngineLoop::OnDepthFrame(const DepthImage& image, const CameraIntrinsics& k, const CameraPose& camera) {
  if (depth_worker_)
    depth_worker_->Submit(image, k, camera, ticks_);
  else
    pipeline_.OnDepthFrame(image, k, camera);
}

const MissionCommand& EngineLoop::Tick(const TickInput& uav) {
  last_uav_ = uav;
  if (depth_worker_) depth_worker_->CollectBefore(ticks_);  // frames of earlier ticks
  ++ticks_;
  pipeline_.Tick(uav.t, uav.pose.position);
  // An edited mission file is picked up at a tick boundary.
  if (config_.reload_check_ticks > 0 && ++stats_.ticks % config_.reload_check_ticks == 0)
    host_->CheckReload(Input(uav));
  command_ = host_->Tick(Input(uav));
  if (command_.inside) {
    inside_ = *command_.inside;
    pipeline_.SetInside(inside_);
  }
  if (command_.kind == MissionCommand::Kind::kTrajectory) Check(uav.pose.position, uav.t);
  return command_;
}

void EngineLoop::Check(const Eigen::Vector3d& uav_position, double t) {
  const std::string why = CheckTrajectory(command_.trajectory, uav_position, config_.limits);
  if (!why.empty()) {
    ++stats_.commands_refused;
    stats_.last_refusal = why;
    if (stats_.commands_refused <= 20)
      std::fprintf(stderr, "[Engine]: t=%.2f s: trajectory refused: %s (hovering)\n", t, why.c_str());
    command_.kind = MissionCommand::Kind::kHover;
    command_.trajectory.Clear();
    return;
  }
  if (!config_.bumper_enabled) return;
  const BumperResult cut = bumper_.Cut(uav_position, &command_.trajectory);
  if (cut.first_violation < 0) return;
  ++stats_.trajectories_cut;
  if (stats_.trajectories_cut <= 20 || stats_.trajectories_cut % 500 == 0)
    std::fprintf(stderr, "[Engine]: t=%.2f s: trajectory cut at point %d, %.2f m from a LiDAR return (bumper %.2f m)\n",
                 t, cut.first_violation + 1, cut.clearance, bumper_.params().radius);
  if (cut.kept == 0) {
    command_.kind = MissionCommand::Kind::kHover;
  }
}

}  // namespace uavm::runtime
