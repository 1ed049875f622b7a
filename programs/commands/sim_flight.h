// sim_flight.h — A mission flown in the simulator for `uavm sim`, `uavm repl` and `uavm test`.
//
// The options those commands share (world, seed, mode, parameters, limits, pacing), added
// to a CLI11 subcommand by AddFlightOptions, and the flight itself (RunSim): the ticks,
// the REPL's socket served between them, the progress line, the report and the summary.
#pragma once

#include <string>
#include <vector>

#include "programs/commands/common.h"
#include "programs/sim_mission.h"
#include "runtime/repl_server.h"

namespace uavm::programs::cli {

struct SimOptions {
  std::string command = "sim";         // which uavm command flies it (for messages)
  SimMissionOptions mission;
  std::string mode = "lidar+apriori";  // --mode, as given (validated)
  const CLI::Option* mode_option = nullptr;  // whether --mode was given (it wins over --config)
  bool mode_given = false;                   // ... or a test table's `mode`
  std::vector<std::string> params;     // --param key=value, as given (validated)
  std::string depth_resolution;        // --depth-resolution WxH
  double lua_budget_ms = 5.0;
  std::string report;                  // --report DIR
  std::string config;                  // --config FILE (docs/configuration.md)
  bool quiet = false;
  bool no_bumper = false;
  bool realtime = false;
  double speed = 0.0;                  // 0 = as fast as possible; 1 = real time
  bool attach_socket = false;          // serve the REPL on a socket while flying
  bool embedded = false;               // run by `uavm repl`/`uavm test`: no announcements, no summary printed
  runtime::ReplListenOptions listen;
};

// The options of a flight in the simulator on `app`: --world, --seed, --mode, --param,
// --time-limit, --depth-resolution, --lua-budget-ms, --lua-memory-mb, --no-bumper,
// --config, --autopilot, and --speed / --realtime. (sim adds its own: --report, --socket, --listen, --lcm, ...)
void AddFlightOptions(CLI::App* app, SimOptions* o);

// After parsing: the values as the mission options want them. False with the error
// (naming the option) when they do not fit together.
bool FinishFlightOptions(SimOptions* o, std::string* error);

struct SimResult {
  SimSummary summary;
  std::string error;  // why it could not fly (exit code 2): the loader's or the mission's message
};

// Flies it: exit code 0 (succeeded), 1 (failed) or 2 (could not start: result->error,
// also printed unless embedded). Prints the human lines and the summary line unless
// embedded (quiet: the summary line only).
int RunSim(const SimOptions& options, SimResult* result = nullptr);

// The human lines and the summary of a flight (uavm sim; uavm repl on leaving).
void PrintSummary(const SimOptions& o, const SimSummary& r);

}  // namespace uavm::programs::cli
