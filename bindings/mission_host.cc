// mission_host.cc — Loading a mission, the ctx table, the cmd object, failure isolation.
#include "bindings/mission_host.h"

#include <lua5.4/lua.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <sys/stat.h>

#include "bindings/lua_engine_objects.h"
#include "engine/common/angles.h"

namespace uavm::lua {

namespace {

constexpr const char* kCommandMeta = "uavm.Command";
constexpr std::size_t kMaxLogLines = 10000;   // cmd:log lines kept; later ones are counted, not kept
constexpr std::size_t kMaxLogLineBytes = 1000;  // a longer line is cut
constexpr int kAbandonAfterTicks = 250;       // consecutive failed ticks (5 s at 50 Hz)

// The host writes ctx with raw access: a metatable the script gives ctx or its sub-tables
// never runs on the host's writes. t[key] = the value on top (popped).
void RawSetField(lua_State* L, int table, const char* key) {
  table = lua_absindex(L, table);
  lua_pushstring(L, key);
  lua_insert(L, -2);
  lua_rawset(L, table);
}

void SetNumber(lua_State* L, int table, const char* key, double v) {
  lua_pushnumber(L, v);
  RawSetField(L, table, key);
}

// t[key] as a table (created once), left on the stack.
void SubTable(lua_State* L, int table, const char* key) {
  table = lua_absindex(L, table);
  lua_pushstring(L, key);
  if (lua_rawget(L, table) != LUA_TTABLE) {
    lua_pop(L, 1);
    lua_newtable(L);
    lua_pushvalue(L, -1);
    RawSetField(L, table, key);
  }
}

double OptNumberField(lua_State* L, int idx, const char* key, double def, bool* present = nullptr) {
  lua_getfield(L, idx, key);
  double v = def;
  if (present) *present = false;
  if (!lua_isnil(L, -1)) {
    if (lua_type(L, -1) != LUA_TNUMBER) {
      luaL_error(L, "option '%s' must be a number, got %s", key, luaL_typename(L, -1));
    }
    v = lua_tonumber(L, -1);
    if (present) *present = true;
  }
  lua_pop(L, 1);
  return v;
}

}  // namespace

MissionHost::MissionHost(const std::string& mission_path, const std::vector<std::string>& library_dirs,
                         const SandboxLimits& limits)
    : path_(mission_path) {
  std::string dir = ".";
  const std::size_t slash = mission_path.find_last_of('/');
  if (slash != std::string::npos) dir = mission_path.substr(0, slash);
  std::vector<std::string> roots = {dir};
  roots.insert(roots.end(), library_dirs.begin(), library_dirs.end());
  sandbox_ = std::make_unique<Sandbox>(roots, limits);
  lua_State* L = sandbox_->L();
  OpenUavmLibrary(L);
  // The cmd object.
  luaL_newmetatable(L, kCommandMeta);
  static const luaL_Reg methods[] = {{"line", CmdLine},          {"hover", CmdHover},   {"land", CmdLand},
                                     {"lidar_mode", CmdLidarMode},
                                     {"set_inside", CmdSetInside}, {"use_window", CmdUseWindow},
                                     {"finish", CmdFinish},      {"log", CmdLog},       {nullptr, nullptr}};
  luaL_newlib(L, methods);
  lua_setfield(L, -2, "__index");
  lua_pushstring(L, "uavm command");
  lua_setfield(L, -2, "__name");
  lua_pushstring(L, "uavm command");  // getmetatable(cmd) gives this, not the table
  lua_setfield(L, -2, "__metatable");
  lua_pop(L, 1);
  auto** ud = static_cast<MissionHost**>(lua_newuserdatauv(L, sizeof(MissionHost*), 0));
  *ud = this;
  luaL_setmetatable(L, kCommandMeta);
  cmd_ref_ = luaL_ref(L, LUA_REGISTRYINDEX);
  lua_newtable(L);
  ctx_ref_ = luaL_ref(L, LUA_REGISTRYINDEX);
}

MissionHost* MissionHost::Self(lua_State* L) {
  return *static_cast<MissionHost**>(luaL_checkudata(L, 1, kCommandMeta));
}

namespace {
bool FileStamp(const std::string& path, long* mtime_ns, long* size) {
  struct stat st;
  if (stat(path.c_str(), &st) != 0) return false;
  *mtime_ns = static_cast<long>(st.st_mtim.tv_sec) * 1000000000L + st.st_mtim.tv_nsec;
  *size = static_cast<long>(st.st_size);
  return true;
}
}  // namespace

bool MissionHost::Load(const std::vector<std::pair<std::string, std::string>>& params, const MissionInput& first,
                       std::string* error) {
  params_ = params;
  FileStamp(path_, &mtime_ns_, &size_);
  return LoadVersion(first, error);
}

// Compiles and runs the file, calls init, and on success makes it the mission (carrying
// the old version's data over when there was one). Everything after the file's own chunk
// touches tables the script controls: it runs as one protected, budgeted call.
bool MissionHost::LoadVersion(const MissionInput& first, std::string* error) {
  lua_State* L = sandbox_->L();
  const int top = lua_gettop(L);
  if (luaL_loadfilex(L, path_.c_str(), "t") != LUA_OK) {
    *error = lua_tostring(L, -1);
    lua_settop(L, top);
    return false;
  }
  if (!sandbox_->Call(0, 1, error)) return false;
  if (!lua_istable(L, -1)) {
    *error = path_ + ": a mission must return a table with a tick(ctx, cmd) function, it returned " +
             luaL_typename(L, -1);
    lua_settop(L, top);
    return false;
  }
  bool has_tick = false;
  lua_pushvalue(L, -1);
  if (!sandbox_->Run(1, [&](lua_State* L) {
        lua_getfield(L, 1, "tick");
        has_tick = lua_isfunction(L, -1);
      }, error)) {
    lua_settop(L, top);
    return false;
  }
  if (!has_tick) {
    *error = path_ + ": the mission table has no tick(ctx, cmd) function";
    lua_settop(L, top);
    return false;
  }
  // The fresh table (1) and the old one (2) or nil; the fresh one stays below them.
  lua_pushvalue(L, -1);
  if (mission_ref_ >= 0) lua_rawgeti(L, LUA_REGISTRYINDEX, mission_ref_);
  else lua_pushnil(L);
  const bool ok = sandbox_->Run(2, [&](lua_State* L) {
    UpdateContext(first);
    if (lua_getfield(L, 1, "init") == LUA_TFUNCTION) {
      lua_rawgeti(L, LUA_REGISTRYINDEX, ctx_ref_);
      lua_newtable(L);  // params: numbers where they parse as numbers, else strings
      for (const auto& [k, v] : params_) {
        char* end = nullptr;
        const double num = std::strtod(v.c_str(), &end);
        if (!v.empty() && end && *end == '\0') lua_pushnumber(L, num);
        else if (v == "true" || v == "false") lua_pushboolean(L, v == "true");
        else lua_pushstring(L, v.c_str());
        lua_setfield(L, -2, k.c_str());
      }
      lua_call(L, 2, 0);
    } else {
      lua_pop(L, 1);
    }
    if (lua_istable(L, 2)) {  // carry the old version's state over
      if (lua_getfield(L, 1, "on_reload") == LUA_TFUNCTION) {
        lua_pushvalue(L, 2);
        lua_rawgeti(L, LUA_REGISTRYINDEX, ctx_ref_);
        lua_call(L, 2, 0);
      } else {
        lua_pop(L, 1);
        lua_pushnil(L);
        while (lua_next(L, 2)) {  // raw, as is the copy
          if (!lua_isfunction(L, -1)) {
            lua_pushvalue(L, -2);
            lua_insert(L, -2);
            lua_rawset(L, 1);
          } else {
            lua_pop(L, 1);
          }
        }
      }
    }
  }, error);
  if (!ok) {
    lua_settop(L, top);
    return false;
  }
  if (mission_ref_ >= 0) luaL_unref(L, LUA_REGISTRYINDEX, mission_ref_);
  mission_ref_ = luaL_ref(L, LUA_REGISTRYINDEX);  // the fresh table, still on top
  lua_settop(L, top);
  failed_ticks_ = 0;
  abandoned_ = false;
  state_failed_ = false;
  return true;
}

void MissionHost::KeepError(const std::string& error) {
  last_error_ = error;
  // Only when it differs from the last one: an error repeating every tick is kept once.
  if (!recent_errors_.empty() && recent_errors_.back() == error) return;
  if (recent_errors_.size() >= 10) recent_errors_.erase(recent_errors_.begin());
  recent_errors_.push_back(error);
}

std::string MissionHost::StateName() {
  if (abandoned_ || state_failed_ || mission_ref_ < 0) return "";
  std::string name, error;
  PushMission();
  // A state() that fails once is not asked again (until a reload): it would cost a
  // budget at every status line.
  if (!sandbox_->Run(1, [&](lua_State* L) {
        if (lua_getfield(L, 1, "state") != LUA_TFUNCTION) return;
        lua_call(L, 0, 1);
        if (lua_type(L, -1) == LUA_TSTRING) name = lua_tostring(L, -1);
      }, &error))
    state_failed_ = true;
  return name;
}

void MissionHost::PushMission() const { lua_rawgeti(sandbox_->L(), LUA_REGISTRYINDEX, mission_ref_); }
void MissionHost::PushContext() const { lua_rawgeti(sandbox_->L(), LUA_REGISTRYINDEX, ctx_ref_); }

bool MissionHost::CheckReload(const MissionInput& in) {
  long mtime = 0, size = 0;
  if (!FileStamp(path_, &mtime, &size) || (mtime == mtime_ns_ && size == size_)) return false;
  mtime_ns_ = mtime;
  size_ = size;
  return Reload(in);
}

bool MissionHost::Reload(const MissionInput& in) {
  std::string error;
  if (!LoadVersion(in, &error)) {
    KeepError("reload refused, the running version keeps flying: " + error);
    std::fprintf(stderr, "[MissionHost]: %s\n", last_error_.c_str());
    return false;
  }
  ++reloads_;
  std::fprintf(stderr, "[MissionHost]: t=%.2f s: %s reloaded\n", in.t, path_.c_str());
  return true;
}

void MissionHost::UpdateContext(const MissionInput& in) {
  lua_State* L = sandbox_->L();
  now_ = in.t;
  lua_rawgeti(L, LUA_REGISTRYINDEX, ctx_ref_);
  const int ctx = lua_gettop(L);
  SetNumber(L, ctx, "t", in.t);
  SetNumber(L, ctx, "altitude", in.altitude);
  SetNumber(L, ctx, "range_down", in.range_down);
  SetNumber(L, ctx, "range_up", in.range_up);
  range_down_ = in.range_down;
  lua_pushboolean(L, in.inside);
  RawSetField(L, ctx, "inside");
  lua_pushboolean(L, in.landed);
  RawSetField(L, ctx, "landed");
  lua_pushstring(L, in.lidar_mode);
  RawSetField(L, ctx, "lidar_mode");
  lua_pushinteger(L, in.dark_gaps);
  RawSetField(L, ctx, "dark_gaps");
  if (!apriori_set_) {  // fixed for the flight: written once
    apriori_set_ = true;
    const int n = in.apriori ? static_cast<int>(in.apriori->size()) : 0;
    lua_createtable(L, n, 0);
    for (int i = 0; i < n; ++i) {
      const AprioriWindow& a = (*in.apriori)[i];
      lua_createtable(L, 0, 3);
      SetNumber(L, lua_gettop(L), "width", a.width);
      SetNumber(L, lua_gettop(L), "height", a.height);
      SetNumber(L, lua_gettop(L), "altitude", a.altitude);
      lua_rawseti(L, -2, i + 1);
    }
    RawSetField(L, ctx, "apriori");
  }
  SubTable(L, ctx, "pose");
  const int pose = lua_gettop(L);
  SetNumber(L, pose, "x", in.pose.position.x());
  SetNumber(L, pose, "y", in.pose.position.y());
  SetNumber(L, pose, "z", in.pose.position.z());
  SetNumber(L, pose, "yaw", in.pose.yaw);
  SetNumber(L, pose, "roll", in.pose.roll);
  SetNumber(L, pose, "pitch", in.pose.pitch);
  lua_pop(L, 1);
  SubTable(L, ctx, "velocity");
  SetNumber(L, lua_gettop(L), "x", in.velocity.x());
  SetNumber(L, lua_gettop(L), "y", in.velocity.y());
  SetNumber(L, lua_gettop(L), "z", in.velocity.z());
  lua_pop(L, 1);
  SubTable(L, ctx, "windows");
  const int windows = lua_gettop(L);
  const int n = in.windows ? static_cast<int>(in.windows->size()) : 0;
  lua_pushnil(L);
  RawSetField(L, ctx, "best");
  for (int i = 0; i < n; ++i) {
    const WindowEstimate& e = (*in.windows)[i];
    if (lua_rawgeti(L, windows, i + 1) != LUA_TTABLE) {
      lua_pop(L, 1);
      lua_newtable(L);
      lua_pushvalue(L, -1);
      lua_rawseti(L, windows, i + 1);
    }
    const int w = lua_gettop(L);
    SetEstimateFields(L, w, e);
    bool closed = false;
    if (in.closed)
      for (const ClosedOpening& c : *in.closed) closed = closed || c.estimate_id == e.id;
    lua_pushstring(L, "closed");
    lua_pushboolean(L, closed);
    lua_rawset(L, w);
    if (e.id == in.best_id) {
      lua_pushvalue(L, w);
      RawSetField(L, ctx, "best");
    }
    lua_pop(L, 1);
  }
  // Drop entries beyond n so that #ctx.windows is the number of live estimates.
  for (int i = n + 1;; ++i) {
    if (lua_rawgeti(L, windows, i) == LUA_TNIL) {
      lua_pop(L, 1);
      break;
    }
    lua_pop(L, 1);
    lua_pushnil(L);
    lua_rawseti(L, windows, i);
  }
  lua_pop(L, 1);  // windows
  // The latest scan (UAV frame) and the pose it was taken at; nil before the first.
  if (in.scan && (in.scan_seq == 0 || in.scan_seq != scan_seq_copied_)) {
    scan_seq_copied_ = in.scan_seq;
    if (scan_ref_ < 0) {
      PushNewScan(L);
      scan_ref_ = luaL_ref(L, LUA_REGISTRYINDEX);
    }
    lua_rawgeti(L, LUA_REGISTRYINDEX, scan_ref_);
    LaserScan* s = static_cast<LaserScan*>(lua_touserdata(L, -1));
    s->angle_min = in.scan->angle_min;
    s->angle_increment = in.scan->angle_increment;
    const std::size_t before = s->ranges.capacity();
    s->ranges.assign(in.scan->ranges.begin(), in.scan->ranges.end());  // capacity reused
    // Counted in the mission's memory like any scan (released by the scan's __gc).
    if (s->ranges.capacity() > before) sandbox_->Charge((s->ranges.capacity() - before) * sizeof(double));
    RawSetField(L, ctx, "scan");
    SubTable(L, ctx, "scan_pose");
    SetNumber(L, lua_gettop(L), "x", in.scan_pose.position.x());
    SetNumber(L, lua_gettop(L), "y", in.scan_pose.position.y());
    SetNumber(L, lua_gettop(L), "z", in.scan_pose.position.z());
    SetNumber(L, lua_gettop(L), "yaw", in.scan_pose.yaw);
    lua_pop(L, 1);
  }
  lua_pop(L, 1);  // ctx
}

const MissionCommand& MissionHost::Tick(const MissionInput& in) {
  command_.Reset();
  if (abandoned_) {  // the engine hovers; a hot reload brings a fresh version in
    command_.kind = MissionCommand::Kind::kHover;
    return command_;
  }
  lua_State* L = sandbox_->L();
  scan_pose_ = in.scan_pose;
  std::string error;
  // ctx's update, the read of M.tick and the tick itself: one protected, budgeted call.
  const bool ok = sandbox_->Run(0, [&](lua_State* L) {
    UpdateContext(in);
    SetPlanningScan(L, in.scan, in.scan ? &scan_pose_ : nullptr);
    lua_rawgeti(L, LUA_REGISTRYINDEX, mission_ref_);
    lua_getfield(L, -1, "tick");
    lua_rawgeti(L, LUA_REGISTRYINDEX, ctx_ref_);
    lua_rawgeti(L, LUA_REGISTRYINDEX, cmd_ref_);
    lua_call(L, 2, 0);
  }, &error);
  if (!ok) {
    ++errors_;
    KeepError(error);
    if (errors_ <= 20 || errors_ % 500 == 0)  // rate-limited: the error repeats every tick
      std::fprintf(stderr, "[MissionHost]: t=%.2f s: %s (hovering)\n", in.t, error.c_str());
    if (sandbox_->memory_exhausted()) lua_gc(L, LUA_GCCOLLECT);
    command_.Reset();
    command_.kind = MissionCommand::Kind::kHover;
    if (++failed_ticks_ >= kAbandonAfterTicks) {
      abandoned_ = true;
      KeepError("mission abandoned after " + std::to_string(failed_ticks_) +
                " failed ticks in a row (the engine hovers; a fixed version is picked up by hot reload); last error: " +
                error);
      std::fprintf(stderr, "[MissionHost]: t=%.2f s: mission abandoned after %d failed ticks in a row: hovering\n",
                   in.t, failed_ticks_);
    }
  } else {
    failed_ticks_ = 0;
  }
  if (!defer_collection_) CollectStep();
  return command_;
}

// Collection in small steps between ticks: bounded pauses.
void MissionHost::CollectStep() { lua_gc(sandbox_->L(), LUA_GCSTEP, 0); }

int MissionHost::CmdLine(lua_State* L) {
  MissionHost* self = Self(L);
  luaL_checktype(L, 2, LUA_TTABLE);
  Eigen::Vector3d goal;
  const char* axes[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    lua_getfield(L, 2, axes[i]);
    if (lua_type(L, -1) != LUA_TNUMBER) return luaL_argerror(L, 2, lua_pushfstring(L, "goal.%s must be a number", axes[i]));
    goal[i] = lua_tonumber(L, -1);
    lua_pop(L, 1);
  }
  LineTrajectoryParams p;
  HeadingRule heading = HeadingRule::Fixed(0.0);
  bool has_heading = false;
  if (!lua_isnoneornil(L, 3)) {
    luaL_checktype(L, 3, LUA_TTABLE);
    // Unknown option keys are mistakes.
    lua_pushnil(L);
    while (lua_next(L, 3)) {
      lua_pop(L, 1);
      // No std::string here: luaL_argerror is a longjmp past this frame's destructors
      // (a long key leaked its copy on every refused call: uavm_fuzz_mission_host).
      const char* k = lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : "?";
      bool known = false;
      for (const char* option : {"speed", "heading", "face", "altitude", "dt"}) known = known || std::strcmp(k, option) == 0;
      if (!known)
        return luaL_argerror(L, 3, lua_pushfstring(L, "unknown option '%s' (speed, heading, face, altitude, dt)", k));
    }
    p.v_des = OptNumberField(L, 3, "speed", p.v_des);
    p.dt = OptNumberField(L, 3, "dt", p.dt);
    bool present = false;
    const double h = OptNumberField(L, 3, "heading", 0.0, &present);
    if (present) {
      heading = HeadingRule::Fixed(h);
      has_heading = true;
    }
    lua_getfield(L, 3, "face");
    if (lua_istable(L, -1)) {
      const int f = lua_gettop(L);
      heading = HeadingRule::Facing({OptNumberField(L, f, "x", 0.0), OptNumberField(L, f, "y", 0.0)});
      has_heading = true;
    }
    lua_pop(L, 1);
    const double alt = OptNumberField(L, 3, "altitude", 0.0, &present);
    if (present) p.constant_altitude = alt;
  }
  // Current pose from ctx.
  lua_rawgeti(L, LUA_REGISTRYINDEX, self->ctx_ref_);
  lua_getfield(L, -1, "pose");
  const int pose = lua_gettop(L);
  const Eigen::Vector3d from(OptNumberField(L, pose, "x", 0), OptNumberField(L, pose, "y", 0),
                             OptNumberField(L, pose, "z", 0));
  if (!has_heading) heading = HeadingRule::Fixed(OptNumberField(L, pose, "yaw", 0));
  lua_pop(L, 2);
  if (!SampleLineTrajectory(from, goal, heading, p, &self->command_.trajectory))
    return luaL_error(L, "cmd:line: goal, speed, dt and heading must be finite, speed and dt > 0");
  self->command_.kind = MissionCommand::Kind::kTrajectory;
  self->command_.landing = false;
  return 0;
}

int MissionHost::CmdHover(lua_State* L) {
  MissionHost* self = Self(L);
  self->command_.kind = MissionCommand::Kind::kHover;
  self->command_.trajectory.Clear();
  self->command_.landing = false;
  return 0;
}

// cmd:land([speed]): straight down to kLandHeight above the ground below (the altitude
// filter's height), heading kept, and hold there; a mission then finishes.
int MissionHost::CmdLand(lua_State* L) {
  MissionHost* self = Self(L);
  const double speed = luaL_optnumber(L, 2, 0.3);
  luaL_argcheck(L, std::isfinite(speed) && speed > 0 && speed <= 1.0, 2, "landing speed must be in (0, 1] m/s");
  lua_rawgeti(L, LUA_REGISTRYINDEX, self->ctx_ref_);
  const int ctx = lua_gettop(L);
  // The height above what is below: the lower rangefinder itself where it has a reading
  // (the altitude filter holds the height over obstacles and past a window's sill: right
  // for flying, wrong for touching down), else the filtered altitude.
  const double altitude = std::isfinite(self->range_down_) ? self->range_down_
                                                            : OptNumberField(L, ctx, "altitude", std::nan(""));
  lua_getfield(L, ctx, "pose");
  const int pose = lua_gettop(L);
  const Eigen::Vector3d from(OptNumberField(L, pose, "x", 0), OptNumberField(L, pose, "y", 0), OptNumberField(L, pose, "z", 0));
  const double yaw = OptNumberField(L, pose, "yaw", 0);
  lua_pop(L, 2);
  if (!std::isfinite(altitude)) return luaL_error(L, "cmd:land: no altitude above the ground yet (ctx.altitude)");
  const Eigen::Vector3d goal = from - Eigen::Vector3d(0, 0, std::max(0.0, altitude - kLandHeight));
  LineTrajectoryParams p;
  p.v_des = speed;
  if (!SampleLineTrajectory(from, goal, HeadingRule::Fixed(yaw), p, &self->command_.trajectory))
    return luaL_error(L, "cmd:land: the pose is not finite");
  self->command_.kind = MissionCommand::Kind::kTrajectory;
  self->command_.landing = true;
  return 0;
}

int MissionHost::CmdLidarMode(lua_State* L) {
  MissionHost* self = Self(L);
  static const char* const modes[] = {"sensitivity", "stability", nullptr};
  self->command_.lidar_indoor = luaL_checkoption(L, 2, nullptr, modes) == 0;
  return 0;
}

int MissionHost::CmdSetInside(lua_State* L) {
  MissionHost* self = Self(L);
  luaL_checktype(L, 2, LUA_TBOOLEAN);
  self->command_.inside = lua_toboolean(L, 2);
  return 0;
}

int MissionHost::CmdUseWindow(lua_State* L) {
  MissionHost* self = Self(L);
  self->command_.used_window = static_cast<int>(luaL_checkinteger(L, 2));
  return 0;
}

int MissionHost::CmdFinish(lua_State* L) {
  MissionHost* self = Self(L);
  luaL_checktype(L, 2, LUA_TBOOLEAN);
  // The first verdict stands: a later call (a success after a failure check in the same
  // tick, say) cannot overwrite it and hide a failure.
  if (self->command_.finished) return 0;
  self->command_.finished = true;
  self->command_.success = lua_toboolean(L, 2);
  self->command_.message = luaL_optstring(L, 3, "");
  return 0;
}

int MissionHost::CmdLog(lua_State* L) {
  MissionHost* self = Self(L);
  std::size_t length = 0;
  const char* msg = luaL_checklstring(L, 2, &length);
  char stamp[64];
  std::snprintf(stamp, sizeof stamp, "[%8.2f] ", self->now_);
  if (self->log_.size() + 1 < kMaxLogLines) {
    const std::size_t kept = std::min(length, kMaxLogLineBytes);
    Sandbox::ChargeOrRaise(L, kept + sizeof(std::string) + 16, "a cmd:log line");
    std::string line = std::string(stamp) + std::string(msg, kept);
    if (kept < length) line += " ... (" + std::to_string(length - kept) + " bytes cut)";
    self->log_.push_back(std::move(line));
    return 0;
  }
  // Full: the last line counts what was dropped.
  ++self->log_dropped_;
  std::string note = std::string(stamp) + "cmd:log: " + std::to_string(self->log_dropped_) +
                     " more lines dropped (at most " + std::to_string(kMaxLogLines) + " lines are kept)";
  if (self->log_dropped_ == 1) self->log_.push_back(std::move(note));
  else self->log_.back() = std::move(note);
  return 0;
}

}  // namespace uavm::lua
