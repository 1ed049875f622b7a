// lua_sandbox.cc — Restricted libraries, allocator cap, deadline watchdog.
#include "bindings/lua_sandbox.h"

#include <lua5.4/lua.hpp>

#include <pthread.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace uavm::lua {

namespace {


// require "x.y" -> <mission_dir>/x/y.lua, nothing else.
int SafeSearcher(lua_State* L) {
  const char* name = luaL_checkstring(L, 1);
  for (const char* p = name; *p; ++p) {
    if (!(std::isalnum(static_cast<unsigned char>(*p)) || *p == '_' || *p == '.')) {
      lua_pushfstring(L, "\n\tmodule name '%s' may contain only letters, digits, '_' and '.'", name);
      return 1;
    }
  }
  std::string rel = name;
  for (char& c : rel)
    if (c == '.') c = '/';
  lua_getfield(L, LUA_REGISTRYINDEX, "uavm.mission_roots");
  const lua_Integer n = luaL_len(L, -1);
  std::string tried;
  for (lua_Integer i = 1; i <= n; ++i) {
    lua_rawgeti(L, -1, i);
    const std::string path = std::string(lua_tostring(L, -1)) + "/" + rel + ".lua";
    lua_pop(L, 1);
    FILE* f = std::fopen(path.c_str(), "r");
    if (!f) {
      tried += "\n\tno mission file '" + path + "'";
      continue;
    }
    std::fclose(f);
    lua_pop(L, 1);  // roots
    if (luaL_loadfilex(L, path.c_str(), "t") != LUA_OK) return lua_error(L);  // syntax error: report it
    lua_pushstring(L, path.c_str());
    return 2;
  }
  lua_pop(L, 1);
  lua_pushstring(L, tried.c_str());
  return 1;
}

int Traceback(lua_State* L) {
  const char* msg = lua_tostring(L, 1);
  if (!msg) msg = luaL_typename(L, 1);
  luaL_traceback(L, L, msg, 1);
  return 1;
}

}  // namespace

Sandbox::Sandbox(const std::vector<std::string>& roots, const SandboxLimits& limits) : limits_(limits) {
  L_ = lua_newstate(&Sandbox::Alloc, this);
  if (!L_) std::abort();
  lua_atpanic(L_, [](lua_State* L) -> int {
    std::fprintf(stderr, "[LuaHost]: unprotected Lua error: %s\n", lua_tostring(L, -1));
    std::abort();
  });
  *static_cast<Sandbox**>(lua_getextraspace(L_)) = this;
  for (const auto& lib : {std::pair<const char*, lua_CFunction>{LUA_GNAME, luaopen_base},
                          {LUA_LOADLIBNAME, luaopen_package}, {LUA_TABLIBNAME, luaopen_table},
                          {LUA_STRLIBNAME, luaopen_string}, {LUA_MATHLIBNAME, luaopen_math},
                          {LUA_UTF8LIBNAME, luaopen_utf8}, {LUA_OSLIBNAME, luaopen_os}}) {
    luaL_requiref(L_, lib.first, lib.second, 1);
    lua_pop(L_, 1);
  }
  // Keep os.clock/time/date; drop what touches the system.
  lua_getglobal(L_, "os");
  for (const char* f : {"execute", "exit", "getenv", "remove", "rename", "setlocale", "tmpname"}) {
    lua_pushnil(L_);
    lua_setfield(L_, -2, f);
  }
  lua_pop(L_, 1);
  for (const char* g : {"dofile", "loadfile"}) {
    lua_pushnil(L_);
    lua_setglobal(L_, g);
  }
  // load: text chunks only.
  luaL_dostring(L_, "local load = load; _G.load = function(chunk, name, mode, env) "
                    "return load(chunk, name, 't', env) end");
  // require: only our searcher, rooted at the mission directory.
  lua_createtable(L_, static_cast<int>(roots.size()), 0);
  for (std::size_t i = 0; i < roots.size(); ++i) {
    lua_pushstring(L_, roots[i].c_str());
    lua_rawseti(L_, -2, static_cast<lua_Integer>(i + 1));
  }
  lua_setfield(L_, LUA_REGISTRYINDEX, "uavm.mission_roots");
  lua_getglobal(L_, "package");
  lua_newtable(L_);
  lua_pushcfunction(L_, SafeSearcher);
  lua_rawseti(L_, -2, 1);
  lua_setfield(L_, -2, "searchers");
  for (const char* f : {"loadlib", "cpath", "path"}) {
    lua_pushnil(L_);
    lua_setfield(L_, -2, f);
  }
  lua_pop(L_, 1);
  lua_gc(L_, LUA_GCGEN, 0, 0);
  watchdog_ = std::thread([this] { Watchdog(); });
}

