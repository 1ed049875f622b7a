// engine_loop.cc — The tick: pipeline, mission, command check, bumper (see engine_loop.h).
#include "runtime/engine_loop.h"

#include <cmath>
#include <cstdio>

#include "engine/planning/trajectory.h"

namespace uavm::runtime {

EngineLoop::EngineLoop(const EngineLoopConfig& config)
    : config_(config),
      pipeline_(config.mode, config.apriori, config.pipeline),
      depth_worker_(config.depth_worker && config.mode != EstimationMode::kLidarApriori
                        ? std::make_unique<DepthWorker>(&pipeline_)
                        : nullptr),
      host_(std::make_unique<lua::MissionHost>(config.mission, config.library_dirs, config.sandbox)),
      bumper_(config.bumper) {}

double EngineLoop::OnRangefinders(double lower, double upper, double roll, double pitch) {
  const double out = pipeline_.OnRangefinders(lower, upper, roll, pitch);
  const double tilt = std::cos(roll) * std::cos(pitch);
  const double up = upper * tilt;
  const AltitudeFilterParams& ap = pipeline_.altitude_filter().params();
  const bool up_valid = std::isfinite(up) && up >= ap.range_min && upper <= ap.range_max &&
                        std::abs(roll) <= ap.max_tilt && std::abs(pitch) <= ap.max_tilt;
  range_up_ = up_valid ? up : std::nan("");
  if (!have_uav_) return out;
  // World heights from the UAV's height now: they stay right as the UAV moves on.
  const double z = last_uav_.pose.position.z();
  const double below = pipeline_.altitude_filter().lower_reading();
  around_.ground_z = std::isfinite(out) ? z - out : std::nan("");
  around_.below_z = std::isfinite(below) ? z - below : std::nan("");
  around_.ceiling_z = up_valid ? z + up : std::nan("");
  return out;
}

lua::MissionInput EngineLoop::Input(const TickInput& uav) const {
  lua::MissionInput in;
  in.t = uav.t;
  in.pose = uav.pose;
  in.velocity = uav.velocity;
  in.windows = &pipeline_.estimator().estimates();
  in.best_id = pipeline_.estimator().best_id();
  in.closed = &pipeline_.dark_gaps().closed();
  in.altitude = uav.altitude;
  in.range_down = uav.range_down;
  in.range_up = range_up_;
  in.inside = inside_;
  in.landed = Landed(uav);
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
  home_ = uav.pose.position;
  have_uav_ = true;
  return host_->Load(config_.params, Input(uav), error);
}

void EngineLoop::OnScan(const LaserScan& scan, const Pose& pose, bool sensitivity) {
  pipeline_.OnScan(scan, pose, inside_, std::nullopt, sensitivity);
  scan_pose_ = pose;
  ++scans_;
  if (pipeline_.lidar().scan().size() > 0) bumper_.SetScan(pipeline_.lidar().scan(), pose, sensitivity);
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
  have_uav_ = true;
  pipeline_.Tick(uav.t, uav.pose.position);
  if (operator_ != OperatorMode::kNone || failed_fast_) {
    ++stats_.ticks;
    host_->Refresh(Input(uav));  // ctx stays live for the prompt while the mission is paused
    if (failed_fast_) {
      command_.SetFailsafeHover();
    } else {
      OperatorTick(uav);
    }
    if (command_.kind == MissionCommand::Kind::kTrajectory) Check(uav.pose.position, uav.t);
    LatchHover(uav);
    return command_;
  }
  // An edited mission file is picked up at a tick boundary.
  if (config_.reload_check_ticks > 0 && ++stats_.ticks % config_.reload_check_ticks == 0)
    host_->CheckReload(Input(uav));
  const int errors_before = host_->errors();
  command_ = host_->Tick(Input(uav));
  error_streak_ = host_->errors() > errors_before ? error_streak_ + 1 : 0;
  if (config_.max_mission_errors > 0 && error_streak_ >= config_.max_mission_errors) FailFast(uav.t);
  if (command_.inside) {
    inside_ = *command_.inside;
    pipeline_.SetInside(inside_);
  }
  if (command_.kind == MissionCommand::Kind::kTrajectory) Check(uav.pose.position, uav.t);
  LatchHover(uav);
  return command_;
}

void EngineLoop::LatchHover(const TickInput& uav) {
  if (command_.kind != MissionCommand::Kind::kHover) {
    hold_.reset();
    return;
  }
  const Eigen::Vector3d& p = uav.pose.position;
  if (hold_ && hold_latched_) {
    const Eigen::Vector3d back(hold_->x, hold_->y, hold_->z);
    bool keep = (back - p).norm() <= kMaxHoldOffset;
    if (keep && config_.bumper_enabled) {
      hold_check_.Clear();
      hold_check_.Push({hold_->x, hold_->y, hold_->z, hold_->yaw});
      keep = bumper_.Cut(p, &hold_check_).first_violation < 0;
    }
    if (keep) {
      command_.hold = hold_;
      return;
    }
  }
  if (!hold_) hold_since_ = uav.t;
  hold_ = HoldPoint{p.x(), p.y(), p.z(), uav.pose.yaw};
  hold_latched_ = uav.velocity.norm() < kLatchSpeed || uav.t - hold_since_ >= kMaxBrakeTime;
  command_.hold = hold_;
}

bool EngineLoop::Landed(const TickInput& uav) {
  constexpr double kMargin = 0.1;       // [m] above cmd:land's goal height
  constexpr double kStillSpeed = 0.1;   // [m/s] vertical
  const double height = std::isfinite(uav.range_down) ? uav.range_down : uav.altitude;
  return std::isfinite(height) && height <= lua::kLandHeight + kMargin && std::abs(uav.velocity.z()) < kStillSpeed;
}

std::string EngineLoop::Operator(const std::string& request) {
  if (request == "resume") {
    if (operator_finished_) return "resume: the mission has finished (" + command_.message + ")";
    if (operator_ == OperatorMode::kNone) return "resume: the mission is flying already";
    operator_ = OperatorMode::kNone;
    home_landing_ = false;
    std::fprintf(stderr, "[Engine]: t=%.2f s: operator: resume (the mission flies again)\n", last_uav_.t);
    return "";
  }
  if (operator_finished_ && request != "hold") return request + ": the mission has finished (" + command_.message + ")";
  if (request == "hold") {
    operator_ = operator_finished_ ? operator_ : OperatorMode::kHold;
  } else if (request == "land") {
    operator_ = OperatorMode::kLand;
  } else if (request == "home") {
    operator_ = OperatorMode::kHome;
    home_landing_ = false;
    home_altitude_ = last_uav_.pose.position.z();
  } else if (request == "abort") {
    operator_ = OperatorMode::kAbort;
  } else {
    return "unknown operator request '" + request + "' (hold, resume, land, home, abort)";
  }
  std::fprintf(stderr, "[Engine]: t=%.2f s: operator: %s\n", last_uav_.t, request.c_str());
  return "";
}

std::string EngineLoop::OperatorState() const {
  switch (operator_) {
    case OperatorMode::kNone: return failed_fast_ ? "failed" : "";
    case OperatorMode::kHold: return "hold";
    case OperatorMode::kLand: return operator_finished_ ? "landed" : "land";
    case OperatorMode::kHome: return operator_finished_ ? "landed" : home_landing_ ? "home:land" : "home:fly";
    case OperatorMode::kAbort: return "abort";
  }
  return "";
}

void EngineLoop::OperatorTick(const TickInput& uav) {
  // Finished stays finished: the message of the first finish is the one reported.
  const bool finished = command_.finished;
  const bool success = command_.success;
  const std::string message = command_.message;
  command_ = MissionCommand{};
  command_.finished = finished, command_.success = success, command_.message = message;
  switch (operator_) {
    case OperatorMode::kNone:
    case OperatorMode::kHold:
      command_.kind = MissionCommand::Kind::kHover;
      return;
    case OperatorMode::kAbort:
      command_.kind = MissionCommand::Kind::kHover;
      if (!operator_finished_) {
        operator_finished_ = true;
        command_.finished = true;
        command_.success = false;
        command_.message = "aborted by the operator";
      }
      return;
    case OperatorMode::kLand:
      LandTick(uav, "landed on the operator's request");
      return;
    case OperatorMode::kHome: {
      const Eigen::Vector3d goal(home_.x(), home_.y(), home_altitude_);
      constexpr double kReach = 0.3;  // [m] horizontally: above the start, land
      if (!home_landing_ && (goal - uav.pose.position).head<2>().norm() < kReach) home_landing_ = true;
      if (home_landing_) {
        LandTick(uav, "returned home and landed on the operator's request");
        return;
      }
      LineTrajectoryParams p;
      p.v_des = config_.home_speed;
      p.constant_altitude = home_altitude_;
      if (SampleLineTrajectory(uav.pose.position, goal, HeadingRule::Fixed(uav.pose.yaw), p, &command_.trajectory))
        command_.kind = MissionCommand::Kind::kTrajectory;
      else
        command_.kind = MissionCommand::Kind::kHover;
      return;
    }
  }
}

void EngineLoop::LandTick(const TickInput& uav, const char* why) {
  // As cmd:land: straight down to kLandHeight above what the lower rangefinder sees.
  const double height = std::isfinite(uav.range_down) ? uav.range_down : uav.altitude;
  command_.kind = MissionCommand::Kind::kHover;
  if (!std::isfinite(height)) return;
  const Eigen::Vector3d goal = uav.pose.position - Eigen::Vector3d(0, 0, std::max(0.0, height - lua::kLandHeight));
  LineTrajectoryParams p;
  p.v_des = 0.3;  // [m/s] cmd:land's default
  if (SampleLineTrajectory(uav.pose.position, goal, HeadingRule::Fixed(uav.pose.yaw), p, &command_.trajectory))
    command_.kind = MissionCommand::Kind::kTrajectory;
  if (!operator_finished_ && Landed(uav)) {
    operator_finished_ = true;
    if (!command_.finished) {
      command_.finished = true;
      command_.success = false;  // the mission did not finish its own task
      command_.message = why;
    }
  }
}

void EngineLoop::FailFast(double t) {
  failed_fast_ = true;
  const std::string& e = host_->last_error();
  command_.SetFailsafeHover();
  command_.finished = true;
  command_.success = false;
  command_.message = "the mission failed " + std::to_string(error_streak_) + " ticks in a row (max_mission_errors " +
                     std::to_string(config_.max_mission_errors) + "), last error: " + e.substr(0, e.find('\n'));
  std::fprintf(stderr, "[Engine]: t=%.2f s: %s\n", t, command_.message.c_str());
}

void EngineLoop::Check(const Eigen::Vector3d& uav_position, double t) {
  CommandSurroundings around = around_;
  if (!inside_) around.ceiling_z = std::nan("");  // outside, the upper rangefinder sees sky and eaves
  if (command_.landing && std::isfinite(around.below_z)) around.ground_z = around.below_z;
  around.closed = &pipeline_.dark_gaps().closed();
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
