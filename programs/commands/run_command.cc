// run_command.cc — `uavm run` (the engine live on LCM, or on a MAVLink autopilot) and
// `uavm replay` (over an LCM log).
//
// Both fly the mission on the LCM driver (programs/lcm_programs.h) and share their
// options: the mission, the a-priori windows and the geofence (from --world or
// --apriori), the mode, the parameters, a report. No simulator behind them, so their
// summary says null where only the truth could tell (docs/summary.md).
#include <cmath>
#include <csignal>
#include <cstdio>
#include <memory>

#include "drivers/sim/world_loader.h"
#include "programs/commands/common.h"
#include "programs/data_paths.h"
#include "programs/lcm_programs.h"
#include "programs/mavlink_run.h"

namespace uavm::programs::cli {

namespace {

struct RunCommandOptions {
  RunOptions run;
  std::string mission, world, mode = "lidar+apriori", config;
  const CLI::Option* mode_option = nullptr;  // whether --mode was given (it wins over --config)
  std::vector<std::string> params, apriori;
  bool no_bumper = false;
  std::string autopilot;        // run: "mavlink" flies a PX4 / ArduPilot autopilot instead of LCM
  MavlinkRunOptions mavlink;    // its link, the RPLIDAR
};

// The options `uavm run` and `uavm replay` share.
void AddEngineOptions(CLI::App* app, RunCommandOptions* c) {
  app->add_option("--world", c->world, "take the a-priori windows and the geofence from a world file")
      ->type_name("FILE");
  app->add_option("--apriori", c->apriori,
                  "an a-priori window: width, height and centre altitude [m], e.g. 2:2:2.2 (repeat for more; "
                  "instead of the world's)")
      ->type_name("W:H:ALT")
      ->allow_extra_args(false)
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            double w = 0, h = 0, z = 0;
            char end = 0;
            if (std::sscanf(s.c_str(), "%lf:%lf:%lf%c", &w, &h, &z, &end) != 3 || !(w > 0 && w < 100) ||
                !(h > 0 && h < 100) || !std::isfinite(z))
              return "expected WIDTH:HEIGHT:ALTITUDE in metres (width and height > 0), e.g. 2:2:2.2, got '" + s + "'";
            return "";
          },
          ""));
  c->mode_option = app->add_option("--mode", c->mode, "realsense+lidar | realsense+lidar+apriori | lidar+apriori (default)")
                       ->type_name("M")
                       ->check(Mode());
  app->add_option("--config", c->config,
                  "the engine configuration (docs/configuration.md): every engine parameter, the a-priori windows "
                  "and the geofence (then no --world is needed); --mode, --apriori, --no-bumper and --world win over it")
      ->type_name("FILE");
  app->add_option("--param", c->params, "a mission parameter (numbers, true/false or strings); repeat for more")
      ->type_name("KEY=VALUE")
      ->check(KeyValue())
      ->allow_extra_args(false);
  app->add_flag("--no-bumper", c->no_bumper, "do not cut trajectories at LiDAR returns");
  app->add_option("--report", c->run.report,
                  "write a report of it into DIR (made if need be, checked first; docs/reports.md), with the "
                  "world's walls and windows on the map when --world is given")
      ->type_name("DIR");
  app->add_flag("--quiet", c->run.quiet, "no announcements on stderr");
}

// After parsing: the engine's configuration. Empty, or the error.
std::string Finish(RunCommandOptions& c) {
  runtime::EngineLoopConfig& l = c.run.loop;
  l.mode = ParseMode(c.mode);
  l.params = ParseParams(c.params);
  l.bumper_enabled = !c.no_bumper;
  std::string error;
  if (!c.config.empty()) {
    error = LoadRunConfig(c.config, c.mode_option && c.mode_option->count() > 0, false, c.no_bumper, &c.run);
    if (!error.empty()) return "--config " + error;
  }
  if (!c.apriori.empty()) l.apriori.clear();
  for (const std::string& a : c.apriori) {
    AprioriWindow w;
    std::sscanf(a.c_str(), "%lf:%lf:%lf", &w.width, &w.height, &w.altitude);
    l.apriori.push_back(w);
  }
  if (!c.world.empty()) {
    const std::string world = FindDataFile(c.world, DataKind::kWorld, &error);
    if (world.empty()) return "--world " + error;
    try {
      const sim::World w = sim::LoadWorldFile(world);
      if (l.apriori.empty()) l.apriori = w.apriori;
      l.limits.fence_min = w.bounds_min;
      l.limits.fence_max = w.bounds_max;
    } catch (const sim::WorldError& e) {
      return e.what();
    }
    c.run.world = world;
  }
  if (c.mission.empty()) c.mission = "interactive.lua";  // replay; run requires --mission
  l.mission = FindDataFile(c.mission, DataKind::kMission, &error);
  if (l.mission.empty()) return "--mission " + error;
  l.library_dirs = MissionLibraryDirs();
  if (!c.run.report.empty() && !PrepareReportDir(c.run.report, &error)) return error;
  return "";
}

volatile bool g_stop_run = false;

}  // namespace

