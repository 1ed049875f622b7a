// endpoint_tool.cc — A PX4-like autopilot on a UDP port, for `uavm run --autopilot mavlink`
// end to end (tests/mavlink/run_autopilot_check.sh): the AutopilotEndpoint over a vehicle
// that moves towards its set-point with a first-order lag, on the wall clock.
//
//   uavm_mavlink_endpoint SECONDS   prints "port N" at once, then flies for SECONDS and
//                                   prints "mode M setpoints N refused N" at the end
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "drivers/mavlink/autopilot_endpoint.h"
#include "drivers/mavlink/link.h"
#include "drivers/mavlink/transport.h"

namespace {

using namespace uavm::mavlink;

class LagVehicle : public Vehicle {
 public:
  LagVehicle() {
    state_.pose.position = {1.0, 2.0, 1.5};
    target_.position = state_.pose.position;
  }
  VehicleState State() const override { return state_; }
  VehicleRanges Ranges() const override {
    VehicleRanges r;
    r.lower = state_.pose.position.z();
    return r;
  }
  void SetPositionTarget(const PositionTarget& t) override { target_ = t; }
  void Step(double dt) {
    const Eigen::Vector3d old = state_.pose.position;
    state_.pose.position += std::min(1.0, 2.0 * dt) * (target_.position - state_.pose.position);
    state_.pose.yaw = target_.yaw;
    state_.velocity = (state_.pose.position - old) / dt;
  }

 private:
  VehicleState state_;
  PositionTarget target_;
};

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 10.0;
  std::string error;
  auto link = UdpTransport::Open(UdpOptions{}, &error);  // 127.0.0.1, a free port
  if (!link) {
    std::fprintf(stderr, "endpoint: %s\n", error.c_str());
    return 2;
  }
  std::printf("port %d\n", link->local_port());
  std::fflush(stdout);
  LagVehicle vehicle;
  AutopilotEndpoint endpoint(EndpointConfig{}, &vehicle);
  PumpStats stats;
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (t > seconds) break;
    Pump(*link, endpoint, t, &stats);
    vehicle.Step(0.01);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::printf("mode %s setpoints %llu refused %llu\n", endpoint.ModeName().c_str(),
              static_cast<unsigned long long>(endpoint.setpoints_received()),
              static_cast<unsigned long long>(endpoint.setpoints_refused()));
  return 0;
}
