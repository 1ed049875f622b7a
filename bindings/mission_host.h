// mission_host.h — Runs a Lua mission: its tick(ctx, cmd) every engine tick, isolated.
//
// The mission file returns a table with `tick(ctx, cmd)` and optionally `init(ctx,
// params)`. The host keeps one `ctx` table and updates it in place each tick (no garbage
// per tick): time, pose, velocity, window estimates and the best one, altitude, inside.
// `cmd` is a userdata whose methods fill a MissionCommand. A Lua error, a spent CPU
// budget or the memory cap ends the tick with a hover and the error (with traceback)
// kept; the engine keeps ticking. Every entry into the script (ctx's update, reads of the
// mission table, init, on_reload, state) is one protected call under the CPU budget, and
// ctx is written with raw access. Docs: docs/lua-api.md, docs/safety.md.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "bindings/lua_sandbox.h"
#include "engine/command/mission_command.h"
#include "engine/common/pose.h"
#include "engine/estimation/window_estimator.h"
#include "engine/perception/laser_scan.h"

namespace uavm::lua {

// [m] cmd:land's goal above what is below: the 0.45 m frame's half-height plus the
// altitude filter's error near the ground (held 6 cm low at 0.25 m in the simulator).
constexpr double kLandHeight = 0.35;

struct MissionInput {
  double t = 0.0;
  Pose pose;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  const std::vector<WindowEstimate>* windows = nullptr;
  int best_id = -1;
  // Openings a scan that sees black found closed (ctx.windows[i].closed for the estimates
  // among them); null for none.
  const std::vector<ClosedOpening>* closed = nullptr;
  double altitude = 0.0;
  double range_down = 0.0;  // [m] the lower rangefinder, unfiltered, NaN: none
  double range_up = std::numeric_limits<double>::quiet_NaN();  // [m] the upper one, vertical, NaN: none (sky)
  bool inside = false;
  bool landed = false;      // down at kLandHeight above what is below, not moving (ctx.landed)
  const char* lidar_mode = "stability";
  int dark_gaps = 0;  // gaps refused as possibly covered, waiting for a look in the indoor mode
  // What the mission knows beforehand: the a-priori windows (width, height, altitude of the
  // centre), set in ctx.apriori once; null for none.
  const std::vector<AprioriWindow>* apriori = nullptr;
  // The latest validated scan (UAV frame) and the pose it was taken at, for the
  // scan-based planners (wall approach and following); null before the first scan.
  const PreparedScan* scan = nullptr;
  Pose scan_pose;
  // Counts the scans the driver handed in: ctx.scan is copied only when it moved on
  // (13 Hz), not every tick (50 Hz). 0 = always copy (callers that do not count).
  std::uint64_t scan_seq = 0;
};

class MissionHost {
 public:
  // `library_dirs` are searched by require after the mission's own directory.
  MissionHost(const std::string& mission_path, const std::vector<std::string>& library_dirs = {},
              const SandboxLimits& limits = {});

  // Compiles and runs the mission file, then calls init(ctx, params) with the
  // key=value parameters. False with the error (file:line) when it cannot start.
  bool Load(const std::vector<std::pair<std::string, std::string>>& params, const MissionInput& first,
            std::string* error);

  // One tick. On any failure the command is a hover and last_error() says why. A step of
  // the garbage collector follows the tick, unless deferred: then CollectStep() does it.
  const MissionCommand& Tick(const MissionInput& in);
  // The collector's step after each tick left to CollectStep(): EngineRunner sends the
  // command first, then collects (the output does not wait for the collector; the order
  // of everything the script sees is the same).
  void DeferCollection(bool defer) { defer_collection_ = defer; }
  void CollectStep();
  // ctx brought up to date without a tick (the mission paused by an operator request).
  void Refresh(const MissionInput& in) { UpdateContext(in); }

  // Hot reload: when the mission file changed on disk since it was (re)loaded, compile
  // and initialise the new version and swap it in at this tick boundary. The old
  // mission table's data fields (not functions) carry over into the new one, or, when the
  // new version has on_reload(old, ctx), that decides. A version that does not compile or
  // initialise is refused, the old one keeps flying, and the error (file:line) is in
  // last_error(). Returns true when a new version was swapped in.
  bool CheckReload(const MissionInput& in);
  // Reload now, whether or not the file changed (the REPL's reload()).
  bool Reload(const MissionInput& in);
  int reloads() const { return reloads_; }

  const std::string& last_error() const { return last_error_; }
  int errors() const { return errors_; }
  // After 250 failed ticks in a row the mission is no longer called: every tick is a hover
  // (and last_error() says so) until a hot reload brings in a version that starts.
  bool abandoned() const { return abandoned_; }
  // cmd:log lines dropped once the log was full (10 000 lines; the last line counts them).
  std::size_t log_dropped() const { return log_dropped_; }
  // The last few errors (with tracebacks), oldest first, for the REPL.
  const std::vector<std::string>& recent_errors() const { return recent_errors_; }
  // Pushes the mission table / the ctx table onto the state's stack.
  void PushMission() const;
  void PushContext() const;
  const std::string& path() const { return path_; }
  // What the mission's M.state() says (a string), or "" when it has none or it fails.
  std::string StateName();
  const std::vector<std::string>& log() const { return log_; }
  Sandbox& sandbox() { return *sandbox_; }

 private:
  void UpdateContext(const MissionInput& in);
  static int CmdLine(lua_State* L);
  static int CmdHover(lua_State* L);
  static int CmdLand(lua_State* L);
  static int CmdLidarMode(lua_State* L);
  static int CmdSetInside(lua_State* L);
  static int CmdUseWindow(lua_State* L);
  static int CmdFinish(lua_State* L);
  static int CmdLog(lua_State* L);
  static MissionHost* Self(lua_State* L);

  bool LoadVersion(const MissionInput& in, std::string* error);  // pushes nothing; sets mission_ref_
  std::string path_;
  std::vector<std::pair<std::string, std::string>> params_;
  long mtime_ns_ = 0;
  long size_ = -1;
  int reloads_ = 0;
  std::unique_ptr<Sandbox> sandbox_;
  int mission_ref_ = -2, ctx_ref_ = -2, cmd_ref_ = -2, scan_ref_ = -2;
  std::uint64_t scan_seq_copied_ = 0;
  bool apriori_set_ = false;
  double range_down_ = 0.0;  // of the tick under way (cmd:land lands on it)
  MissionCommand command_;
  void KeepError(const std::string& error);
  std::string last_error_;
  std::vector<std::string> recent_errors_;
  int errors_ = 0;
  int failed_ticks_ = 0;     // in a row
  bool defer_collection_ = false;
  bool abandoned_ = false;
  bool state_failed_ = false;  // M.state() failed: not asked again until a reload
  std::vector<std::string> log_;
  std::size_t log_dropped_ = 0;
  double now_ = 0.0;
  Pose scan_pose_;
};

// Registers the `uavm` library (geometry helpers shared with stock lua5.4's
// require "uavm") into the state as the global `uavm`.
void OpenUavmLibrary(lua_State* L);

// Makes `scan` (taken at `pose`) the scan that WallFollower objects plan on; null for none.
void SetPlanningScan(lua_State* L, const PreparedScan* scan, const Pose* pose);

}  // namespace uavm::lua
