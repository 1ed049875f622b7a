// uavm_main.cc — The `uavm` program: wires a driver, the engine pipeline and a Lua mission.
//
//   uavm sim MISSION.lua --world WORLD.lua [--seed N] [--mode M] [--report DIR]
//            [--time-limit S] [--param key=value ...] [--depth-resolution WxH] [--quiet]
//
// The simulator, the engine and the mission tick at 50 Hz on simulated time; the run ends
// when the mission calls cmd:finish or at the time limit. The last line of stdout is a JSON
// summary; exit 0 = mission succeeded without collision, 1 = ran but failed, 2 = bad input.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

#include <lua5.4/lua.hpp>

#include "bindings/mission_host.h"
#include "drivers/sim/simulator.h"
#include "drivers/sim/world_loader.h"
#include "engine/engine_pipeline.h"

using namespace uavm;

namespace {

const char* kUsage =
    "usage: uavm sim MISSION.lua --world WORLD.lua [--seed N] [--mode M] [--report DIR]\n"
    "                [--time-limit S] [--param key=value ...] [--depth-resolution WxH] [--quiet]\n"
    "\n"
    "  --mode M        realsense+lidar | realsense+lidar+apriori | lidar+apriori (default)\n"
    "  --seed N        fixes every random draw of the simulator (default 1)\n"
    "  --report DIR    write summary.json and mission.log into DIR\n"
    "  --time-limit S  simulated seconds before the run is stopped (default 600)\n"
    "  --param k=v     a mission parameter (numbers, true/false or strings)\n"
    "  --lua-budget-ms CPU budget of one mission tick (default 5)\n"
    "  --lua-memory-mb memory cap of the mission's Lua state (default 64)\n"
    "\n"
    "       uavm test MISSION.lua ...   (test missions: each has a `test` table; ends with N passed, N failed)\n"
    "\n"
    "example:\n"
    "  uavm sim missions/enter_explore_exit.lua --world examples/worlds/mbzirc_building.lua --seed 3\n"
    "  uavm test tests/missions/*_test.lua\n";

int BadInput(const std::string& msg) {
  std::fprintf(stderr, "uavm: %s\n", msg.c_str());
  return 2;
}

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\', out += c;
    else if (c == '\n') out += "\\n";
    else if (static_cast<unsigned char>(c) < 0x20) out += ' ';
    else out += c;
  }
  return out + "\"";
}

struct SimOptions {
  std::string mission, world, report;
  unsigned long seed = 1;
  EstimationMode mode = EstimationMode::kLidarApriori;
  double time_limit = 600.0;
  std::vector<std::pair<std::string, std::string>> params;
  int depth_w = 160, depth_h = 90;
  bool quiet = false;
  double lua_budget = 0.005;   // [s] CPU per tick
  double lua_memory_mb = 64;
};

struct SimResult {
  bool success = false;
  int collisions = 0, mission_errors = 0;
  double max_position_error = 0.0, max_yaw_error = 0.0;
  int windows_used = 0;
  bool used_closed_window = false;
  std::string message, json;
};

