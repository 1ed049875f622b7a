// runner.h — Flies a campaign's runs on this machine, N processes at a time, resumably.
//
// Each run is a process of the uavm program itself (`uavm sim MISSION --world W --seed S
// --mode M --param k=v ... --quiet --report DIR/reports/ID`): a crash, a stuck mission or
// a leak stays in its process, and every run starts from the same state whatever ran
// before it, so a result depends only on the run (the key) — not on -j, the order, the
// shard or the host. Generated worlds are written once to DIR/worlds/CLASS-SEED.lua
// (GenerateWorld is deterministic) before the runs that fly them.
//
// The results go to DIR/results.jsonl as each run ends; keys already there are skipped, so
// a campaign stopped (Ctrl-C: the runs under way are let finish and not recorded) or
// killed goes on where it was by running the same command again. Reports are kept for
// the failures only: every run writes one, and a success's is deleted.
//
// While it runs a progress line on stderr says how many are done, failed and running and
// estimates the time left from the mean wall time of the runs done so far.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "programs/campaign/manifest.h"

namespace uavm::programs::campaign {

struct RunnerOptions {
  std::string uavm;          // the uavm program to run (this one: /proc/self/exe)
  std::string out_dir;       // DIR
  int jobs = 1;              // processes at a time
  bool quiet = false;        // no progress line
  // [s] of wall time after which a run is killed and recorded as not flown (tried again
  // on resume); 0 = none. A guard against a run that hangs, not a limit on missions:
  // those end at the manifest's simulated time_limit.
  double run_timeout_s = 0.0;
  const std::atomic<bool>* interrupted = nullptr;  // stop starting runs when set
};

struct RunnerOutcome {
  int total = 0;       // runs of the selection
  int skipped = 0;     // already in results.jsonl
  int flown = 0;       // run now and recorded
  int failed = 0;      // of those, not successful
  int not_flown = 0;   // of those, could not fly (bad input, crash): exit code 2 or a signal
  bool interrupted = false;
  std::string error;   // why the campaign itself could not go on (no results file, ...)
};

// The command line of one run (argv[0] is opts.uavm); `world_file` the resolved world.
std::vector<std::string> RunCommandLine(const Manifest& m, const Run& run, const std::string& world_file,
                                        const std::string& uavm, const std::string& report_dir);

RunnerOutcome RunCampaign(const Manifest& m, const std::vector<Run>& runs, const RunnerOptions& opts);

// The wall time as "1:02:03" / "2:03" / "45 s".
std::string FormatDuration(double seconds);

}  // namespace uavm::programs::campaign
