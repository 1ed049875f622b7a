// lua_sandbox.cc — Restricted libraries, allocator cap, deadline watchdog.
#include "bindings/lua_sandbox.h"

#include <lua5.4/lua.hpp>

#include <pthread.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>

namespace uavm::lua {

namespace {

const char kSandboxKey = 0;  // its address keys the registry entry of the sandbox

// [steps] the worst case a pattern call may have: ~5 ns a step, so ~0.1 s at most. A
// call over it is refused before it starts (a C call cannot be stopped by the hook).
constexpr double kMaxPatternSteps = 2e7;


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

// "file:line: " of the innermost Lua function running (the hook and the C wrappers raise
// from C, where luaL_where has no line to give).
void PushWhere(lua_State* L) {
  lua_Debug d;
  for (int level = 0; lua_getstack(L, level, &d); ++level) {
    if (lua_getinfo(L, "Sl", &d) && d.currentline > 0) {
      lua_pushfstring(L, "%s:%d: ", d.short_src, d.currentline);
      return;
    }
  }
  lua_pushliteral(L, "");
}

[[noreturn]] void RaiseBudget(lua_State* L, double budget_s) {
  PushWhere(L);
  lua_pushfstring(L, "CPU budget of %f s for this call exceeded", budget_s);
  lua_concat(L, 2);
  lua_error(L);
  std::abort();  // not reached: lua_error does not return
}

Sandbox& SandboxOf(lua_State* L) { return *Sandbox::Of(L); }

// pcall that does not swallow a spent budget.
int GuardedPcall(lua_State* L) {
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
  Sandbox& sb = SandboxOf(L);
  if (sb.budget_spent()) RaiseBudget(L, sb.limits().call_budget_s);
  return lua_gettop(L);
}

// The message handler xpcall gets: the script's handler, unless the budget is spent (a
// message handler runs with hooks off: it could not be stopped).
int XpcallHandler(lua_State* L) {
  if (SandboxOf(L).budget_spent()) return 1;
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, 1);
  return 1;
}

int GuardedXpcall(lua_State* L) {
  luaL_checktype(L, 2, LUA_TFUNCTION);
  lua_pushvalue(L, 2);
  lua_pushcclosure(L, XpcallHandler, 1);
  lua_replace(L, 2);
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
  Sandbox& sb = SandboxOf(L);
  if (sb.budget_spent()) RaiseBudget(L, sb.limits().call_budget_s);
  return lua_gettop(L);
}

// setmetatable refusing __gc: finalizers run with hooks off (no budget can stop them),
// also at lua_close.
int GuardedSetmetatable(lua_State* L) {
  if (lua_type(L, 2) == LUA_TTABLE) {
    lua_pushliteral(L, "__gc");
    if (lua_rawget(L, 2) != LUA_TNIL)
      return luaL_error(L, "setmetatable: __gc is not allowed in a mission (finalizers run outside the CPU budget)");
    lua_pop(L, 1);
  }
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
  return lua_gettop(L);
}

// Past the set "[...]" at p[i], read as the matcher reads it: the first character after
// '[' or '[^' belongs to the set even when it is ']'.
std::size_t SkipSet(const char* p, std::size_t m, std::size_t i) {
  if (i >= m || p[i] != '[') return i;
  ++i;
  if (i < m && p[i] == '^') ++i;
  do {
    if (i >= m) return m;
    if (p[i++] == '%' && i < m) ++i;
  } while (i < m && p[i] != ']');
  return i + 1;
}

// The most steps a Lua pattern can take on a subject of n bytes: each of the n + 1 start
// positions (1 when anchored) times (n + 1) per backtracking item (x*, x+, x-, %b) times
// 2 per optional one (x?) times the pattern's length.
double PatternWorstCase(const char* p, std::size_t m, std::size_t n) {
  std::size_t i = 0;
  double starts = static_cast<double>(n) + 1;
  if (m > 0 && p[0] == '^') {
    starts = 1;
    i = 1;
  }
  int backtracking = 0, optional = 0;
  while (i < m) {
    const char c = p[i];
    if (c == '(' || c == ')') {
      ++i;
      continue;
    }
    bool single = true;  // a single-character class, which a quantifier may follow
    if (c == '%' && i + 1 < m && p[i + 1] == 'b') {
      ++backtracking;
      i += 4;
      single = false;
    } else if (c == '%' && i + 1 < m && p[i + 1] == 'f') {
      i = SkipSet(p, m, i + 2);
      single = false;
    } else if (c == '%') {
      i += 2;
    } else if (c == '[') {
      i = SkipSet(p, m, i);
    } else {
      ++i;
    }
    if (single && i < m) {
      if (p[i] == '*' || p[i] == '+' || p[i] == '-') {
        ++backtracking;
        ++i;
      } else if (p[i] == '?') {
        ++optional;
        ++i;
      }
    }
  }
  const double per_start = std::pow(static_cast<double>(n) + 1, backtracking) * std::pow(2.0, std::min(optional, 200));
  return starts * per_start * (static_cast<double>(m) + 1);
}

// string.find / match / gmatch / gsub, refused when their worst case is too long.
int GuardedPattern(lua_State* L) {
  std::size_t n = 0, m = 0;
  luaL_checklstring(L, 1, &n);
  const char* p = luaL_checklstring(L, 2, &m);
  const char* name = lua_tostring(L, lua_upvalueindex(2));
  const bool plain = std::strcmp(name, "find") == 0 && lua_toboolean(L, 4);
  const double steps = plain ? (static_cast<double>(n) + 1) * (static_cast<double>(m) + 1) : PatternWorstCase(p, m, n);
  if (steps > kMaxPatternSteps) {
    PushWhere(L);
    lua_pushfstring(L, "string.%s: the pattern could take %f steps on a subject of %I bytes (at most %f: "
                    "a C call cannot be stopped by the CPU budget)", name, steps, static_cast<lua_Integer>(n),
                    kMaxPatternSteps);
    lua_concat(L, 2);
    return lua_error(L);
  }
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
  return lua_gettop(L);
}

// string.rep whose result the memory cap could not hold is refused before it starts; an
// empty result is made at once (the stock one loops n times to make it).
int GuardedRep(lua_State* L) {
  std::size_t l = 0, lsep = 0;
  luaL_checklstring(L, 1, &l);
  const lua_Integer n = luaL_checkinteger(L, 2);
  luaL_optlstring(L, 3, "", &lsep);
  if (n > 0) {
    const double total = static_cast<double>(n) * static_cast<double>(l) + static_cast<double>(n - 1) * static_cast<double>(lsep);
    if (total == 0) {
      lua_pushliteral(L, "");
      return 1;
    }
    if (total > static_cast<double>(SandboxOf(L).limits().memory_bytes)) {
      PushWhere(L);
      lua_pushfstring(L, "string.rep: a result of %f bytes is beyond the memory cap (%I bytes)", total,
                      static_cast<lua_Integer>(SandboxOf(L).limits().memory_bytes));
      lua_concat(L, 2);
      return lua_error(L);
    }
  }
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
  return lua_gettop(L);
}

// The most elements a table in this state can hold (16 bytes a slot at least).
lua_Integer MaxElements(lua_State* L) { return static_cast<lua_Integer>(SandboxOf(L).limits().memory_bytes / 16); }

constexpr lua_Integer kMaxCSort = 1 << 18;  // elements table.sort sorts without a comparator

[[noreturn]] void RaiseTooMany(lua_State* L, const char* name, lua_Integer count, lua_Integer most) {
  PushWhere(L);
  lua_pushfstring(L, "table.%s: %I elements, more than %I (the memory cap; table.sort without a comparator: "
                  "a C call the budget cannot stop)", name, count, most);
  lua_concat(L, 2);
  lua_error(L);
  std::abort();  // not reached
}

// table.move over more elements than could exist is refused (the stock one loops over
// absent ones without allocating anything); table.insert / remove / sort on a length
// (from __len) beyond that too.
int GuardedTable(lua_State* L) {
  const char* name = lua_tostring(L, lua_upvalueindex(2));
  if (std::strcmp(name, "move") == 0) {
    const lua_Integer f = luaL_checkinteger(L, 2), e = luaL_checkinteger(L, 3);
    if (e >= f && (f <= 0 ? e > MaxElements(L) + f : e - f >= MaxElements(L))) RaiseTooMany(L, name, e - f, MaxElements(L));
  } else if (!lua_isnoneornil(L, 1)) {
    const lua_Integer len = luaL_len(L, 1);
    // Without a comparator, sort runs in C throughout (numbers, strings): ~5e6 comparisons at most.
    const bool c_sort = std::strcmp(name, "sort") == 0 && lua_isnoneornil(L, 2);
    const lua_Integer most = c_sort ? std::min<lua_Integer>(MaxElements(L), kMaxCSort) : MaxElements(L);
    if (len > most || len < 0) RaiseTooMany(L, name, len, most);
  }
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
  return lua_gettop(L);
}

// os.date with a format of at most 256 bytes (each conversion is a strftime in C).
int GuardedDate(lua_State* L) {
  std::size_t n = 0;
  if (lua_type(L, 1) == LUA_TSTRING && (lua_tolstring(L, 1, &n), n > 256)) {
    PushWhere(L);
    lua_pushfstring(L, "os.date: a format of %I bytes (at most 256)", static_cast<lua_Integer>(n));
    lua_concat(L, 2);
    return lua_error(L);
  }
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
  return lua_gettop(L);
}

// Replaces lib[name] by `guard` with the original and the name as upvalues.
void Wrap(lua_State* L, const char* lib, const char* name, lua_CFunction guard) {
  if (lib) lua_getglobal(L, lib);
  else lua_pushglobaltable(L);
  lua_getfield(L, -1, name);
  lua_pushstring(L, name);
  lua_pushcclosure(L, guard, 2);
  lua_setfield(L, -2, name);
  lua_pop(L, 1);
}

int RunBody(lua_State* L) {
  const auto* body = static_cast<const std::function<void(lua_State*)>*>(lua_touserdata(L, -1));
  lua_pop(L, 1);
  bool failed = false;
  try {
    (*body)(L);
  } catch (const std::exception& e) {  // never through Lua's C frames
    lua_pushstring(L, e.what());
    failed = true;
  }
  if (failed) return lua_error(L);
  return 0;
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
  // load: text chunks only, and of a size the parser (a C call the hook cannot stop)
  // gets through in milliseconds; a reader function is called, and stopped, like Lua code.
  luaL_dostring(L_, "local load, type, error = load, type, error; _G.load = function(chunk, name, mode, env) "
                    "if type(chunk) == 'string' and #chunk > 1048576 then "
                    "error('load: a chunk of ' .. #chunk .. ' bytes (at most 1 MB: parsing cannot be stopped)', 2) end "
                    "return load(chunk, name, 't', env) end");
  // Budget escapes closed (see the header).
  Wrap(L_, nullptr, "pcall", GuardedPcall);
  Wrap(L_, nullptr, "xpcall", GuardedXpcall);
  Wrap(L_, nullptr, "setmetatable", GuardedSetmetatable);
  for (const char* f : {"find", "match", "gmatch", "gsub"}) Wrap(L_, LUA_STRLIBNAME, f, GuardedPattern);
  Wrap(L_, LUA_STRLIBNAME, "rep", GuardedRep);
  for (const char* f : {"move", "insert", "remove", "sort"}) Wrap(L_, LUA_TABLIBNAME, f, GuardedTable);
  Wrap(L_, LUA_OSLIBNAME, "date", GuardedDate);
  // The string metatable is shared by every string, the engine's too: not the script's.
  lua_pushliteral(L_, "");
  lua_getmetatable(L_, -1);
  lua_pushliteral(L_, "string");
  lua_setfield(L_, -2, "__metatable");
  lua_pop(L_, 2);
  lua_pushlightuserdata(L_, this);
  lua_rawsetp(L_, LUA_REGISTRYINDEX, &kSandboxKey);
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
  long long excused_at_seen = 0;  // its engine work then
  long long worker_at_seen = 0;   // the worker time it had waited for then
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
      excused_at_seen = excused_ns_.load(std::memory_order_relaxed);
      worker_at_seen = worker_ns_.load(std::memory_order_relaxed);
      continue;
    }
    // CPU time since it was first seen (the watchdog reads the clock, the tick never does),
    // less the engine work done for the script meanwhile.
    const double excused = 1e-9 * double(excused_ns_.load(std::memory_order_relaxed) - excused_at_seen);
    const double worker = 1e-9 * double(worker_ns_.load(std::memory_order_relaxed) - worker_at_seen);
    if (CpuSeconds(cpu_clock_) - cpu_at_seen + worker - excused < limits_.call_budget_s) continue;  // preempted, not busy
    // The same call, its CPU budget spent: stop it at the next instruction.
    fired_ = true;
    spent_.store(true, std::memory_order_relaxed);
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
  if (nsize > old && self->used_ + self->external_ + (nsize - old) > self->limits_.memory_bytes) {
    self->exhausted_ = true;
    return nullptr;  // Lua raises "not enough memory"
  }
  void* p = std::realloc(ptr, nsize);
  if (p) self->used_ = self->used_ - old + nsize;
  return p;
}

