// sim_autopilot.cc — The simulator behind a MAVLink autopilot endpoint (see sim_autopilot.h).
#include "programs/sim_autopilot.h"

#include <poll.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace uavm::programs {

using mavlink::MavlinkDriver;
using mavlink::UdpTransport;

namespace {
constexpr double kLockstepWait = 1.0;  // [s, wall] at most, for loopback datagrams to arrive
constexpr double kFeedForwardDt = 0.1;  // [s] the set-point's velocity extrapolated this far
}  // namespace

// The simulated UAV as the endpoint sees it: the localisation's estimate, the latest
// rangefinder readings, and a position set-point (with its velocity) for the tracker.
class SimAutopilotDriver::Vehicle : public mavlink::Vehicle {
 public:
  explicit Vehicle(sim::Simulator* s) : sim_(s) {}
  mavlink::VehicleState State() const override {
    mavlink::VehicleState v;
    v.pose = sim_->EstimatedPose();
    v.velocity = sim_->EstimatedVelocity();
    return v;
  }
  mavlink::VehicleRanges Ranges() const override { return ranges_; }
  void SetPositionTarget(const mavlink::PositionTarget& t) override {
    TrajectoryReference ref;
    ref.dt = kFeedForwardDt;
    const Eigen::Vector3d& p = t.position;
    ref.Push({p.x(), p.y(), p.z(), t.yaw});
    if (t.velocity) {
      const Eigen::Vector3d q = p + *t.velocity * kFeedForwardDt;
      ref.Push({q.x(), q.y(), q.z(), t.yaw});
    }
    sim_->SetReference(ref);
  }
  void SetRanges(double lower, double upper) {
    ranges_.lower = lower;
    ranges_.upper = upper;
  }

 private:
  sim::Simulator* sim_;
  mavlink::VehicleRanges ranges_;
};

// What the simulator's sensors bring, split: the LiDAR, the depth camera and the modes
// to the engine in process (the scans also shared over MAVLink); the rangefinders to the
// vehicle, whose autopilot sends them as DISTANCE_SENSOR; the odometry nowhere (it comes
// as ODOMETRY).
class SimAutopilotDriver::Filter : public SensorSink {
 public:
  Filter(SensorSink* engine, Vehicle* vehicle, MavlinkDriver* driver, double* scan_wall = nullptr)
      : engine_(engine), vehicle_(vehicle), driver_(driver), scan_wall_(scan_wall) {}
  void OnOdometry(const Odometry&) override {}
  void OnScan(double t, const LaserScan& scan, const Pose& pose, bool sensitivity) override {
    if (scan_wall_) *scan_wall_ = mavlink::WallSeconds();
    engine_->OnScan(t, scan, pose, sensitivity);
    driver_->ShareScan(scan);
  }
  void OnDepthFrame(double t, const DepthImage& image, const CameraIntrinsics& k, const CameraPose& camera) override {
    engine_->OnDepthFrame(t, image, k, camera);
  }
  void OnDepthDetections(double t, const std::vector<DepthWindowDetection>& d) override { engine_->OnDepthDetections(t, d); }
  void OnRangefinders(double, double lower, double upper, double, double) override { vehicle_->SetRanges(lower, upper); }
  void OnLidarMode(bool sensitivity) override { engine_->OnLidarMode(sensitivity); }
  void CountFault(InputFault fault, std::int64_t n) override { engine_->CountFault(fault, n); }

 private:
  SensorSink* engine_;
  Vehicle* vehicle_;
  MavlinkDriver* driver_;
  double* scan_wall_;
};

