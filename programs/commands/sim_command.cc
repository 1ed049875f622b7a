// sim_command.cc — `uavm sim`: a mission in the built-in simulator (DESIGN's contract).
//
// The simulator, the engine and the mission tick at 50 Hz on simulated time; the run ends
// when the mission calls cmd:finish or at the time limit. The last line of stdout is the
// JSON summary; exit 0 = the mission succeeded without collision, 1 = it ran but failed,
// 2 = bad input. With --lcm the sensors and the engine's outputs go over LCM (and with
// --external the engine is another process): sim_on_lcm.h.
#include <sys/stat.h>

#include <cstdio>
#include <memory>

#include "programs/commands/common.h"
#include "programs/commands/sim_flight.h"
#include "programs/data_paths.h"
#include "programs/sim_on_lcm.h"

namespace uavm::programs::cli {

namespace {

struct SimCommandOptions {
  SimOptions flight;
  std::string mission;
  std::string socket, listen, token_file;
  std::string lcm_url;
  bool external = false;
};

int Run(CLI::App* app, SimCommandOptions& c) {
  SimOptions& o = c.flight;
  std::string error;
  if (!FinishFlightOptions(&o, &error)) return BadInput("sim", error);
  // Options that do nothing in a mode are refused, not ignored.
  if (!c.lcm_url.empty()) {
    for (const char* opt : {"--report", "--socket", "--listen", "--token-file", "--autopilot"})
      if (app->count(opt) > 0)
        return BadInput("sim", std::string(opt) + ": not with --lcm (the simulator on LCM writes no report and serves no "
                                                  "prompt; run the engine as `uavm run --lcm URL` for those)");
    if (c.external) {
      for (const char* opt : {"--param", "--lua-budget-ms", "--lua-memory-mb", "--no-bumper"})
        if (app->count(opt) > 0)
          return BadInput("sim", std::string(opt) + ": not with --external (the mission flies in the `uavm run` "
                                                    "process: give it there)");
      if (!c.mission.empty())
        return BadInput("sim", "MISSION: not with --external (the mission flies in the `uavm run` process)");
    }
    SimLcmOptions l;
    l.sim = o.mission;
    l.sim.library_dirs = MissionLibraryDirs();
    l.url = c.lcm_url;
    l.speed = o.speed > 0 ? o.speed : 1.0;  // with LCM, real time unless told otherwise
    l.external = c.external;
    l.quiet = o.quiet;
    l.interrupted = &g_interrupted;
    if (!l.external) {
      if (c.mission.empty()) return BadInput("sim", "MISSION: missing (or --external: the engine is another process)");
      l.sim.mission = FindDataFile(c.mission, DataKind::kMission, &error);
      if (l.sim.mission.empty()) return BadInput("sim", error);
    }
    Json json;
    const int rc = RunSimOnLcm(l, &json, &error);
    if (rc == kBadInput) return BadInput("sim", error);
    std::printf("%s\n", SummaryLine(json).c_str());
    return rc;
  }
  if (c.mission.empty()) return BadInput("sim", "MISSION: missing (uavm sim --help)");
  o.mission.mission = FindDataFile(c.mission, DataKind::kMission, &error);
  if (o.mission.mission.empty()) return BadInput("sim", error);
  if (!c.socket.empty()) {
    o.attach_socket = true;
    o.listen.unix_path = c.socket;
  }
  if (!c.listen.empty()) {
    o.attach_socket = true;
    o.listen.tcp_address = c.listen;
    if (!ReadToken(c.token_file, &o.listen.token, &error)) return BadInput("sim", error);
  }
  // Flying in real time is what one attaches to: a socket by default then.
  if (o.speed > 0 && !o.attach_socket) {
    o.attach_socket = true;
    o.listen.unix_path = DefaultSocketPath();
  }
  return RunSim(o);
}

}  // namespace

Command AddSimCommand(CLI::App& uavm) {
  auto c = std::make_shared<SimCommandOptions>();
  CLI::App* app = uavm.add_subcommand("sim", "fly a mission in the built-in simulator");
  LongDescription(app,
      "Flies MISSION in the built-in simulator: the simulator, the engine and the mission tick at\n"
      "50 Hz on simulated time, as fast as the machine allows (or paced with --realtime / --speed).\n"
      "The run ends when the mission calls cmd:finish or at the time limit; the last line of stdout\n"
      "is the JSON summary (docs/summary.md). Exit code 0: the mission succeeded without collision;\n"
      "1: it ran but failed; 2: bad input (a one-line error naming the file, line or option).\n"
      "A relative MISSION not found here is looked up in $UAVM_MISSION_PATH and the installed\n"
      "missions.");
  app->add_option("MISSION", c->mission, "the mission (a Lua file returning a table with tick)")->type_name("FILE");
  AddFlightOptions(app, &c->flight);
  app->add_option("--report", c->flight.report,
                  "write report.html, the SVGs, summary.json and mission.log into DIR (checked before flying)")
      ->type_name("DIR");
  auto* socket = app->add_option("--socket", c->socket,
                                 "serve the REPL on this Unix socket (mode 0600; in real time the default is "
                                 "$XDG_RUNTIME_DIR/uavm-PID.sock)")
                     ->type_name("PATH");
  auto* token = app->add_option("--token-file", c->token_file,
                                "the token TCP clients must present (its first line, >= 16 characters; mode 0600)")
                    ->type_name("FILE");
  auto* listen = app->add_option("--listen", c->listen, "serve the REPL on TCP instead (needs --token-file)")
                     ->type_name("HOST:PORT")
                     ->excludes(socket)
                     ->needs(token);
  token->needs(listen);
  app->add_flag("--quiet", c->flight.quiet, "print the summary line only");
  auto* lcm = app->add_option("--lcm", c->lcm_url,
                              "fly over LCM: sensors and the engine's outputs published (real time unless --speed)")
                  ->type_name("URL");
  app->add_flag("--external", c->external, "with --lcm: no engine here; it is a `uavm run --lcm` elsewhere")->needs(lcm);
  app->footer(
      "\nExamples:\n"
      "  uavm sim missions/enter_explore_exit.lua --world examples/worlds/mbzirc_building.lua --seed 3\n"
      "  uavm sim missions/enter_explore_exit.lua --world examples/worlds/mbzirc_building.lua --report build/report\n"
      "  uavm sim missions/enter_explore_exit.lua --world examples/worlds/mbzirc_building.lua --realtime --socket /tmp/u.sock\n"
      "  uavm sim missions/enter_explore_exit.lua --world examples/worlds/mbzirc_building.lua \\\n"
      "           --lcm 'udpm://239.255.76.67:7667?ttl=0'\n"
      "  uavm sim --world examples/worlds/mbzirc_building.lua --lcm 'udpm://239.255.76.67:7667?ttl=0' --external --speed 4");
  return {app, [app, c] { return Run(app, *c); }};
}

}  // namespace uavm::programs::cli
