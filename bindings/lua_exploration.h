// lua_exploration.h — uavm.Explorer: the occupancy grid and frontier explorer in Lua
// (docs/lua-api.md, "uavm.Explorer").
#pragma once

struct lua_State;

namespace uavm::lua {

// Adds uavm.Explorer to the table on top of the stack (the uavm library).
void RegisterExploration(lua_State* L);

}  // namespace uavm::lua
