// sim_driver.cc — The simulator behind the driver interface (see sim_driver.h).
#include "drivers/sim/sim_driver.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace uavm::sim {

SimDriver::SimDriver(Simulator* simulator)
    : simulator_(simulator),
      passages_(*simulator),
      steps_per_tick_(std::max(1, static_cast<int>(std::lround(kTick / simulator->config().physics_dt)))) {}

void SimDriver::Hand(const SimRangefinders& r, SensorSink* sink) {
  sink->OnRangefinders(r.stamp, r.lower, r.upper, r.roll, r.pitch);
}

void SimDriver::HandOdometry(SensorSink* sink) const {
  sink->OnLidarMode(simulator_->lidar_mode() == LidarMode::kSensitivity);
  Odometry o;
  o.t = simulator_->time();
  o.pose = simulator_->EstimatedPose();
  o.velocity = simulator_->EstimatedVelocity();
  sink->OnOdometry(o);
}

void SimDriver::Start(SensorSink* sink) {
  // The sensors fired at t = 0: the rangefinders now (the altitude the first pose needs);
  // the scan and the depth frame with the first tick, as ever.
  if (auto r = simulator_->TakeRangefinders()) Hand(*r, sink);
  HandOdometry(sink);
}

DriverStep SimDriver::Advance(SensorSink* sink) {
  Simulator& s = *simulator_;
  taken_ = Taken{};
  using Clock = std::chrono::steady_clock;
  Clock::duration simulating{};
  for (int i = 0; i < steps_per_tick_; ++i) {
    const auto t0 = Clock::now();
    s.Step();
    simulating += Clock::now() - t0;
    if (auto scan = s.TakeScan(); scan && s.time() >= lidar_silent_until_) {
      ApplyRplidarArrayConvention(scan->scan);
      sink->OnScan(scan->stamp, scan->scan, scan->pose, scan->mode == LidarMode::kSensitivity);
      taken_.scan = true;
      taken_.scan_truth = scan->truth;
    }
    if (auto f = s.TakeDepthFrame(); f && s.time() >= depth_silent_until_) {
      sink->OnDepthFrame(f->stamp, f->image, f->intrinsics, f->camera);
      taken_.depth = true;
    }
    if (auto r = s.TakeRangefinders()) {
      Hand(*r, sink);
      taken_.rangefinders = r;
    }
    if (const WorldWindow* w = passages_.Update(s)) {
      taken_.passage = w;
      taken_.passage_t = s.time();
    }
  }
  simulation_s_ = std::chrono::duration<double>(simulating).count();
  HandOdometry(sink);
  DriverStep step;
  step.kind = DriverStep::kTick;
  step.t = s.time();
  return step;
}

void SimDriver::Send(const EngineOutput& out) {
  const MissionCommand& cmd = *out.command;
  if (cmd.lidar_indoor) simulator_->SetLidarMode(*cmd.lidar_indoor ? LidarMode::kSensitivity : LidarMode::kStability);
  if (cmd.kind == MissionCommand::Kind::kTrajectory) simulator_->SetReference(cmd.trajectory);
  else if (cmd.kind == MissionCommand::Kind::kHover && cmd.hold)
    simulator_->HoldAt({cmd.hold->x, cmd.hold->y, cmd.hold->z}, cmd.hold->yaw);
  else if (cmd.kind == MissionCommand::Kind::kHover)
    simulator_->Hover();
}

void SimDriver::OnAltitude(double, double altitude) { simulator_->SetAltitudeEstimate(altitude); }

bool SimDriver::Silence(const std::string& sensor, double until) {
  if (sensor == "lidar") lidar_silent_until_ = until;
  else if (sensor == "depth") depth_silent_until_ = until;
  else return false;
  return true;
}

}  // namespace uavm::sim