Command AddRunCommand(CLI::App& uavm) {
  auto c = std::make_shared<RunCommandOptions>();
  CLI::App* app = uavm.add_subcommand("run", "the engine on LCM: the drone's sensors in, references out");
  LongDescription(app,
      "The engine on LCM: sensors in (UAVM_LASER_SCAN, UAVM_DEPTH_IMAGE, UAVM_DEPTH_DETECTIONS,\n"
      "UAVM_RANGEFINDERS, UAVM_ODOMETRY), estimates, references and status out, 50 Hz ticks on the\n"
      "data's clock (docs/lcm.md). Ends when the mission finishes, after --time-limit wall seconds,\n"
      "or on Ctrl-C, with the JSON summary on the last line of stdout; exit code 0 only when the\n"
      "mission finished with success. The REPL's socket is --socket PATH (default\n"
      "$XDG_RUNTIME_DIR or /tmp /uavm-PID.sock): uavm attach PATH.\n"
      "With --autopilot mavlink --mavlink LINK instead: on a PX4 / ArduPilot autopilot over MAVLink,\n"
      "odometry and rangefinders from it, set-points to it, the RPLIDAR in this process (--rplidar);\n"
      "the mission is paused until the autopilot flies our set-points, which only the operator's\n"
      "`offboard` on stdin asks for (also hold, land, return, arm, disarm, status: docs/hardware.md).");
  auto* lcm = app->add_option("--lcm", c->run.url, "the LCM instance to listen and publish on")->type_name("URL");
  auto* autopilot = app->add_option("--autopilot", c->autopilot,
                                    "mavlink: fly a PX4 / ArduPilot autopilot over MAVLink instead of LCM "
                                    "(docs/hardware.md)")
                        ->type_name("KIND")
                        ->check(CLI::IsMember({"mavlink"}))
                        ->excludes(lcm);
  auto* link = app->add_option("--mavlink", c->mavlink.link,
                               "with --autopilot mavlink: udp:HOST:PORT (listen there, e.g. udp:127.0.0.1:14540), "
                               "udp://BIND:PORT@REMOTE:PORT or serial:/dev/ttyACM0:921600")
                   ->type_name("LINK")
                   ->needs(autopilot);
  autopilot->needs(link);
  app->add_option("--rplidar", c->mavlink.rplidar, "with --autopilot mavlink: the RPLIDAR's serial port, in this process")
      ->type_name("DEVICE")
      ->needs(autopilot);
  app->add_option("--rplidar-baud", c->mavlink.rplidar_baud, "the RPLIDAR's baud rate (default 256000: A3)")
      ->type_name("BAUD")
      ->check(CLI::Range(9600, 4000000));
  app->add_option("--mission", c->mission, "the mission to fly")->type_name("FILE")->required();
  AddEngineOptions(app, c.get());
  app->add_option("--time-limit", c->run.time_limit_s, "wall seconds before stopping (default: until the mission ends)")
      ->type_name("S")
      ->check(PositiveUpTo(1e9, "seconds"));
  app->add_option("--socket", c->run.socket, "the REPL's attach socket (Unix, mode 0600)")->type_name("PATH");
  app->footer(
      "\nExample:\n"
      "  uavm run --lcm 'udpm://239.255.76.67:7667?ttl=0' --mission missions/enter_explore_exit.lua \\\n"
      "           --world examples/worlds/mbzirc_building.lua\n"
      "  uavm run --autopilot mavlink --mavlink udp:127.0.0.1:14540 --rplidar /dev/ttyUSB0 \\\n"
      "           --mission missions/enter_explore_exit.lua --world examples/worlds/mbzirc_building.lua");
  return {app, [c] {
            const std::string error = Finish(*c);
            if (!error.empty()) return BadInput("run", error);
            if (c->autopilot.empty() && c->run.url.empty()) return BadInput("run", "--lcm URL is required (or --autopilot mavlink --mavlink LINK)");
            if (!c->autopilot.empty() && !c->run.report.empty())
              return BadInput("run", "--report: not with --autopilot (no report of a MAVLink flight yet)");
            RunOptions& o = c->run;
            if (o.socket.empty()) o.socket = DefaultSocketPath();  // a live engine can always be attached to
            std::signal(SIGINT, [](int) { g_stop_run = true; });
            std::signal(SIGTERM, [](int) { g_stop_run = true; });
            Json json;
            std::string err;
            const int rc = c->autopilot.empty() ? RunEngineOnLcm(o, &g_stop_run, &json, &err)
                                                : RunEngineOnMavlink(o, c->mavlink, &g_stop_run, &json, &err);
            if (rc == kBadInput) return BadInput("run", err);
            std::printf("%s\n", SummaryLine(json).c_str());
            return rc;
          }};
}

Command AddReplayCommand(CLI::App& uavm) {
  auto c = std::make_shared<RunCommandOptions>();
  CLI::App* app = uavm.add_subcommand("replay", "the pipeline and the mission over an LCM log");
  LongDescription(app,
      "Runs the perception and estimation pipeline, and the mission open loop (default\n"
      "interactive.lua, which holds), over an LCM event log as fast as it reads, deterministically.\n"
      "The JSON summary (last line of stdout) has the final estimates and, when the log holds\n"
      "UAVM_WINDOW_ESTIMATES, how far the replayed ones are from the recorded. Exit code 0 only\n"
      "when the mission finished with success on the replayed data (1: it did not, or the log\n"
      "ended first). --lcm publishes the outputs as it goes.");
  app->add_option("LOG", c->run.log, "the LCM event log (lcm-logger's)")->type_name("FILE")->required();
  app->add_option("--mission", c->mission, "the mission (default interactive.lua)")->type_name("FILE");
  AddEngineOptions(app, c.get());
  app->add_option("--lcm", c->run.url, "publish the outputs on this LCM instance as the replay goes")->type_name("URL");
  app->footer(
      "\nExample:\n"
      "  uavm replay mission.lcmlog --mission missions/enter_explore_exit.lua --world examples/worlds/mbzirc_building.lua");
  return {app, [c] {
            const std::string error = Finish(*c);
            if (!error.empty()) return BadInput("replay", error);
            Json json;
            std::string err;
            const int rc = ReplayLog(c->run, &json, &err);
            if (rc == kBadInput) return BadInput("replay", err);
            std::printf("%s\n", SummaryLine(json).c_str());
            return rc;
          }};
}

}  // namespace uavm::programs::cli
