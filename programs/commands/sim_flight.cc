// sim_flight.cc — Flying a mission in the simulator for the commands (see sim_flight.h).
#include "programs/commands/sim_flight.h"

#include <cstdio>
#include <fstream>
#include <memory>
#include <new>
#include <optional>

#include "drivers/report/report_writer.h"
#include "programs/engine_config_apply.h"
#include "drivers/sim/world_loader.h"
#include "programs/data_paths.h"
#include "programs/progress_line.h"
#include "runtime/repl_evaluator.h"
#include "runtime/tick_clock.h"

namespace uavm::programs::cli {

using runtime::ReplEvaluator;
using runtime::ReplServer;
using runtime::TickClock;

void AddFlightOptions(CLI::App* app, SimOptions* o) {
  SimMissionOptions& m = o->mission;
  app->add_option("--world", m.world, "the world file (docs/worlds.md; else looked up in the installed examples/worlds)")
      ->type_name("FILE")
      ->required();
  app->add_option("--seed", m.seed, "fixes every random draw of the simulator (default 1)")->type_name("N")->transform(Seed());
  o->mode_option = app->add_option("--mode", o->mode, "realsense+lidar | realsense+lidar+apriori | lidar+apriori (default)")
                       ->type_name("M")
                       ->check(Mode());
  app->add_option("--param", o->params, "a mission parameter (numbers, true/false or strings); repeat for more")
      ->type_name("KEY=VALUE")
      ->check(KeyValue())
      ->allow_extra_args(false);
  app->add_option("--time-limit", m.time_limit, "simulated seconds before the run is stopped (default 600)")
      ->type_name("S")
      ->check(PositiveUpTo(1e9, "seconds"));
  app->add_option("--depth-resolution", o->depth_resolution, "depth frames the detector gets (default 160x90)")
      ->type_name("WxH");
  app->add_option("--lua-budget-ms", o->lua_budget_ms, "CPU budget of one mission tick (default 5)")
      ->type_name("MS")
      ->check(PositiveUpTo(10000, "milliseconds"));
  app->add_option("--lua-memory-mb", m.lua_memory_mb, "memory cap of the mission's Lua state (default 64)")
      ->type_name("MB")
      ->check(FiniteIn(1, 65536, "megabytes"));
  app->add_option("--max-mission-errors", m.max_mission_errors,
                  "finish with failure when the mission's tick fails N ticks in a row (default 0: never)")
      ->type_name("N")
      ->check(CLI::Range(0, 1000000));
  app->add_flag("--no-bumper", o->no_bumper, "do not cut trajectories at LiDAR returns (tests of the missions' own margins)");
  app->add_option("--config", o->config,
                  "the engine configuration (docs/configuration.md; every key with its default: "
                  "examples/configs/default.lua); --mode and --no-bumper win over it")
      ->type_name("FILE");
  app->add_option("--autopilot", m.autopilot,
                  "mavlink: fly through the MAVLink bridge, the simulator behind a PX4-like autopilot on "
                  "loopback UDP (mavlink-ardupilot: an ArduPilot-Copter-like one; docs/hardware.md)")
      ->type_name("KIND")
      ->check(CLI::IsMember({"mavlink", "mavlink-ardupilot"}));
  auto* realtime = app->add_flag("--realtime", o->realtime, "pace the ticks to real time");
  app->add_option("--speed", o->speed, "pace to X times real time (default: as fast as possible)")
      ->type_name("X")
      ->check(PositiveUpTo(1e6, "a factor"))
      ->excludes(realtime);
}

bool FinishFlightOptions(SimOptions* o, std::string* error) {
  SimMissionOptions& m = o->mission;
  m.mode = ParseMode(o->mode);
  m.params = ParseParams(o->params);
  m.lua_budget = o->lua_budget_ms / 1000.0;
  m.bumper = !o->no_bumper;
  if (o->realtime) o->speed = 1.0;
  if (!o->depth_resolution.empty()) {
    char end = 0;
    if (std::sscanf(o->depth_resolution.c_str(), "%dx%d%c", &m.depth_w, &m.depth_h, &end) != 2 || m.depth_w < 8 ||
        m.depth_h < 8 || m.depth_w > 1280 || m.depth_h > 720) {
      *error = "--depth-resolution: expected WxH, 8x8 ... 1280x720, got '" + o->depth_resolution + "'";
      return false;
    }
  }
  const std::string world = FindDataFile(m.world, DataKind::kWorld, error);
  if (world.empty()) {
    *error = "--world " + *error;
    return false;
  }
  m.world = world;
  if (!o->config.empty()) {
    const std::string e = LoadSimConfig(o->config, o->mode_given || (o->mode_option && o->mode_option->count() > 0), o->no_bumper, &m);
    if (!e.empty()) {
      *error = "--config " + e;
      return false;
    }
  }
  return true;
}

void PrintSummary(const SimOptions& o, const SimSummary& r) {
  std::printf("uavm %s: %s in %s, mode %s, seed %lu\n", o.command.c_str(), r.mission.c_str(), r.world.c_str(), r.mode.c_str(), r.seed);
  std::printf("  %s after %.1f s (%.0fx real time); %d collisions, min clearance %.2f m; passages: %s\n",
              r.message.c_str(), r.sim_time_s, r.real_time_factor, r.collisions, r.min_clearance_m,
              r.PassageCounts().c_str());
  for (const sim::Passage& p : r.passages)
    std::printf("  passage %s through %s at %.1f s\n", sim::ToString(p.direction), p.name.c_str(), p.t);
  for (std::size_t i = 0; i < r.collision_events.size() && i < 5; ++i) {
    const sim::Collision& c = r.collision_events[i];
    std::printf("  collision at %.2f s at (%.2f, %.2f, %.2f)\n", c.time, c.position.x(), c.position.y(), c.position.z());
  }
  if (r.false_safe_estimates > 0)
    std::printf("  %d of %zu SAFE estimates not at an open window\n", r.false_safe_estimates, r.safe_estimates.size());
  if (r.mission_errors > 0) std::printf("  mission errors: %d, last: %s\n", r.mission_errors, r.last_error.c_str());
  if (!o.report.empty()) std::printf("  report: %s/report.html\n", o.report.c_str());
}

int RunSim(const SimOptions& options, SimResult* result) {
  SimOptions o = options;
  SimResult local;
  SimResult& out = result ? *result : local;
  auto fail = [&](const std::string& error) {
    out.error = error;
    if (!o.embedded) std::fprintf(stderr, "uavm %s: %s\n", o.command.c_str(), error.c_str());
    return kBadInput;
  };
  // A report that cannot be written is found now, not after the flight.
  if (!o.report.empty() && !PrepareReportDir(o.report, &out.error)) return fail(out.error);
  o.mission.library_dirs = MissionLibraryDirs();
  o.mission.record = !o.report.empty();
  std::unique_ptr<SimMission> sim;
  try {
    sim = std::make_unique<SimMission>(o.mission);
  } catch (const std::runtime_error& e) {  // sim::WorldError; the autopilot's sockets
    return fail(e.what());
  } catch (const std::bad_alloc&) {  // the world's bounds should make this unreachable
    return fail(o.mission.world + ": not enough memory to build the world");
  }
  std::string error;
  if (!sim->Start(&error)) return fail(error);
  std::unique_ptr<ReplServer> server;
  std::unique_ptr<ReplEvaluator> evaluator;
  if (o.attach_socket) {
    server = std::make_unique<ReplServer>();
    if (!server->Listen(o.listen, &error)) return fail(error);
    evaluator = std::make_unique<ReplEvaluator>(&sim->loop());
    if (!o.embedded) std::fprintf(stderr, "[uavm]: attach with: uavm attach %s\n", server->address().c_str());
  }
  std::optional<TickClock> clock;
  if (o.speed > 0) clock.emplace(SimMission::kTick, o.speed);
  ProgressLine progress(!o.quiet && !o.embedded);
  while (sim->Tick() && !g_interrupted) {
    if (server) server->Serve(evaluator.get(), 0.005);
    if (clock) clock->WaitNext();
    const std::string op = sim->loop().OperatorState();  // an operator request flying: that is the phase
    progress.Update(op.empty() ? sim->loop().host().StateName() : "operator: " + op, sim->simulator().time());
  }
  progress.Clear();
  if (g_interrupted && !o.embedded) std::fprintf(stderr, "[uavm]: interrupted\n");
  if (server) server->Stop();
  if (g_interrupted && !sim->done())
    sim->StoppedBy(o.command == "repl" ? "the prompt was left before the mission finished" : "interrupted");
  out.summary = sim->Summary();
  const SimSummary& r = out.summary;
  const Json json = r.ToJson();
  if (!o.embedded && !o.quiet) {
    PrintSummary(o, r);
    if (clock && clock->missed() > 0) std::printf("  %lld tick deadlines missed\n", static_cast<long long>(clock->missed()));
  }
  if (!o.report.empty()) {
    std::ofstream(o.report + "/summary.json") << json.dump(2, ' ', false, Json::error_handler_t::replace) << "\n";
    const lua::EngineConfig flown = EffectiveEngineConfig(o.mission.engine, sim->loop().config());
    if (!WriteEffectiveConfig(o.report, flown, &error)) return fail(error);  // config.lua
    std::ofstream log(o.report + "/mission.log");
    log << ConfigLogHeader(flown);
    for (const auto& l : sim->loop().host().log()) log << l << "\n";
    if (!log) return fail("cannot write into " + o.report);
    if (!report::WriteReport(sim->Record(), o.report, &error)) return fail(error);
  }
  if (!o.embedded) std::printf("%s\n", SummaryLine(json).c_str());
  return r.success ? kSucceeded : kFailed;
}

}  // namespace uavm::programs::cli
