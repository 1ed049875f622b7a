// mavlink_latency_bench.cc — From a LiDAR scan reaching the engine to the set-point that
// follows it leaving over the MAVLink bridge (docs/performance.md, "MAVLink bridge latency").
//
// The thesis mission (missions/enter_explore_exit.lua, MBZIRC arena, seed 1) flown as
// `uavm sim --autopilot mavlink` flies it: the simulator behind the PX4-like autopilot on
// loopback UDP, the engine behind the MavlinkDriver. For every tick in which a scan arrived,
// the wall time from the scan handed to the engine (its detector runs on it) through the
// engine's tick (estimator, the Lua mission, command check, bumper) to the
// SET_POSITION_TARGET_LOCAL_NED written to the UDP socket. The rest of that tick's physics
// (at most one 10 ms step without rendering, a few microseconds) and the autopilot's share of
// the loopback exchange fall inside the interval too. Median, p99, p99.9 and maximum [us].
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "programs/sim_mission.h"

namespace uavm::programs {
namespace {

void BM_ScanToSetpointOverTheBridge(benchmark::State& state) {
  std::vector<double> latency;
  SimSummary summary;
  for (auto _ : state) {
    SimMissionOptions o;
    o.mission = std::string(UAVM_SOURCE_DIR) + "/missions/enter_explore_exit.lua";
    o.world = std::string(UAVM_SOURCE_DIR) + "/examples/worlds/mbzirc_building.lua";
    o.library_dirs = {std::string(UAVM_SOURCE_DIR) + "/missions"};
    o.autopilot = "mavlink";
    SimMission sim(o);
    std::string error;
    if (!sim.Start(&error)) {
      state.SkipWithError(error.c_str());
      return;
    }
    latency.clear();
    while (sim.Tick()) {
      const SimAutopilotDriver& ap = *sim.autopilot();
      const double sent = sim.autopilot()->driver().last_setpoint_wall_s();
      if (ap.scan_in_last_advance() && sent > ap.last_scan_wall_s()) latency.push_back((sent - ap.last_scan_wall_s()) * 1e6);
    }
    summary = sim.Summary();
  }
  if (latency.empty()) {
    state.SkipWithError("no scan was followed by a set-point");
    return;
  }
  std::sort(latency.begin(), latency.end());
  auto pct = [&](double p) { return latency[std::min(latency.size() - 1, static_cast<std::size_t>(p * latency.size()))]; };
  state.counters["scans"] = static_cast<double>(latency.size());
  state.counters["p50_us"] = pct(0.5);
  state.counters["p99_us"] = pct(0.99);
  state.counters["p99.9_us"] = pct(0.999);
  state.counters["max_us"] = latency.back();
  state.counters["success"] = summary.success ? 1 : 0;
}
BENCHMARK(BM_ScanToSetpointOverTheBridge)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace uavm::programs

BENCHMARK_MAIN();