// Raises the budget error, and keeps raising it at every instruction until the outermost
// call returns: the script's own pcall cannot swallow it for good.
void Sandbox::Hook(lua_State* L, lua_Debug* ar) {
  Sandbox* self = *static_cast<Sandbox**>(lua_getextraspace(L));
  if (!self->spent_.load(std::memory_order_relaxed)) return;
  // Not inside the engine's own message handlers (they make the error's message).
  if (lua_getinfo(L, "f", ar)) {
    const lua_CFunction f = lua_tocfunction(L, -1);
    lua_pop(L, 1);
    if (f == Traceback || f == XpcallHandler) return;
  }
  RaiseBudget(L, self->limits_.call_budget_s);
}

Sandbox* Sandbox::Of(lua_State* L) {
  lua_rawgetp(L, LUA_REGISTRYINDEX, &kSandboxKey);
  auto* sb = static_cast<Sandbox*>(lua_touserdata(L, -1));
  lua_pop(L, 1);
  return sb;
}

bool Sandbox::Charge(std::size_t bytes) {
  if (used_ + external_ + bytes > limits_.memory_bytes) return false;
  external_ += bytes;
  return true;
}

// Kept apart from the Lua heap's count: a release that does not match its charge exactly
// can never make the allocator's own bookkeeping wrap.
void Sandbox::Release(std::size_t bytes) { external_ -= std::min(bytes, external_); }

