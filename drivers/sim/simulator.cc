// simulator.cc — Stepping the UAV, its localisation, sensors and collision record.
#include "drivers/sim/simulator.h"

#include <cmath>

namespace uavm::sim {

namespace {
// SplitMix64: independent, reproducible seeds for each generator from one seed.
std::uint64_t Mix(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
// The conditions a world file sets (wind, localisation noise) over the simulator's own.
SimConfig WithWorldConditions(SimConfig c, const World& world) {
  if (world.wind) {
    c.wind.mean = world.wind->mean;
    c.wind.sigma = world.wind->gust_sigma;
    c.wind.correlation_time = world.wind->correlation_time;
  }
  if (world.localisation) {
    c.localisation.sigma_outside = world.localisation->sigma_outside;
    c.localisation.sigma_inside = world.localisation->sigma_inside;
    c.localisation.correlation_time = world.localisation->correlation_time;
    c.localisation.sigma_yaw = world.localisation->sigma_yaw;
  }
  return c;
}

}  // namespace

Simulator::Simulator(const World& world, const SimConfig& config, std::uint64_t seed)
    : config_(WithWorldConditions(config, world)),
      scene_(world),
      uav_(config_.uav),
      altitude_estimate_(std::nan("")),
      lidar_mode_(config_.lidar_mode),
      rng_lidar_(Mix(seed, 1)),
      rng_depth_(Mix(seed, 2)),
      rng_range_(Mix(seed, 3)),
      rng_loc_(Mix(seed, 4)),
      rng_wind_(Mix(seed, 5)),
      rng_velocity_(Mix(seed, 6)) {
  uav_.Reset(world.start.position, world.start.yaw);
  clearance_ = min_clearance_ =
      scene_.Clearance(world.start.position, config_.body_half, world.start.yaw, config_.clearance_search);
  // Sensors fire at t = 0 so that the first tick has data.
  RenderDueSensors();
}

Pose Simulator::TruePose() const {
  Pose p;
  const UavState& s = uav_.state();
  p.position = s.position;
  p.roll = s.roll;
  p.pitch = s.pitch;
  p.yaw = s.yaw;
  return p;
}

Pose Simulator::EstimatedPose() const {
  Pose p = TruePose();
  if (config_.localisation.exact) return p;
  p.position.head<2>() += loc_error_;
  p.yaw = WrapAngle(p.yaw + yaw_error_);
  if (config_.localisation.altitude_from_filter && std::isfinite(altitude_estimate_))
    p.position.z() = altitude_estimate_ + (scene_.world().ground ? scene_.world().ground_z : 0.0);
  return p;
}

Eigen::Vector3d Simulator::EstimatedVelocity() const {
  if (config_.localisation.exact) return uav_.state().velocity;
  return uav_.state().velocity + velocity_error_;
}

bool Simulator::TrulyInside() const {
  SceneHit hit;
  return scene_.Cast(uav_.state().position, Eigen::Vector3d::UnitZ(), 10.0, &hit);
}

CameraIntrinsics Simulator::DepthIntrinsics() const {
  return CameraIntrinsics::FromFov(config_.depth.width, config_.depth.height, config_.depth.hfov);
}

void Simulator::SetReference(const TrajectoryReference& ref) { uav_.SetReference(ref, t_); }

void Simulator::Hover() {
  const Pose p = EstimatedPose();
  uav_.Hold(p.position, p.yaw);
}

void Simulator::HoldAt(const Eigen::Vector3d& position, double yaw) { uav_.Hold(position, yaw); }

void Simulator::UpdateLocalisation(double dt) {
  const LocalisationConfig& c = config_.localisation;
  std::normal_distribution<double> n(0.0, 1.0);
  const bool inside = TrulyInside();
  const double sigma = inside ? c.sigma_inside : c.sigma_outside;
  const double a = dt / c.correlation_time;
  const double q = sigma * std::sqrt(2.0 * a);
  for (int i = 0; i < 2; ++i) loc_error_[i] += -a * loc_error_[i] + q * n(rng_loc_);
  yaw_error_ = c.sigma_yaw * n(rng_loc_);
  // Its own generator: the position error, and so every flight, is the same as without it.
  const double av = dt / c.velocity_correlation_time;
  const double qv = (inside ? c.sigma_velocity_inside : c.sigma_velocity_outside) * std::sqrt(2.0 * av);
  for (int i = 0; i < 3; ++i) velocity_error_[i] += -av * velocity_error_[i] + qv * n(rng_velocity_);
  if (config_.wind.sigma > 0.0) {
    const double aw = dt / config_.wind.correlation_time;
    const double qw = config_.wind.sigma * std::sqrt(2.0 * aw);
    for (int i = 0; i < 2; ++i) wind_[i] += -aw * wind_[i] + qw * n(rng_wind_);
  }
}

void Simulator::RenderDueSensors() {
  const UavState& s = uav_.state();
  const Eigen::Matrix3d r = BodyRotation(s.roll, s.pitch, s.yaw);
  if (t_ >= next_scan_ - 1e-9) {
    next_scan_ += 1.0 / config_.lidar.rate_hz;
    SimScan sc;
    sc.stamp = t_;
    sc.mode = lidar_mode_;
    sc.scan = RenderLidar(scene_, s.position, r, lidar_mode_, config_.lidar, &rng_lidar_);
    sc.pose = EstimatedPose();
    sc.truth = TruePose();
    scan_ = std::move(sc);
  }
  if (config_.depth_enabled && t_ >= next_depth_ - 1e-9) {
    next_depth_ += 1.0 / config_.depth.rate_hz;
    // Render into the scratch frame, whose image storage is reused frame after frame
    // (the one taken by the caller is handed back on the next take).
    SimDepthFrame& f = depth_scratch_;
    f.stamp = t_;
    f.intrinsics = DepthIntrinsics();
    const CameraPose true_cam = CameraPose::FromUav(TruePose(), config_.depth.offset);
    RenderDepthInto(scene_, true_cam, f.intrinsics, config_.depth, &rng_depth_, &zbuf_, &f.image);
    f.camera = CameraPose::FromUav(EstimatedPose(), config_.depth.offset);
    if (!depth_) depth_.emplace();
    std::swap(*depth_, f);
  }
  if (t_ >= next_range_ - 1e-9) {
    next_range_ += 1.0 / config_.rangefinder_rate_hz;
    SimRangefinders rf;
    rf.stamp = t_;
    rf.roll = s.roll;
    rf.pitch = s.pitch;
    const Eigen::Vector3d up = r.col(2);
    rf.lower = RenderRangefinder(scene_, s.position + r * config_.rangefinder.offset_down, -up,
                                 config_.rangefinder, &rng_range_);
    rf.upper = RenderRangefinder(scene_, s.position + r * config_.rangefinder.offset_up, up, config_.rangefinder,
                                 &rng_range_);
    // The rangefinders sit 0.2 m from the body centre: report centre-to-surface.
    if (std::isfinite(rf.lower)) rf.lower += config_.rangefinder.offset_down.norm();
    if (std::isfinite(rf.upper)) rf.upper += config_.rangefinder.offset_up.norm();
    range_ = rf;
  }
}

void Simulator::Step() {
  const double dt = config_.physics_dt;
  UpdateLocalisation(dt);
  const Pose est = EstimatedPose();
  const Eigen::Vector3d wind = wind_ + Eigen::Vector3d(config_.wind.mean.x(), config_.wind.mean.y(), 0.0);
  if (config_.wind.compensation_time > 0.0)
    wind_compensated_ += (wind - wind_compensated_) * std::min(1.0, dt / config_.wind.compensation_time);
  uav_.Step(t_, dt, est.position, est.yaw, wind - wind_compensated_);
  ++steps_;
  t_ = steps_ * dt;  // no accumulated rounding: time is steps * dt
  const UavState& s = uav_.state();
  // The exact distance is the most expensive query of a step. Far from everything it
  // need not be asked every step: no part of the body moves faster than
  // kBodySpeedBound, so after a clearance c the next check is due only when the body
  // could have come within kExactBelow of a surface. Clearances below that are exact
  // (min_clearance is exact when below it), and so is every collision.
  if (steps_ >= next_clearance_step_) {
    clearance_ = scene_.Clearance(s.position, config_.body_half, s.yaw, config_.clearance_search);
    min_clearance_ = std::min(min_clearance_, clearance_);
    const long skip = static_cast<long>((clearance_ - kExactBelow) / (kBodySpeedBound * dt));
    next_clearance_step_ = steps_ + std::max(1L, skip);
  }
  const bool contact = clearance_ <= 0.0;
  if (contact && !in_contact_) collisions_.push_back({t_, s.position});
  in_contact_ = contact;
  RenderDueSensors();
}

void Simulator::RunFor(double seconds) {
  const long n = std::lround(seconds / config_.physics_dt);
  for (long i = 0; i < n; ++i) Step();
}

std::optional<SimScan> Simulator::TakeScan() {
  std::optional<SimScan> s;
  s.swap(scan_);
  return s;
}

std::optional<SimDepthFrame> Simulator::TakeDepthFrame() {
  std::optional<SimDepthFrame> f;
  f.swap(depth_);
  return f;
}

std::optional<SimRangefinders> Simulator::TakeRangefinders() {
  std::optional<SimRangefinders> r;
  r.swap(range_);
  return r;
}

}  // namespace uavm::sim
