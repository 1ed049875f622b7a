// mission_bench.cc — Whole missions through SimMission: the real-time factor and the
// distribution of the engine's tick time (docs/performance.md).
//
// The whole thesis task (missions/enter_explore_exit.lua) in the MBZIRC arena, seed 1, as
// `uavm sim` flies it. Per 20 ms tick, the engine's share (detectors on the scans and
// frames that arrived, estimator, the Lua mission, command check and bumper; not the
// simulator's rendering and physics) is timed; its median, p99, p99.9 and maximum are
// reported with the whole run's real-time factor; and the part of each tick up to the
// command sent (`out_*`: the latency the 50 Hz output sees; the collector's step follows).
// Targets (../shared/DESIGN.md): whole mission >= 500x real time LiDAR only, >= 100x with
// the depth camera rendered.
//
// Two ways of running the same flights:
//   BM_WholeMission       as fast as possible: the real-time factor. The next tick comes
//                         after the simulator's ~40 µs of physics, so engine work handed to a
//                         worker (the frontier explorer's plan, the depth detector) is
//                         mostly still being done and waited for: its tick figures are an
//                         upper bound, not the drone's.
//   BM_WholeMissionPaced  one tick every 20 ms of wall time, as the engine runs on the
//                         drone (EngineRunner's 50 Hz): the tick latency against the 50 Hz
//                         deadline, workers given the rest of the period. Takes the
//                         missions' own time (~85 s each, 6 min in all).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <thread>
#include <vector>

#include "bindings/explorer_worker.h"
#include "programs/sim_mission.h"

namespace uavm::programs {
namespace {

// The flights measured: the whole mission in each estimation mode, and two misbehaving
// missions (an error every tick after 3 s; a runaway loop every tick after 2 s, stopped by
// the CPU budget) for 60 s in the MBZIRC arena.
struct Flight {
  const char* label;
  const char* mission;  // relative to the source directory
  EstimationMode mode;
  double time_limit;
};
const Flight kFlights[] = {
    {"lidar+apriori", "missions/enter_explore_exit.lua", EstimationMode::kLidarApriori, 600.0},
    {"realsense+lidar+apriori", "missions/enter_explore_exit.lua", EstimationMode::kRealsenseLidarApriori, 600.0},
    {"realsense+lidar", "missions/enter_explore_exit.lua", EstimationMode::kRealsenseLidar, 600.0},
    {"error every tick (lidar+apriori)", "tests/missions/error_midflight.lua", EstimationMode::kLidarApriori, 60.0},
    {"runaway loop every tick (lidar+apriori)", "tests/missions/endless_loop.lua", EstimationMode::kLidarApriori, 60.0},
};

void RunFlight(benchmark::State& state, bool paced) {
  const Flight& f = kFlights[state.range(0)];
  std::vector<double> ticks, outputs;
  ticks.reserve(1 << 16);
  outputs.reserve(1 << 16);
  SimSummary summary;
  for (auto _ : state) {
    SimMissionOptions o;
    o.mission = std::string(UAVM_SOURCE_DIR) + "/" + f.mission;
    o.world = std::string(UAVM_SOURCE_DIR) + "/examples/worlds/mbzirc_building.lua";
    o.mode = f.mode;
    o.time_limit = f.time_limit;
    o.library_dirs = {std::string(UAVM_SOURCE_DIR) + "/missions"};
    SimMission sim(o);
    std::string error;
    if (!sim.Start(&error)) {
      state.SkipWithError(error.c_str());
      return;
    }
    ticks.clear();
    outputs.clear();
    const lua::ExplorerWorker::Blocked blocked0 = lua::ExplorerWorker::TotalBlocked();
    constexpr std::chrono::milliseconds kPeriod(20);
    auto next = std::chrono::steady_clock::now();
    for (;;) {
      if (paced) {
        next += kPeriod;
        std::this_thread::sleep_until(next);
      }
      if (!sim.Tick()) break;
      ticks.push_back(sim.last_engine_seconds() * 1e6);
      outputs.push_back(sim.last_output_seconds() * 1e6);
    }
    summary = sim.Summary();
    // How often a tick found the explorer's job still under way, and how long it waited.
    const lua::ExplorerWorker::Blocked blocked = lua::ExplorerWorker::TotalBlocked();
    state.counters["explorer_waits"] = static_cast<double>(blocked.waits - blocked0.waits);
    state.counters["explorer_wait_ms"] = 1e3 * (blocked.seconds - blocked0.seconds);
  }
  std::sort(ticks.begin(), ticks.end());
  std::sort(outputs.begin(), outputs.end());
  auto at = [](const std::vector<double>& v, double p) { return v[std::min(v.size() - 1, static_cast<std::size_t>(p * v.size()))]; };
  auto pct = [&](double p) { return at(ticks, p); };
  // To the command sent: the tick's latency against the 50 Hz deadline (the collector's
  // step after it is not).
  state.counters["out_p50_us"] = at(outputs, 0.5);
  state.counters["out_p99.9_us"] = at(outputs, 0.999);
  state.counters["out_max_us"] = outputs.back();
  if (!paced) state.counters["real_time_factor"] = summary.real_time_factor;
  state.counters["sim_s"] = summary.sim_time_s;
  state.counters["tick_p50_us"] = pct(0.5);
  state.counters["tick_p99_us"] = pct(0.99);
  state.counters["tick_p99.9_us"] = pct(0.999);
  state.counters["tick_max_us"] = ticks.back();
  state.counters["success"] = summary.success ? 1 : 0;
  state.SetLabel(f.label);
}
void BM_WholeMission(benchmark::State& state) { RunFlight(state, false); }
void BM_WholeMissionPaced(benchmark::State& state) { RunFlight(state, true); }
BENCHMARK(BM_WholeMission)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_WholeMissionPaced)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace uavm::programs

BENCHMARK_MAIN();