void Sandbox::ChargeOrRaise(lua_State* L, std::size_t bytes, const char* what) {
  Sandbox* sb = Of(L);
  if (!sb || sb->Charge(bytes)) return;
  lua_gc(L, LUA_GCCOLLECT);  // objects no longer referenced give their memory back
  if (sb->Charge(bytes)) return;
  sb->exhausted_ = true;
  luaL_error(L, "memory cap reached (%I bytes): %s of %I bytes", static_cast<lua_Integer>(sb->limits_.memory_bytes),
             what, static_cast<lua_Integer>(bytes));
}

bool Sandbox::Arm() {
  if (depth_++ > 0) return false;  // nested: the outer call's budget goes on
  exhausted_ = false;
  std::lock_guard<std::mutex> lock(mutex_);
  if (call_id_ == 0) pthread_getcpuclockid(pthread_self(), &cpu_clock_);  // the calling thread
  armed_ = true;
  fired_ = false;
  spent_.store(false, std::memory_order_relaxed);
  excused_ns_.store(0, std::memory_order_relaxed);
  worker_ns_.store(0, std::memory_order_relaxed);
  ++call_id_;
  return true;
}

Sandbox::EngineWork::EngineWork(lua_State* L) : sandbox_(Of(L)) {
  if (sandbox_ && sandbox_->depth_ > 0) cpu_at_start_ = CpuSeconds(sandbox_->cpu_clock_);
}

