// lua_bench.cc — One 50 Hz tick through the Lua host (docs/performance.md).
//
// Target (../shared/DESIGN.md): one tick through Lua (mission state machine + trajectory
// generation) <= 20 us median, p99.9 <= 200 us, no GC pause over 1 ms. The flythrough
// mission is held in its approach state (a window 8 m ahead, two estimates in ctx), so
// every tick runs the state machine, a goal computation and a 40-point line reference.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include <lua5.4/lua.hpp>

#include "bindings/mission_host.h"

namespace uavm::lua {
namespace {

std::vector<WindowEstimate> Windows() {
  std::vector<WindowEstimate> w(2);
  for (int i = 0; i < 2; ++i) {
    w[i].id = i;
    w[i].x << 0.0, 4.0 * i, 2.5, 0.0, 2.0, 2.0;
    w[i].safe = true;
    w[i].detections = 50;
    w[i].P = WindowCovariance::Identity() * 1e-4;
  }
  return w;
}

void BM_LuaTickFlythrough(benchmark::State& state) {
  MissionHost host(std::string(UAVM_SOURCE_DIR) + "/missions/flythrough.lua");
  const std::vector<WindowEstimate> windows = Windows();
  MissionInput in;
  in.windows = &windows;
  in.best_id = 0;
  in.pose.position = {-8.0, 0.0, 2.5};
  std::string error;
  if (!host.Load({{"hover_time", "1e9"}}, in, &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  std::vector<double> samples;
  samples.reserve(1 << 20);
  double t = 0.0;
  for (auto _ : state) {
    in.t = (t += 0.02);
    const auto t0 = std::chrono::steady_clock::now();
    const MissionCommand& cmd = host.Tick(in);
    samples.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    benchmark::DoNotOptimize(cmd.trajectory.size);
  }
  std::sort(samples.begin(), samples.end());
  auto pct = [&](double p) { return samples[std::min(samples.size() - 1, static_cast<std::size_t>(p * samples.size()))]; };
  state.counters["p50_us"] = pct(0.5);
  state.counters["p99_us"] = pct(0.99);
  state.counters["p99.9_us"] = pct(0.999);
  state.counters["max_us"] = samples.back();
  state.counters["errors"] = host.errors();
  state.counters["lua_kb"] = host.sandbox().memory_used() / 1024.0;
}
BENCHMARK(BM_LuaTickFlythrough)->Iterations(200000);

// The CPU-budget watchdog's cost on a compute-heavy script: the same loop called through
// the sandbox (count hook installed and the budget armed, as every tick runs) and through a
// bare lua_pcall with no hook at all.
void LoopBench(benchmark::State& state, bool watched) {
  SandboxLimits limits;
  limits.call_budget_s = 10.0;  // measure the watchdog's cost, not its verdict
  MissionHost host(std::string(UAVM_SOURCE_DIR) + "/missions/flythrough.lua", {}, limits);
  lua_State* L = host.sandbox().L();
  luaL_loadstring(L, "local s = 0 for i = 1, 100000 do s = s + math.sin(i) * i end return s");
  const int ref = luaL_ref(L, LUA_REGISTRYINDEX);
  std::string error;
  if (!watched) lua_sethook(L, nullptr, 0, 0);
  for (auto _ : state) {
    lua_rawgeti(L, LUA_REGISTRYINDEX, ref);
    const bool ok = watched ? host.sandbox().Call(0, 1, &error) : lua_pcall(L, 0, 1, 0) == LUA_OK;
    if (!ok) {
      state.SkipWithError(watched ? error.c_str() : lua_tostring(L, -1));
      break;
    }
    if (!watched && lua_gethook(L) != nullptr) {
      state.SkipWithError("a hook is installed on the unwatched path");
      break;
    }
    lua_pop(L, 1);
  }
}
void BM_LuaComputeWithWatchdog(benchmark::State& state) { LoopBench(state, true); }
void BM_LuaComputeWithoutHook(benchmark::State& state) { LoopBench(state, false); }
BENCHMARK(BM_LuaComputeWithWatchdog)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LuaComputeWithoutHook)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace uavm::lua

BENCHMARK_MAIN();