SimAutopilotDriver::SimAutopilotDriver(sim::SimDriver* sim, const SimAutopilotOptions& options)
    : sim_(sim), options_(options), vehicle_(std::make_unique<Vehicle>(&sim->simulator())) {
  std::string error;
  mavlink::UdpOptions ep;  // 127.0.0.1, a free port, answering whoever spoke
  endpoint_link_ = UdpTransport::Open(ep, &error);
  if (!endpoint_link_) throw std::runtime_error("--autopilot mavlink: the autopilot's socket: " + error);
  mavlink::UdpOptions dr;
  dr.remote_host = "127.0.0.1";
  dr.remote_port = endpoint_link_->local_port();
  driver_link_ = UdpTransport::Open(dr, &error);
  if (!driver_link_) throw std::runtime_error("--autopilot mavlink: the bridge's socket: " + error);

  mavlink::EndpointConfig ec;
  ec.flavor = options.flavor;
  ec.odometry_period_s = 0.01;      // due at every 20 ms tick (the grid never slips past one)
  ec.rangefinder_period_s = 0.01;   // the simulated rangefinders' 50 Hz, as they come
  endpoint_ = std::make_unique<mavlink::AutopilotEndpoint>(ec, vehicle_.get());
  mavlink::MavlinkDriverConfig dc;
  dc.bridge.setpoint_rate_hz = options.setpoint_rate_hz;
  driver_ = std::make_unique<MavlinkDriver>(dc, driver_link_.get());
}

SimAutopilotDriver::~SimAutopilotDriver() = default;

void SimAutopilotDriver::PumpEndpoint(double now_s) {
  // Everything the driver wrote, then the endpoint's own tick (mavlink::Pump).
  const double deadline = mavlink::WallSeconds() + kLockstepWait;
  std::uint8_t buf[2048];
  while (endpoint_stats_.bytes_in < driver_->link_stats().bytes_out) {
    const long n = endpoint_link_->Read(buf, sizeof(buf));
    if (n > 0) {
      endpoint_stats_.bytes_in += static_cast<std::uint64_t>(n);
      endpoint_->Receive(buf, static_cast<std::size_t>(n), now_s);
      endpoint_->EndOfDatagram(now_s);
      continue;
    }
    const double left = deadline - mavlink::WallSeconds();
    if (n < 0 || left <= 0) break;
    pollfd p{endpoint_link_->fd(), POLLIN, 0};
    ::poll(&p, 1, std::max(1, static_cast<int>(left * 1000)));
  }
  mavlink::Pump(*endpoint_link_, *endpoint_, now_s, &endpoint_stats_);
}

void SimAutopilotDriver::Start(SensorSink* sink) {
  Filter filter(sink, vehicle_.get(), driver_.get());
  sim_->Start(&filter);
  const double t = sim_->simulator().time();
  driver_->Exchange(sink, t);  // our heartbeat: the autopilot answers whoever spoke
  PumpEndpoint(t);
  driver_->Exchange(sink, t, endpoint_stats_.bytes_out, kLockstepWait);
}

DriverStep SimAutopilotDriver::Advance(SensorSink* sink) {
  PumpEndpoint(sim_->simulator().time());  // the set-points of the last tick are flown from now
  Filter filter(sink, vehicle_.get(), driver_.get(), &last_scan_wall_s_);
  const double scan_before = last_scan_wall_s_;
  DriverStep step = sim_->Advance(&filter);
  scan_in_last_advance_ = last_scan_wall_s_ != scan_before;
  PumpEndpoint(step.t);  // odometry, rangefinders, heartbeat
  driver_->Exchange(sink, step.t, endpoint_stats_.bytes_out, kLockstepWait);
  if (options_.operator_offboard && !offboard_requested_) {
    std::string why;  // not yet (no heartbeat, PX4's second of set-points): again next tick
    offboard_requested_ = driver_->Request(mavlink::ModeRequest::kInControl, &why);
  }
  return step;
}

void SimAutopilotDriver::Send(const EngineOutput& out) {
  const MissionCommand& cmd = *out.command;
  if (cmd.lidar_indoor)
    sim_->simulator().SetLidarMode(*cmd.lidar_indoor ? sim::LidarMode::kSensitivity : sim::LidarMode::kStability);
  driver_->Send(out);
}

}  // namespace uavm::programs
