// lua_uavm.cc — The `uavm` Lua library: the engine's planning helpers for missions.
//
// Windows are tables with x, y, z, yaw, width, height (as in ctx.windows); points are
// tables with x, y, z. Results come back as multiple values, not new tables, so that a
// mission calling them every tick makes no garbage.
#include <lua5.4/lua.hpp>

#include <cmath>
#include <new>
#include <optional>
#include <string>
#include <type_traits>

#include "bindings/engine_config.h"
#include "bindings/lua_engine_objects.h"
#include "bindings/lua_sandbox.h"
#include "bindings/lua_exploration.h"
#include "bindings/mission_host.h"
#include "engine/common/angles.h"
#include "engine/planning/corridor_check.h"
#include "engine/planning/flythrough_goals.h"
#include "engine/planning/wall_following.h"

namespace uavm::lua {

namespace {

double Field(lua_State* L, int idx, const char* key, int arg) {
  lua_getfield(L, idx, key);
  if (lua_type(L, -1) != LUA_TNUMBER) {
    lua_pop(L, 1);
    return luaL_argerror(L, arg, lua_pushfstring(L, "field '%s' must be a number", key));
  }
  const double v = lua_tonumber(L, -1);
  lua_pop(L, 1);
  return v;
}

Eigen::Vector3d Point(lua_State* L, int arg) {
  luaL_checktype(L, arg, LUA_TTABLE);
  return {Field(L, arg, "x", arg), Field(L, arg, "y", arg), Field(L, arg, "z", arg)};
}

WindowGeometry Window(lua_State* L, int arg) {
  luaL_checktype(L, arg, LUA_TTABLE);
  WindowGeometry w;
  w.center = Point(L, arg);
  w.yaw = Field(L, arg, "yaw", arg);
  w.width = Field(L, arg, "width", arg);
  w.height = Field(L, arg, "height", arg);
  return w;
}

// uavm.window_side(window, point) -> s (eq. 4.10-4.11)
int WindowSideL(lua_State* L) {
  lua_pushinteger(L, WindowSide(Window(L, 1), Point(L, 2)));
  return 1;
}

// uavm.approach_goal(window, point, d_front) -> x, y, z, heading (eq. 4.9-4.12)
int ApproachGoalL(lua_State* L) {
  const Goal g = ApproachGoal(Window(L, 1), Point(L, 2), luaL_checknumber(L, 3));
  lua_pushnumber(L, g.position.x());
  lua_pushnumber(L, g.position.y());
  lua_pushnumber(L, g.position.z());
  lua_pushnumber(L, g.heading);
  return 4;
}

// uavm.through_goal(window, s, d_beh, z) -> x, y, z, heading (eq. 4.13-4.16)
int ThroughGoalL(lua_State* L) {
  const int s = static_cast<int>(luaL_checkinteger(L, 2));
  luaL_argcheck(L, s == 1 || s == -1, 2, "side must be 1 or -1");
  const Goal g = ThroughGoal(Window(L, 1), s, luaL_checknumber(L, 3), luaL_checknumber(L, 4));
  lua_pushnumber(L, g.position.x());
  lua_pushnumber(L, g.position.y());
  lua_pushnumber(L, g.position.z());
  lua_pushnumber(L, g.heading);
  return 4;
}

// uavm.distance(a, b [, "xy"]) -> metres
int DistanceL(lua_State* L) {
  const Eigen::Vector3d a = Point(L, 1), b = Point(L, 2);
  const bool planar = lua_isstring(L, 3) && std::string(lua_tostring(L, 3)) == "xy";
  lua_pushnumber(L, planar ? (a - b).head<2>().norm() : (a - b).norm());
  return 1;
}

// uavm.wrap_angle(a) -> (-pi, pi]
int WrapAngleL(lua_State* L) {
  lua_pushnumber(L, WrapAngle(luaL_checknumber(L, 1)));
  return 1;
}

// uavm.angle_diff(to, from) -> signed smallest rotation
int AngleDiffL(lua_State* L) {
  lua_pushnumber(L, AngleDifference(luaL_checknumber(L, 1), luaL_checknumber(L, 2)));
  return 1;
}

// --- WallFollower objects -------------------------------------------------------------

constexpr const char* kWallFollowerMeta = "uavm.WallFollower";
constexpr std::size_t kWallFollowerBytes = 16 << 10;  // its buffers, charged to the mission's memory
constexpr const char* kScanKey = "uavm.planning_scan";
constexpr const char* kScanPoseKey = "uavm.planning_pose";

struct WallFollowerUd {
  WallFollowParams params;
  WallApproach approach;
  WallFollower follower;
  RoundCompletion round;
};

const PreparedScan* PlanningScan(lua_State* L, const Pose** pose) {
  lua_getfield(L, LUA_REGISTRYINDEX, kScanKey);
  const auto* scan = static_cast<const PreparedScan*>(lua_touserdata(L, -1));
  lua_getfield(L, LUA_REGISTRYINDEX, kScanPoseKey);
  *pose = static_cast<const Pose*>(lua_touserdata(L, -1));
  lua_pop(L, 2);
  if (!scan || !*pose) luaL_error(L, "no LiDAR scan yet (wall following plans on the engine's latest scan)");
  return scan;
}

// uavm.corridor_clear(from, to, half_width) -> clear, along, lateral: whether no return
// of the engine's latest scan lies within half_width of the segment from -> to (xy);
// else the distance along it to the nearest blocking return and that return's distance
// from the line. Without a scan yet: false (nothing vouches for the corridor).
int CorridorClearL(lua_State* L) {
  const Eigen::Vector3d a = Point(L, 1), b = Point(L, 2);
  const double half_width = luaL_checknumber(L, 3);
  lua_getfield(L, LUA_REGISTRYINDEX, kScanKey);
  const auto* scan = static_cast<const PreparedScan*>(lua_touserdata(L, -1));
  lua_getfield(L, LUA_REGISTRYINDEX, kScanPoseKey);
  const auto* pose = static_cast<const Pose*>(lua_touserdata(L, -1));
  lua_pop(L, 2);
  if (!scan || !pose || scan->size() == 0) {
    lua_pushboolean(L, 0);
    lua_pushnumber(L, 0.0);
    lua_pushnumber(L, 0.0);
    return 3;
  }
  const CorridorResult r = CheckCorridor(*scan, *pose, a.head<2>(), b.head<2>(), half_width);
  lua_pushboolean(L, r.clear);
  lua_pushnumber(L, r.along);
  lua_pushnumber(L, r.lateral);
  return 3;
}

// uavm.WallFollower{ d_des = 1.5, phi_des = math.pi / 2, ... } (thesis 4.2): any
// WallFollowParams key (engine/parameters.cc), over the defaults of this state (the
// engine configuration's wall_follow group).
int NewWallFollowerL(lua_State* L) {
  WallFollowParams p = WallFollowDefaults(L);
  ReadDescribedOptions(L, 1, &p);
  Sandbox::ChargeOrRaise(L, kWallFollowerBytes, "a uavm.WallFollower");
  auto* ud = static_cast<WallFollowerUd*>(lua_newuserdatauv(L, sizeof(WallFollowerUd), 0));
  new (ud) WallFollowerUd{p, WallApproach(p), WallFollower(p), RoundCompletion(p.done_radius, p.round_tolerance)};
  luaL_setmetatable(L, kWallFollowerMeta);
  return 1;
}

WallFollowerUd* CheckWallFollower(lua_State* L) {
  return static_cast<WallFollowerUd*>(luaL_checkudata(L, 1, kWallFollowerMeta));
}

void PushGoal(lua_State* L, const Goal& g) {
  lua_pushnumber(L, g.position.x());
  lua_pushnumber(L, g.position.y());
  lua_pushnumber(L, g.position.z());
  lua_pushnumber(L, g.heading);
}

// wf:approach(ctx) -> x, y, z, heading, reached (eq. 4.17-4.20)
int WallApproachL(lua_State* L) {
  WallFollowerUd* wf = CheckWallFollower(L);
  const Pose* pose = nullptr;
  const PreparedScan* scan = PlanningScan(L, &pose);
  const std::optional<Goal> g = wf->approach.Update(*scan, *pose);
  if (!g) return 0;  // nothing seen: nil
  PushGoal(L, *g);
  lua_pushboolean(L, wf->approach.Reached(*pose));
  return 5;
}

// wf:follow(ctx) -> x, y, z, heading, d_wall, oncoming (eq. 4.21-4.28)
int WallFollowL(lua_State* L) {
  WallFollowerUd* wf = CheckWallFollower(L);
  const Pose* pose = nullptr;
  const PreparedScan* scan = PlanningScan(L, &pose);
  const std::optional<WallFollowStep> s = wf->follower.Update(*scan, *pose);
  if (!s) return 0;
  PushGoal(L, s->goal);
  lua_pushnumber(L, s->d_wall);
  lua_pushboolean(L, s->oncoming_wall);
  return 6;
}

// wf:start_round(ctx) / wf:round_done(ctx) -> bool, turned (end of 4.2.2)
int StartRoundL(lua_State* L) {
  WallFollowerUd* wf = CheckWallFollower(L);
  const Pose* pose = nullptr;
  PlanningScan(L, &pose);
  wf->round.Start(*pose);
  return 0;
}

int RoundDoneL(lua_State* L) {
  WallFollowerUd* wf = CheckWallFollower(L);
  const Pose* pose = nullptr;
  PlanningScan(L, &pose);
  lua_pushboolean(L, wf->round.Update(*pose));
  lua_pushnumber(L, wf->round.turned());
  return 2;
}

// Unreachable from scripts (the metatable is locked); once, on a live object only.
int WallFollowerGcL(lua_State* L) {
  auto* wf = static_cast<WallFollowerUd*>(luaL_testudata(L, 1, kWallFollowerMeta));
  if (!wf) return 0;
  wf->~WallFollowerUd();
  if (Sandbox* sb = Sandbox::Of(L)) sb->Release(kWallFollowerBytes);
  lua_pushnil(L);
  lua_setmetatable(L, 1);
  return 0;
}

int WallFollowerToStringL(lua_State* L) {
  const WallFollowerUd* wf = CheckWallFollower(L);
  lua_pushfstring(L, "uavm.WallFollower(d_des=%f, %s)", wf->params.d_des,
                  wf->params.counter_clockwise ? "counter-clockwise" : "clockwise");
  return 1;
}

void RegisterWallFollower(lua_State* L) {
  static const luaL_Reg methods[] = {{"approach", WallApproachL}, {"follow", WallFollowL},
                                     {"start_round", StartRoundL}, {"round_done", RoundDoneL},
                                     {nullptr, nullptr}};
  DefineClass(L, kWallFollowerMeta, methods, WallFollowerGcL, WallFollowerToStringL);
}

const luaL_Reg kFunctions[] = {{"WallFollower", NewWallFollowerL},{"window_side", WindowSideL}, {"approach_goal", ApproachGoalL},
                               {"through_goal", ThroughGoalL}, {"distance", DistanceL},
                               {"wrap_angle", WrapAngleL},     {"angle_diff", AngleDiffL},
                               {"corridor_clear", CorridorClearL},
                               {nullptr, nullptr}};

constexpr const char* kWallFollowDefaultsKey = "uavm.wall_follow_defaults";

}  // namespace

static_assert(std::is_trivially_destructible_v<WallFollowParams>, "kept in a userdata without __gc");

void SetWallFollowDefaults(lua_State* L, const WallFollowParams& params) {
  auto* p = static_cast<WallFollowParams*>(lua_newuserdatauv(L, sizeof(WallFollowParams), 0));
  new (p) WallFollowParams(params);  // trivially destructible: no __gc
  lua_setfield(L, LUA_REGISTRYINDEX, kWallFollowDefaultsKey);
}

WallFollowParams WallFollowDefaults(lua_State* L) {
  lua_getfield(L, LUA_REGISTRYINDEX, kWallFollowDefaultsKey);
  const auto* p = static_cast<const WallFollowParams*>(lua_touserdata(L, -1));
  const WallFollowParams params = p ? *p : WallFollowParams{};
  lua_pop(L, 1);
  return params;
}

void SetPlanningScan(lua_State* L, const PreparedScan* scan, const Pose* pose) {
  lua_pushlightuserdata(L, const_cast<PreparedScan*>(scan));
  lua_setfield(L, LUA_REGISTRYINDEX, kScanKey);
  lua_pushlightuserdata(L, const_cast<Pose*>(pose));
  lua_setfield(L, LUA_REGISTRYINDEX, kScanPoseKey);
}

void OpenUavmLibrary(lua_State* L) {
  RegisterWallFollower(L);
  luaL_newlib(L, kFunctions);
  RegisterEngineObjects(L);
  RegisterExploration(L);
  lua_pushstring(L, "0.1");
  lua_setfield(L, -2, "version");
  lua_setglobal(L, "uavm");
}

}  // namespace uavm::lua
