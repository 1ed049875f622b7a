// lua_sandbox.h — A Lua 5.4 state that mission code cannot use to hurt the engine.
//
// Only safe libraries are opened (no io, os.execute, io.popen, dofile, loadfile, load of
// binary chunks, C modules); `require` resolves Lua files under the mission directories.
// Memory is capped through the allocator. CPU time per call is capped by a watchdog
// thread that wakes once per budget period and, when the same call is still running and
// the calling thread has spent its budget of CPU time (not wall time: a tick preempted on
// a busy machine is not at fault), installs a hook (lua_sethook may be called
// asynchronously) that raises the error at the next instruction. Arming and disarming a
// call is an uncontended mutex, no system call: ticks pay nothing for the watchdog. A script within its budget runs with no hook at all:
// in Lua 5.4 any count hook sends every instruction through the slow path (~1.8x).
// The collector runs in generational mode and is stepped by the host between ticks.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <thread>
#include <time.h>
#include <string>
#include <vector>

struct lua_State;
struct lua_Debug;

namespace uavm::lua {

struct SandboxLimits {
  std::size_t memory_bytes = 64u << 20;  // allocator cap
  double call_budget_s = 0.005;          // CPU budget of one protected call (tick)
};

class Sandbox {
 public:
  // `require "a.b"` looks for a/b.lua under each of `roots` in turn (the mission's own
  // directory first, then the mission libraries).
  Sandbox(const std::vector<std::string>& roots, const SandboxLimits& limits = {});
  ~Sandbox();
  Sandbox(const Sandbox&) = delete;
  Sandbox& operator=(const Sandbox&) = delete;

  lua_State* L() const { return L_; }

  // Calls the function below `nargs` arguments on the stack with a traceback handler and
  // the CPU budget armed. Returns true on success (results on the stack); false with the
  // message and traceback in *error, the stack cleaned.
  bool Call(int nargs, int nresults, std::string* error);

  std::size_t memory_used() const { return used_; }
  bool memory_exhausted() const { return exhausted_; }
  const SandboxLimits& limits() const { return limits_; }

 private:
  static void* Alloc(void* ud, void* ptr, std::size_t osize, std::size_t nsize);
  static void Hook(lua_State* L, lua_Debug* ar);

  void Watchdog();

  lua_State* L_ = nullptr;
  SandboxLimits limits_;
  std::size_t used_ = 0;
  bool exhausted_ = false;
  // Watchdog state, guarded by mutex_.
  std::mutex mutex_;
  std::condition_variable wake_;
  bool armed_ = false, stop_ = false, fired_ = false;
  long call_id_ = 0;
  clockid_t cpu_clock_{};   // CPU clock of the thread making the calls
  std::thread watchdog_;
};

}  // namespace uavm::lua
