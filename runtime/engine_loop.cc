// engine_loop.cc — The tick: pipeline, mission, command check, bumper (see engine_loop.h).
#include "runtime/engine_loop.h"

#include <cmath>
#include <cstdio>

namespace uavm::runtime {

EngineLoop::EngineLoop(const EngineLoopConfig& config)
    : config_(config),
      pipeline_(config.mode, config.apriori, config.pipeline),
      host_(std::make_unique<lua::MissionHost>(config.mission, config.library_dirs, config.sandbox)),
      bumper_(config.bumper),
      sensitivity_bumper_(config.bumper) {}

namespace {
// Scans a sensitivity-mode scan stays in the bumper after the mode switched back (3 s at
// the RPLIDAR's 13 Hz): longer, and the pose it was put in the world with has drifted.
constexpr std::uint64_t kSensitivityScanAge = 40;
}  // namespace

double EngineLoop::OnRangefinders(double lower, double upper, double roll, double pitch) {
  const double out = pipeline_.OnRangefinders(lower, upper, roll, pitch);
  if (!have_uav_) return out;
  // World heights from the UAV's height now: they stay right as the UAV moves on.
  const double z = last_uav_.pose.position.z();
  const double below = pipeline_.altitude_filter().lower_reading();
  around_.ground_z = std::isfinite(out) ? z - out : std::nan("");
  around_.below_z = std::isfinite(below) ? z - below : std::nan("");
  const double tilt = std::cos(roll) * std::cos(pitch);
  const double up = upper * tilt;
  const AltitudeFilterParams& ap = pipeline_.altitude_filter().params();
  around_.ceiling_z = std::isfinite(up) && up >= ap.range_min && upper <= ap.range_max && std::abs(roll) <= ap.max_tilt &&
                              std::abs(pitch) <= ap.max_tilt
                          ? z + up
                          : std::nan("");
  return out;
}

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
  have_uav_ = true;
  return host_->Load(config_.params, Input(uav), error);
}

void EngineLoop::OnScan(const LaserScan& scan, const Pose& pose, bool sensitivity) {
  pipeline_.OnScan(scan, pose, inside_, std::nullopt, sensitivity);
  scan_pose_ = pose;
  ++scans_;
  if (pipeline_.lidar().scan().size() > 0) {
    bumper_.SetScan(pipeline_.lidar().scan(), pose);
    if (sensitivity) {
      sensitivity_bumper_.SetScan(pipeline_.lidar().scan(), pose);
      sensitivity_scan_ = scans_;
    }
  }
}

void EngineLoop::OnDepthFrame(const DepthImage& image, const CameraIntrinsics& k, const CameraPose& camera) {
  pipeline_.OnDepthFrame(image, k, camera);
}

const MissionCommand& EngineLoop::Tick(const TickInput& uav) {
  last_uav_ = uav;
  have_uav_ = true;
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
  CommandSurroundings around = around_;
  if (!inside_) around.ceiling_z = std::nan("");  // outside, the upper rangefinder sees sky and eaves
  const std::string why = CheckTrajectory(command_.trajectory, uav_position, config_.limits, around);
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
  const BumperResult cut = CutWithBumpers(uav_position);
  if (cut.first_violation < 0) return;
  ++stats_.trajectories_cut;
  if (stats_.trajectories_cut <= 20 || stats_.trajectories_cut % 500 == 0)
    std::fprintf(stderr, "[Engine]: t=%.2f s: trajectory cut at point %d, %.2f m from a LiDAR return (bumper %.2f m)\n",
                 t, cut.first_violation + 1, cut.clearance, bumper_.params().radius);
  if (cut.kept == 0) {
    command_.kind = MissionCommand::Kind::kHover;
  }
}

BumperResult EngineLoop::CutWithBumpers(const Eigen::Vector3d& uav_position) {
  BumperResult cut = bumper_.Cut(uav_position, &command_.trajectory);
  const bool recent = sensitivity_scan_ > 0 && sensitivity_scan_ != scans_ && scans_ - sensitivity_scan_ <= kSensitivityScanAge;
  if (!recent || cut.kept == 0) return cut;
  const BumperResult dark = sensitivity_bumper_.Cut(uav_position, &command_.trajectory);
  return dark.first_violation >= 0 ? dark : cut;
}

}  // namespace uavm::runtime
