// sim_driver.h — The built-in simulator as a driver: its sensors in, the command to its tracker.
//
// Each Advance steps the physics to the next 20 ms tick and hands over what the sensors
// took on the way (scans with the RPLIDAR array convention applied, depth frames,
// rangefinder readings), then the localisation's estimate as odometry. The engine's
// altitude comes back through OnAltitude and is what the simulated tracker flies on, as
// the altitude filter's output feeds a real UAV's state estimation. Sends: a trajectory to
// the tracker, a hover (hold the estimated position), the LiDAR's mode.
//
// For tests and scoring it also keeps the truth the engine never sees: passages through
// open windows (counted per physics step), and sensors silenced on request.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "drivers/sim/passages.h"
#include "drivers/sim/simulator.h"
#include "engine/driver.h"

namespace uavm::sim {

class SimDriver : public Driver {
 public:
  static constexpr double kTick = 0.02;  // [s]

  explicit SimDriver(Simulator* simulator);

  void Start(SensorSink* sink) override;
  DriverStep Advance(SensorSink* sink) override;
  void Send(const EngineOutput& output) override;
  void OnAltitude(double t, double altitude) override;

  // Silences a sensor ("lidar" or "depth") until simulated time `until`; false for an
  // unknown sensor.
  bool Silence(const std::string& sensor, double until);

  // What the last Advance brought (for the flight record).
  struct Taken {
    bool scan = false, depth = false;
    Pose scan_truth;  // the true pose the scan was taken from (when scan)
    std::optional<SimRangefinders> rangefinders;
    const WorldWindow* passage = nullptr;  // a window passed through, and when
    double passage_t = 0.0;
  };
  const Taken& taken() const { return taken_; }
  int passages() const { return passages_.count(); }
  // Every passage so far (window, direction, time).
  const std::vector<Passage>& passage_log() const { return passages_.log(); }
  // Wall time [s] the last Advance spent in the simulator's physics and rendering (the
  // rest of a tick is the engine's: for the tick-time benchmark).
  double simulation_seconds() const { return simulation_s_; }
  Simulator& simulator() { return *simulator_; }
  const Simulator& simulator() const { return *simulator_; }

 private:
  void Hand(const SimRangefinders& r, SensorSink* sink);
  void HandOdometry(SensorSink* sink) const;
  Simulator* simulator_;
  PassageCounter passages_;
  int steps_per_tick_;
  double lidar_silent_until_ = -1, depth_silent_until_ = -1;
  Taken taken_;
  double simulation_s_ = 0.0;
};

}  // namespace uavm::sim