Sandbox::EngineWork::~EngineWork() {
  if (!sandbox_ || sandbox_->depth_ == 0) return;
  sandbox_->Excuse(static_cast<long long>(1e9 * (CpuSeconds(sandbox_->cpu_clock_) - cpu_at_start_)));
}

// Engine work is excused up to one budget per outermost call.
void Sandbox::Excuse(long long ns) {
  const long long cap = static_cast<long long>(1e9 * limits_.call_budget_s);
  const long long before = excused_ns_.load(std::memory_order_relaxed);
  excused_ns_.store(std::min(cap, before + std::max(0LL, ns)), std::memory_order_relaxed);
}

void Sandbox::ChargeWorkerCpu(lua_State* L, double cpu_s) {
  Sandbox* sb = Of(L);
  if (!sb || sb->depth_ == 0 || !(cpu_s > 0)) return;
  const long long ns = static_cast<long long>(1e9 * cpu_s);
  // Counted first, then excused: the watchdog may read between the two, and must never
  // see more excused than counted.
  sb->worker_ns_.fetch_add(ns, std::memory_order_relaxed);
  sb->Excuse(ns);
}

void Sandbox::Disarm() {
  if (--depth_ > 0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  armed_ = false;
  if (fired_) lua_sethook(L_, nullptr, 0, 0);  // the hook stays until the outermost call ends
  spent_.store(false, std::memory_order_relaxed);
}

bool Sandbox::Call(int nargs, int nresults, std::string* error) {
  const int base = lua_gettop(L_) - nargs;  // index of the function
  lua_pushcfunction(L_, Traceback);
  lua_insert(L_, base);
  const bool outer = Arm();
  const int status = lua_pcall(L_, nargs, nresults, base);
  const bool spent = budget_spent();
  Disarm();
  if (status != LUA_OK || (!outer && spent)) {
    if (error) {
      *error = status == LUA_OK ? "CPU budget of the outer call exceeded"
               : lua_tostring(L_, -1) ? lua_tostring(L_, -1) : "error object is not a string";
      if (status == LUA_ERRMEM) *error = "memory cap reached (" + std::to_string(limits_.memory_bytes) + " bytes): " + *error;
    }
    lua_settop(L_, base - 1);
    return false;
  }
  lua_remove(L_, base);
  return true;
}

bool Sandbox::Run(int nargs, const std::function<void(lua_State*)>& body, std::string* error) {
  lua_pushcfunction(L_, RunBody);
  lua_insert(L_, -1 - nargs);
  lua_pushlightuserdata(L_, const_cast<std::function<void(lua_State*)>*>(&body));
  return Call(nargs + 1, 0, error);
}

}  // namespace uavm::lua
