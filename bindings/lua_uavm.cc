// lua_uavm.cc — The `uavm` Lua library: the engine's planning helpers for missions.
//
// Windows are tables with x, y, z, yaw, width, height (as in ctx.windows); points are
// tables with x, y, z. Results come back as multiple values, not new tables, so that a
// mission calling them every tick makes no garbage.
#include <lua5.4/lua.hpp>

#include <cmath>

#include "bindings/mission_host.h"
#include "engine/common/angles.h"
#include "engine/planning/flythrough_goals.h"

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

const luaL_Reg kFunctions[] = {{"window_side", WindowSideL}, {"approach_goal", ApproachGoalL},
                               {"through_goal", ThroughGoalL}, {"distance", DistanceL},
                               {"wrap_angle", WrapAngleL},     {"angle_diff", AngleDiffL},
                               {nullptr, nullptr}};

}  // namespace

void OpenUavmLibrary(lua_State* L) {
  luaL_newlib(L, kFunctions);
  lua_pushstring(L, "0.1");
  lua_setfield(L, -2, "version");
  lua_setglobal(L, "uavm");
}

}  // namespace uavm::lua

// require "uavm" from stock lua5.4 (LUA_CPATH pointing at the build).
extern "C" int luaopen_uavm(lua_State* L) {
  uavm::lua::OpenUavmLibrary(L);
  lua_getglobal(L, "uavm");
  return 1;
}
