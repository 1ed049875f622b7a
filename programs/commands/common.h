// common.h — What every `uavm` command shares: exit codes, usage errors, option checks.
//
// Each command is one file (sim_command.cc, repl_command.cc, run_command.cc,
// attach_command.cc, test_command.cc) that adds a CLI11 subcommand with its options and
// returns what to run once the arguments parsed. The checks here make every command
// refuse bad values the same way: a one-line message on stderr that names the option,
// exit code 2 (kBadInput).
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "engine/estimation/window_estimator.h"

namespace uavm::programs::cli {

// Exit codes of every command (DESIGN: `uavm sim`).
constexpr int kSucceeded = 0;  // the mission succeeded (attach/test: nothing failed)
constexpr int kFailed = 1;     // it ran and failed
constexpr int kBadInput = 2;   // bad arguments or input files: nothing was flown

// A subcommand: its CLI11 app and what runs it (the exit code) after parsing.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command AddSimCommand(CLI::App& uavm);
Command AddReplCommand(CLI::App& uavm);
Command AddRunCommand(CLI::App& uavm);
Command AddReplayCommand(CLI::App& uavm);
Command AddAttachCommand(CLI::App& uavm);
Command AddTestCommand(CLI::App& uavm);
Command AddWorldgenCommand(CLI::App& uavm);
Command AddCampaignCommand(CLI::App& uavm);

// The help of every command: a command's own --help opens with its long description (set
// by LongDescription), the list of commands shows the one-line one.
class HelpFormatter : public CLI::Formatter {
 public:
  void SetLong(const CLI::App* app, std::string text) { long_[app] = std::move(text); }
  std::string make_description(const CLI::App* app) const override;

 private:
  std::map<const CLI::App*, std::string> long_;
};
void LongDescription(CLI::App* app, std::string text);

// Set by SIGINT / SIGTERM: flights stop and print their summary.
extern std::atomic<bool> g_interrupted;

// "uavm <command>: <message>" on stderr; returns kBadInput.
int BadInput(const std::string& command, const std::string& message);

// Option values checked before they are converted (CLI11 validators): each refuses with
// a message that says what was expected and what was given.
//   a finite number in [lo, hi] (NaN, inf, 1e999 refused), `what` its unit in words;
CLI::Validator FiniteIn(double lo, double hi, const std::string& what);
//   a number > 0 and <= hi;
CLI::Validator PositiveUpTo(double hi, const std::string& what);
//   a seed: decimal digits only, 0 ... 4294967295 (no sign, no octal or hex);
CLI::Validator Seed();
//   an estimation mode (realsense+lidar, realsense+lidar+apriori, lidar+apriori);
CLI::Validator Mode();
//   a mission parameter key=value;
CLI::Validator KeyValue();

// --mode (validated) as the enum.
EstimationMode ParseMode(const std::string& mode);
// --param key=value ... as pairs.
std::vector<std::pair<std::string, std::string>> ParseParams(const std::vector<std::string>& params);

// The token of a TCP attach socket: the file's first line, which must not be readable by
// others (it is a password), at least 16 characters.
bool ReadToken(const std::string& file, std::string* token, std::string* error);

// The default attach socket: $XDG_RUNTIME_DIR (else /tmp)/uavm-PID.sock.
std::string DefaultSocketPath();

// --report DIR before flying: made (with its parents) and writable, else the error.
bool PrepareReportDir(const std::string& dir, std::string* error);

}  // namespace uavm::programs::cli