Sandbox::~Sandbox() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  watchdog_.join();
  if (L_) lua_close(L_);
}

namespace {
double CpuSeconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
}  // namespace

void Sandbox::Watchdog() {
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(limits_.call_budget_s));
  long seen = -1;          // the call that was running at the previous wake
  double cpu_at_seen = 0;  // the calling thread's CPU time then
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    wake_.wait_for(lock, period);
    if (stop_) break;
    if (!armed_) {
      seen = -1;
      continue;
    }
    if (call_id_ != seen) {  // a call begun since the last wake: start counting its CPU time
      seen = call_id_;
      cpu_at_seen = CpuSeconds(cpu_clock_);
      continue;
    }
    // CPU time since it was first seen (the watchdog reads the clock, the tick never does).
    if (CpuSeconds(cpu_clock_) - cpu_at_seen < limits_.call_budget_s) continue;  // preempted, not busy
    // The same call, its CPU budget spent: stop it at the next instruction.
    fired_ = true;
    armed_ = false;
    seen = -1;
    lua_sethook(L_, &Sandbox::Hook, LUA_MASKCALL | LUA_MASKRET | LUA_MASKLINE | LUA_MASKCOUNT, 1);
  }
}

void* Sandbox::Alloc(void* ud, void* ptr, std::size_t osize, std::size_t nsize) {
  auto* self = static_cast<Sandbox*>(ud);
  const std::size_t old = ptr ? osize : 0;
  if (nsize == 0) {
    self->used_ -= old;
    std::free(ptr);
    return nullptr;
  }
  if (nsize > old && self->used_ + (nsize - old) > self->limits_.memory_bytes) {
    self->exhausted_ = true;
    return nullptr;  // Lua raises "not enough memory"
  }
  void* p = std::realloc(ptr, nsize);
  if (p) self->used_ = self->used_ - old + nsize;
  return p;
}

void Sandbox::Hook(lua_State* L, lua_Debug*) {
  Sandbox* self = *static_cast<Sandbox**>(lua_getextraspace(L));
  lua_sethook(L, nullptr, 0, 0);  // once: the error handler must run unhooked
  luaL_error(L, "CPU budget of %f s for this call exceeded", self->limits_.call_budget_s);
}

bool Sandbox::Call(int nargs, int nresults, std::string* error) {
  const int base = lua_gettop(L_) - nargs;  // index of the function
  lua_pushcfunction(L_, Traceback);
  lua_insert(L_, base);
  exhausted_ = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (call_id_ == 0) pthread_getcpuclockid(pthread_self(), &cpu_clock_);  // the calling thread
    armed_ = true;
    fired_ = false;
    ++call_id_;
  }
  const int status = lua_pcall(L_, nargs, nresults, base);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    armed_ = false;
    if (fired_) lua_sethook(L_, nullptr, 0, 0);  // fired as the call was ending
  }
  if (status != LUA_OK) {
    if (error) {
      *error = lua_tostring(L_, -1) ? lua_tostring(L_, -1) : "error object is not a string";
      if (status == LUA_ERRMEM) *error = "memory cap reached (" + std::to_string(limits_.memory_bytes) + " bytes): " + *error;
    }
    lua_settop(L_, base - 1);
    return false;
  }
  lua_remove(L_, base);
  return true;
}

}  // namespace uavm::lua