int RunSim(const SimOptions& o, SimResult* result = nullptr) {
  sim::World world;
  try {
    world = sim::LoadWorldFile(o.world);
  } catch (const sim::WorldError& e) {
    return BadInput(e.what());
  }
  sim::SimConfig cfg;
  cfg.depth_enabled = o.mode != EstimationMode::kLidarApriori;
  cfg.depth.width = o.depth_w;
  cfg.depth.height = o.depth_h;
  sim::Simulator simulator(world, cfg, o.seed);
  EnginePipeline pipeline(o.mode, world.apriori);
  // Mission libraries: $UAVM_MISSION_PATH (colon-separated), then the project's missions/.
  std::vector<std::string> libs;
  if (const char* env = std::getenv("UAVM_MISSION_PATH")) {
    std::stringstream ss(env);
    for (std::string d; std::getline(ss, d, ':');)
      if (!d.empty()) libs.push_back(d);
  }
  libs.push_back(UAVM_MISSIONS_DIR);
  lua::SandboxLimits sandbox_limits;
  sandbox_limits.call_budget_s = o.lua_budget;
  sandbox_limits.memory_bytes = static_cast<std::size_t>(o.lua_memory_mb * 1024 * 1024);
  lua::MissionHost host(o.mission, libs, sandbox_limits);
  CommandLimits limits;
  limits.fence_min = world.bounds_min;
  limits.fence_max = world.bounds_max;

  bool inside = false;
  Pose scan_pose;
  auto input = [&]() {
    lua::MissionInput in;
    in.t = simulator.time();
    in.pose = simulator.EstimatedPose();
    in.velocity = simulator.EstimatedVelocity();
    in.windows = &pipeline.estimator().estimates();
    in.best_id = pipeline.estimator().best_id();
    in.altitude = simulator.FilteredAltitude();
    in.inside = inside;
    in.lidar_mode = ToString(simulator.lidar_mode());
    if (pipeline.lidar().scan().size() > 0) {
      in.scan = &pipeline.lidar().scan();
      in.scan_pose = scan_pose;
    }
    return in;
  };
  std::string error;
  if (!host.Load(o.params, input(), &error)) return BadInput(error);

  const auto wall0 = std::chrono::steady_clock::now();
  const double tick = 0.02;
  const int steps_per_tick = std::max(1, static_cast<int>(std::lround(tick / cfg.physics_dt)));
  int rejected_commands = 0, windows_entered = 0, used_window = -1;
  long tick_count = 0;
  std::vector<double> side(simulator.windows().size(), 0.0);
  auto window_side = [&](const sim::WorldWindow& w, const Eigen::Vector3d& p) {
    const Eigen::Vector3d n(std::cos(w.geometry.yaw), std::sin(w.geometry.yaw), 0.0);
    return n.dot(p - w.geometry.center);
  };
  for (std::size_t i = 0; i < side.size(); ++i) side[i] = window_side(simulator.windows()[i], simulator.truth().position);
  struct UsedWindow {
    int id;
    WindowEstimate estimate;  // as it was when the mission committed to it
  };
  std::vector<UsedWindow> used;
  bool finished = false, success = false;
  std::string message;
  while (simulator.time() < o.time_limit && !finished) {
    for (int i = 0; i < steps_per_tick; ++i) {
      simulator.Step();
      if (auto s = simulator.TakeScan()) {
        ApplyRplidarArrayConvention(s->scan);
        pipeline.OnScan(s->scan, s->pose, inside, std::nullopt);
        scan_pose = s->pose;
      }
      if (auto f = simulator.TakeDepthFrame()) pipeline.OnDepthFrame(f->image, f->intrinsics, f->camera);
      // Passages through open windows, from the truth.
      const Eigen::Vector3d p = simulator.truth().position;
      for (std::size_t k = 0; k < side.size(); ++k) {
        const sim::WorldWindow& w = simulator.windows()[k];
        const double now = window_side(w, p);
        if (w.state == sim::OpeningState::kOpen && now * side[k] < 0.0 && sim::ApertureDistance(w, p) < 0.5 * std::min(w.geometry.width, w.geometry.height))
          ++windows_entered;
        side[k] = now;
      }
    }
    pipeline.Tick(simulator.time(), simulator.EstimatedPose().position);
    // Hot reload: an edited mission file is picked up at a tick boundary (checked every
    // 25 ticks, half a second of mission time).
    if (++tick_count % 25 == 0) host.CheckReload(input());
    const MissionCommand& cmd = host.Tick(input());
    if (cmd.lidar_indoor) simulator.SetLidarMode(*cmd.lidar_indoor ? sim::LidarMode::kSensitivity : sim::LidarMode::kStability);
    if (cmd.inside) {
      inside = *cmd.inside;
      simulator.SetInside(inside);
    }
    if (cmd.used_window >= 0) {
      // The estimate as it was when the mission committed to it is the one evaluated.
      used_window = cmd.used_window;
      if (const WindowEstimate* e = pipeline.estimator().Find(used_window)) {
        UsedWindow u{used_window, *e};
        // Estimates live in the frame of the UAV's localisation; scored in the true frame
        // they would carry the localisation error (GPS-like outside) as well. Shift by
        // the localisation error at this moment to score the estimator itself.
        u.estimate.x.head<3>() -= simulator.EstimatedPose().position - simulator.truth().position;
        used.push_back(u);
      }
    }
    if (cmd.kind == MissionCommand::Kind::kTrajectory) {
      const std::string why = CheckTrajectory(cmd.trajectory, simulator.EstimatedPose().position, limits);
      if (why.empty()) {
        simulator.SetReference(cmd.trajectory);
      } else {
        ++rejected_commands;
        if (rejected_commands <= 20) std::fprintf(stderr, "[Engine]: t=%.2f s: trajectory refused: %s (hovering)\n", simulator.time(), why.c_str());
        simulator.Hover();
      }
    } else if (cmd.kind == MissionCommand::Kind::kHover) {
      simulator.Hover();
    }
    if (cmd.finished) {
      finished = true;
      success = cmd.success;
      message = cmd.message;
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const int collisions = static_cast<int>(simulator.collisions().size());
  const bool ok = finished && success && collisions == 0;
  if (!finished) message = "time limit reached";

  std::ostringstream json;
  json.precision(6);
  json << "{\"success\": " << (ok ? "true" : "false") << ", \"collisions\": " << collisions
       << ", \"min_clearance_m\": " << simulator.min_clearance() << ", \"sim_time_s\": " << simulator.time()
       << ", \"wall_time_s\": " << wall << ", \"real_time_factor\": " << (wall > 0 ? simulator.time() / wall : 0.0)
       << ", \"windows_entered\": " << windows_entered << ", \"mode\": \"" << ToString(o.mode) << "\""
       << ", \"seed\": " << o.seed << ", \"world\": " << JsonString(world.name)
       << ", \"mission_errors\": " << host.errors() << ", \"commands_refused\": " << rejected_commands
       << ", \"message\": " << JsonString(message) << ", \"window_errors\": [";
  SimResult res;
  for (std::size_t u = 0; u < used.size(); ++u) {
    const WindowEstimate& est = used[u].estimate;
    const sim::WorldWindow* truth = nullptr;
    double best = 1e9;
    for (const auto& w : simulator.windows()) {
      const double d = sim::ApertureDistance(w, est.x.head<3>());
      if (d < best) {
        best = d;
        truth = &w;
      }
    }
    if (!truth) continue;
    double yaw = std::abs(AngleDifference(est.x[kPhi], truth->geometry.yaw));
    yaw = std::min(yaw, kPi - yaw);
    res.max_position_error = std::max(res.max_position_error, best);
    res.max_yaw_error = std::max(res.max_yaw_error, yaw);
    res.used_closed_window = res.used_closed_window || truth->state != sim::OpeningState::kOpen;
    ++res.windows_used;
    json << (u ? ", " : "") << "{\"window\": " << JsonString(truth->name) << ", \"state\": \""
         << sim::ToString(truth->state) << "\", \"estimate_id\": " << used[u].id
         << ", \"position_m\": " << best << ", \"yaw_rad\": " << yaw
         << ", \"width_m\": " << std::abs(est.x[kWidth] - truth->geometry.width)
         << ", \"height_m\": " << std::abs(est.x[kHeight] - truth->geometry.height) << "}";
  }
  json << "]}";
  if (!o.quiet) {
    std::printf("uavm sim: %s in %s, mode %s, seed %lu\n", o.mission.c_str(), world.name.c_str(), ToString(o.mode), o.seed);
    std::printf("  %s after %.1f s (%.0fx real time); %d collisions, min clearance %.2f m; %d windows entered\n",
                message.c_str(), simulator.time(), wall > 0 ? simulator.time() / wall : 0.0, collisions,
                simulator.min_clearance(), windows_entered);
    if (host.errors() > 0) std::printf("  mission errors: %d, last: %s\n", host.errors(), host.last_error().c_str());
  }
  if (!o.report.empty()) {
    mkdir(o.report.c_str(), 0755);
    std::ofstream(o.report + "/summary.json") << json.str() << "\n";
    std::ofstream log(o.report + "/mission.log");
    for (const auto& l : host.log()) log << l << "\n";
    if (!log) return BadInput("cannot write into " + o.report);
  }
  if (!o.quiet || !result) std::printf("%s\n", json.str().c_str());
  if (result) {
    res.success = ok;
    res.collisions = collisions;
    res.mission_errors = host.errors();
    res.message = message;
    res.json = json.str();
    *result = res;
  }
  return ok ? 0 : 1;
}

int SimCommand(int argc, char** argv) {
  SimOptions o;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    if (a == "--help" || a == "-h") {
      std::printf("%s", kUsage);
      std::exit(0);
    } else if (a == "--world") {
      const char* v = value();
      if (!v) return BadInput("--world needs a file");
      o.world = v;
    } else if (a == "--seed") {
      const char* v = value();
      char* end = nullptr;
      if (!v || (o.seed = std::strtoul(v, &end, 10), *end)) return BadInput("--seed needs a whole number");
    } else if (a == "--mode") {
      const char* v = value();
      const auto m = v ? ParseEstimationMode(v) : std::nullopt;
      if (!m) return BadInput(std::string("--mode: expected realsense+lidar, realsense+lidar+apriori or lidar+apriori, got '") + (v ? v : "") + "'");
      o.mode = *m;
    } else if (a == "--report") {
      const char* v = value();
      if (!v) return BadInput("--report needs a directory");
      o.report = v;
    } else if (a == "--time-limit") {
      const char* v = value();
      char* end = nullptr;
      if (!v || (o.time_limit = std::strtod(v, &end), *end) || !(o.time_limit > 0)) return BadInput("--time-limit needs seconds > 0");
    } else if (a == "--param") {
      const char* v = value();
      const char* eq = v ? std::strchr(v, '=') : nullptr;
      if (!eq || eq == v) return BadInput("--param needs key=value");
      o.params.push_back({std::string(v, eq), std::string(eq + 1)});
    } else if (a == "--depth-resolution") {
      const char* v = value();
      if (!v || std::sscanf(v, "%dx%d", &o.depth_w, &o.depth_h) != 2 || o.depth_w < 8 || o.depth_h < 8)
        return BadInput("--depth-resolution needs WxH, e.g. 160x90");
    } else if (a == "--lua-budget-ms") {
      const char* v = value();
      char* end = nullptr;
      double ms = 0;
      if (!v || (ms = std::strtod(v, &end), *end) || !(ms > 0)) return BadInput("--lua-budget-ms needs milliseconds > 0");
      o.lua_budget = ms / 1000.0;
    } else if (a == "--lua-memory-mb") {
      const char* v = value();
      char* end = nullptr;
      if (!v || (o.lua_memory_mb = std::strtod(v, &end), *end) || !(o.lua_memory_mb >= 1)) return BadInput("--lua-memory-mb needs megabytes >= 1");
    } else if (a == "--quiet") {
      o.quiet = true;
    } else if (!a.empty() && a[0] == '-') {
      return BadInput("unknown option '" + a + "'\n" + kUsage);
    } else if (o.mission.empty()) {
      o.mission = a;
    } else {
      return BadInput("unexpected argument '" + a + "'");
    }
  }
  if (o.mission.empty()) return BadInput(std::string("no mission given\n") + kUsage);
  if (o.world.empty()) return BadInput("no --world given");
  struct stat st;
  if (stat(o.mission.c_str(), &st) != 0) return BadInput(o.mission + ": no such mission file");
  return RunSim(o);
}

// `uavm test FILES...`: each file is a mission with a `test` table saying where to fly
// it and what must come out:
//   M.test = { world = "examples/worlds/mbzirc_building.lua", seed = 1, mode = "lidar+apriori",
//              time_limit = 300, params = { d_des = 1.5 },
//              expect = { success = true, max_position_m = 0.1, max_yaw_rad = 0.05,
//                         min_mission_errors = 0 } }
// Paths are relative to the current directory, else to the test file's. Ends with a line
// "N passed, N failed"; exit 0 when none failed.
bool ReadTestSpec(const std::string& file, SimOptions* o, std::map<std::string, double>* expect,
                  std::optional<bool>* expect_success, std::string* error) {
  std::string dir = ".";
  if (const auto slash = file.find_last_of('/'); slash != std::string::npos) dir = file.substr(0, slash);
  lua::MissionHost probe(file, {UAVM_MISSIONS_DIR});
  lua_State* L = probe.sandbox().L();
  if (luaL_loadfilex(L, file.c_str(), "t") != LUA_OK) {
    *error = lua_tostring(L, -1);
    return false;
  }
  if (!probe.sandbox().Call(0, 1, error)) return false;
  if (!lua_istable(L, -1) || lua_getfield(L, -1, "test") != LUA_TTABLE) {
    *error = file + ": a test mission needs a `test` table (world, params, expect)";
    return false;
  }
  const int t = lua_gettop(L);
  auto str = [&](const char* key) -> std::optional<std::string> {
    std::optional<std::string> v;
    if (lua_getfield(L, t, key) == LUA_TSTRING) v = lua_tostring(L, -1);
    lua_pop(L, 1);
    return v;
  };
  auto num = [&](int table, const char* key) -> std::optional<double> {
    std::optional<double> v;
    if (lua_getfield(L, table, key) == LUA_TNUMBER) v = lua_tonumber(L, -1);
    lua_pop(L, 1);
    return v;
  };
  struct stat st;
  const std::optional<std::string> world = str("world");
  if (!world) {
    *error = file + ": test.world: missing (a world file)";
    return false;
  }
  o->world = (stat(world->c_str(), &st) == 0) ? *world : dir + "/" + *world;
  o->mission = file;
  if (auto m = str("mode")) {
    const auto mode = ParseEstimationMode(*m);
    if (!mode) {
      *error = file + ": test.mode: unknown mode '" + *m + "'";
      return false;
    }
    o->mode = *mode;
  }
  if (auto v = num(t, "seed")) o->seed = static_cast<unsigned long>(*v);
  if (auto v = num(t, "time_limit")) o->time_limit = *v;
  if (lua_getfield(L, t, "params") == LUA_TTABLE) {
    lua_pushnil(L);
    while (lua_next(L, -2)) {
      lua_pushvalue(L, -2);
      const std::string key = lua_tostring(L, -1);
      lua_pop(L, 1);
      std::string value = lua_isboolean(L, -1) ? (lua_toboolean(L, -1) ? "true" : "false")
                                               : (lua_tostring(L, -1) ? lua_tostring(L, -1) : "");
      o->params.push_back({key, value});
      lua_pop(L, 1);
    }
  }
  lua_pop(L, 1);
  if (lua_getfield(L, t, "expect") == LUA_TTABLE) {
    const int e = lua_gettop(L);
    if (lua_getfield(L, e, "success") == LUA_TBOOLEAN) *expect_success = lua_toboolean(L, -1);
    lua_pop(L, 1);
    for (const char* k : {"max_position_m", "max_yaw_rad", "min_mission_errors", "max_mission_errors"})
      if (auto v = num(e, k)) (*expect)[k] = *v;
  }
  lua_pop(L, 1);
  return true;
}

int TestCommand(int argc, char** argv) {
  int passed = 0, failed = 0;
  for (int i = 0; i < argc; ++i) {
    const std::string file = argv[i];
    SimOptions o;
    o.quiet = true;
    std::map<std::string, double> expect;
    std::optional<bool> expect_success = true;
    std::string error;
    std::vector<std::string> why;
    if (!ReadTestSpec(file, &o, &expect, &expect_success, &error)) {
      why.push_back(error);
    } else {
      SimResult r;
      const int rc = RunSim(o, &r);
      if (rc == 2) why.push_back("bad input");
      if (expect_success && r.success != *expect_success)
        why.push_back(std::string("success ") + (r.success ? "true" : "false") + " (" + r.message + ")");
      if (r.collisions > 0) why.push_back(std::to_string(r.collisions) + " collisions");
      if (r.used_closed_window) why.push_back("flew at a closed or covered window");
      if (expect.count("max_position_m") && (r.windows_used == 0 || r.max_position_error > expect["max_position_m"]))
        why.push_back("window position error " + std::to_string(r.max_position_error) + " m");
      if (expect.count("max_yaw_rad") && r.max_yaw_error > expect["max_yaw_rad"])
        why.push_back("window yaw error " + std::to_string(r.max_yaw_error) + " rad");
      if (expect.count("min_mission_errors") && r.mission_errors < expect["min_mission_errors"])
        why.push_back(std::to_string(r.mission_errors) + " mission errors, expected at least " +
                      std::to_string(static_cast<int>(expect["min_mission_errors"])));
      if (expect.count("max_mission_errors") && r.mission_errors > expect["max_mission_errors"])
        why.push_back(std::to_string(r.mission_errors) + " mission errors");
    }
    if (why.empty()) {
      ++passed;
      std::printf("PASS %s\n", file.c_str());
    } else {
      ++failed;
      std::printf("FAIL %s:", file.c_str());
      for (const auto& w : why) std::printf(" %s;", w.c_str());
      std::printf("\n");
    }
  }
  std::printf("%d passed, %d failed\n", passed, failed);
  return failed == 0 && passed > 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::printf("uavm — a Lua-scriptable mission engine for flying through windows\n\n%s", kUsage);
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  if (command == "sim") return SimCommand(argc - 2, argv + 2);
  if (command == "test") {
    if (argc < 3) return BadInput("usage: uavm test MISSION.lua ... (missions with a `test` table)");
    return TestCommand(argc - 2, argv + 2);
  }
  return BadInput("unknown command '" + command + "' (sim, test)");
}
