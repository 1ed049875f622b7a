// sim_mission.h — A mission flown in the built-in simulator, one engine tick at a time.
//
// The simulator as a driver (SimDriver) ticked by the runtime (EngineRunner, EngineLoop)
// on simulated time: 50 Hz ticks, physics at its own step. Keeps what the summary reports
// from the truth the engine never sees: window passages, collisions, and the estimates the
// mission flew through scored against the world's windows. `uavm sim`, `uavm repl`, `uavm test` and the
// Lua `uavm.Sim` object all fly through this class, so they behave the same.
//
// Its summary is scored from the truth by TruthScorer (window errors, SAFE estimates, the
// hover after an error) and the simulator's passage counter (which window, which way).
//
// Test missions also get a `sim` table in their Lua state (the simulator's test API):
// sim.truth() -> {x, y, z, yaw}, sim.sensor_fault("lidar" | "depth", seconds) silences a
// sensor from now on, sim.time().
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bindings/engine_config.h"
#include "drivers/report/flight_record.h"
#include "drivers/sim/sim_driver.h"
#include "drivers/sim/simulator.h"
#include "programs/explored_area.h"
#include "programs/sim_autopilot.h"
#include "programs/sim_recorder.h"
#include "programs/summary_json.h"
#include "programs/truth_scorer.h"
#include "runtime/engine_loop.h"
#include "runtime/engine_runner.h"

namespace uavm::programs {

using runtime::EngineLoop;

struct SimMissionOptions {
  std::string mission, world;
  unsigned long seed = 1;
  EstimationMode mode = EstimationMode::kLidarApriori;
  double time_limit = 600.0;                 // [s] simulated
  std::vector<std::pair<std::string, std::string>> params;
  int depth_w = 160, depth_h = 90;
  double lua_budget = 0.005;                 // [s] CPU per tick
  double lua_memory_mb = 64;
  bool bumper = true;
  bool record = false;                       // keep a FlightRecord for a report
  int max_mission_errors = 0;                // --max-mission-errors: fail after N failing ticks in a row
  std::vector<std::string> library_dirs;     // after the mission's own directory
  // "": the engine flies the simulator directly; "mavlink": through the MAVLink bridge, the
  // simulator behind a PX4-like autopilot on loopback UDP (sim_autopilot.h);
  // "mavlink-ardupilot": the same behind an ArduPilot-Copter-like one (GUIDED,
  // LOCAL_POSITION_NED + ATTITUDE).
  std::string autopilot;
  // --config: pipeline, bumper, limits, wall-following defaults, input checks (the mode and
  // the bumper switch are the fields above; a-priori windows when the world has none).
  lua::EngineConfig engine;
};

// The summary of a flight in the simulator: everything is known here (the truth too).
// Json() gives the one schema every way of flying shares (summary_json.h).
struct SimSummary {
  bool success = false, finished = false;
  std::string message;
  int collisions = 0, mission_errors = 0, commands_refused = 0, trajectories_cut = 0, windows_entered = 0;
  double min_clearance_m = 0, sim_time_s = 0, wall_time_s = 0, real_time_factor = 0;
  std::vector<WindowScore> windows;              // window_errors
  std::vector<SafeEstimateScore> safe_estimates;
  int false_safe_estimates = 0;
  std::vector<sim::Passage> passages;
  std::vector<sim::Collision> collision_events;  // when and where (for people; the JSON has the count)
  std::optional<AfterFirstError> after_first_error;
  ExploredSummary explored;                      // the rooms entered: reachable and explored area
  double max_position_error = 0, max_yaw_error = 0;
  bool used_closed_window = false;
  std::string world, mission, mode;
  unsigned long seed = 0;
  std::string last_error;  // the mission's last error (for people; not in the JSON)
  Json ToJson() const;
  // The passages counted by direction, for people: "1 in, 1 out" ("none" without any).
  std::string PassageCounts() const;
};

class SimMission {
 public:
  // Loads the world; throws sim::WorldError (with the file and key path) when it is bad.
  explicit SimMission(const SimMissionOptions& options);

  // Loads the mission. False with file:line when it cannot start.
  bool Start(std::string* error);
  // One 20 ms engine tick. False once the mission finished or the time limit is reached.
  bool Tick();
  bool done() const { return runner_->summary().finished || simulator_->time() >= options_.time_limit; }
  SimSummary Summary() const;
  // Why the flight stopped before the mission finished or the time limit (the summary's
  // message then): "interrupted", "the prompt was left ...".
  void StoppedBy(const std::string& reason) { stopped_by_ = reason; }

  sim::Simulator& simulator() { return *simulator_; }
  runtime::EngineRunner& runner() { return *runner_; }
  const sim::Simulator& simulator() const { return *simulator_; }
  // The simulator behind a MAVLink autopilot (options.autopilot "mavlink"), else null.
  SimAutopilotDriver* autopilot() { return autopilot_.get(); }
  EngineLoop& loop() { return *loop_; }
  const EngineLoop& loop() const { return *loop_; }
  const sim::World& world() const { return world_; }
  const SimMissionOptions& options() const { return options_; }
  const MissionCommand& last_command() const { return last_command_; }
  // Wall time [s] the engine (detectors, estimator, mission, command check; not the
  // simulator) spent in the last Tick: for the tick-time distribution benchmark.
  double last_engine_seconds() const { return engine_s_; }
  // The part of it before the command was sent (the tick's latency against the 50 Hz).
  double last_output_seconds() const { return output_s_; }

  // The flight for its report (options.record), with the summary's fields as a table.
  report::FlightRecord Record() const;

  // Silences a sensor ("lidar" or "depth") for `seconds` of simulated time from now.
  bool SensorFault(const std::string& sensor, double seconds);

  static constexpr double kTick = sim::SimDriver::kTick;  // [s]

 private:
  void RegisterTestApi();
  SimMissionOptions options_;
  sim::World world_;
  sim::SimConfig config_;
  std::unique_ptr<sim::Simulator> simulator_;
  std::unique_ptr<sim::SimDriver> driver_;
  std::unique_ptr<SimAutopilotDriver> autopilot_;  // wraps driver_ when flying through MAVLink
  std::unique_ptr<EngineLoop> loop_;
  std::unique_ptr<runtime::EngineRunner> runner_;
  TruthScorer truth_;
  std::unique_ptr<ExploredArea> explored_;  // fed every scan with its true pose
  std::string stopped_by_;
  MissionCommand last_command_;
  std::chrono::steady_clock::time_point wall0_;
  double wall_s_ = 0;
  double engine_s_ = 0, output_s_ = 0;
  std::unique_ptr<SimRecorder> recorder_;
  int seen_errors_ = 0, seen_refused_ = 0, seen_cut_ = 0, seen_reloads_ = 0;
  std::size_t seen_log_ = 0;
  std::string seen_operator_;  // the operator override's state at the last tick (events when it changes)
  void RecordTick(const MissionCommand& cmd);
};

}  // namespace uavm::programs
