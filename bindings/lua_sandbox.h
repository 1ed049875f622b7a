// lua_sandbox.h — A Lua 5.4 state that mission code cannot use to hurt the engine.
//
// Only safe libraries are opened (no io, os.execute, io.popen, dofile, loadfile, load of
// binary chunks, C modules, coroutines); `require` resolves Lua files under the mission
// directories. Memory is capped through the allocator, and what the script makes the engine
// allocate outside the Lua heap (scans, engine objects) is charged against the same cap.
// CPU time per call is capped by a watchdog thread that wakes once per budget period and,
// when the same call is still running and the calling thread has spent its budget of CPU
// time (not wall time: a tick preempted on a busy machine is not at fault), installs a hook
// (lua_sethook may be called asynchronously) that raises the error at the next instruction.
// Arming and disarming a call is an uncontended mutex, no system call: ticks pay nothing
// for the watchdog. A script within its budget runs with no hook at all: in Lua 5.4 any
// count hook sends every instruction through the slow path (~1.8x).
//
// The budget cannot be escaped (docs/safety.md): once spent, the hook stays and raises
// again at every instruction, and the script's pcall/xpcall re-raise a spent budget rather
// than return (an xpcall handler is skipped: handlers run with hooks off); finalizers run
// with hooks off too, so scripts may not set __gc; long C calls are bounded before they
// start (patterns whose worst case is too long for their subject, string.rep and table.move
// over more elements than the memory cap could hold); nested calls (the REPL's reload())
// run under the outer call's budget. The string metatable is locked (__metatable).
// The collector runs in generational mode and is stepped by the host between ticks.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <functional>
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
  // A call made while another is running (a C function the script called, such as the
  // REPL's reload()) runs under the outer call's budget and leaves it armed.
  bool Call(int nargs, int nresults, std::string* error);

  // Runs `body` as a protected call under the budget (as Call), with the `nargs` values on
  // top of the stack as its arguments (at 1..nargs in body's frame): engine code that
  // touches script-controlled tables (ctx, the mission table, values printed at the
  // prompt) goes through here, so that a raising or endless metamethod is an error, never
  // an abort or a hang. `body` may raise Lua errors; it should hold no objects with
  // destructors then. A C++ exception from `body` becomes a Lua error.
  bool Run(int nargs, const std::function<void(lua_State*)>& body, std::string* error);

  // True from the moment the running call's budget was found spent until the outermost
  // call returns.
  bool budget_spent() const { return spent_.load(std::memory_order_relaxed); }

  // Memory the script made the engine allocate outside the Lua heap, counted against the
  // same cap: Charge is false (nothing charged) when it would exceed the cap.
  bool Charge(std::size_t bytes);
  void Release(std::size_t bytes);
  // The sandbox of a state it created, null for other states (stock lua5.4's require "uavm").
  static Sandbox* Of(lua_State* L);
  // Charges `bytes` to the sandbox of L (none: nothing) after a full collection if need be,
  // or raises the memory-cap error naming `what`.
  static void ChargeOrRaise(lua_State* L, std::size_t bytes, const char* what);

  // An engine computation of bounded cost run for the script (a frontier plan over the
  // occupancy grid: a few milliseconds once a second) is not the script's to pay: its CPU
  // time is left out of the call's budget — up to one budget's worth per outermost call,
  // so that a script calling it in a loop is still stopped (at two budgets at most).
  // Leaving it in made a legitimate plan trip the budget now and then on a loaded
  // machine, so that the same seed flew differently.
  class EngineWork {
   public:
    explicit EngineWork(lua_State* L);
    ~EngineWork();
    EngineWork(const EngineWork&) = delete;
    EngineWork& operator=(const EngineWork&) = delete;

   private:
    Sandbox* sandbox_;
    double cpu_at_start_ = 0.0;
  };
  // The same for engine work done on a worker thread that the running call waited for
  // (the frontier explorer's worker, bindings/explorer_worker.h): its `cpu_s` counts
  // towards the call's budget as if the calling thread had spent it, and is excused within
  // the same allowance as EngineWork. A script that waits on the worker in a loop (the
  // waiting thread spends no CPU itself) is stopped like one computing in a loop. No-op
  // outside a call or without a sandbox.
  static void ChargeWorkerCpu(lua_State* L, double cpu_s);

  std::size_t memory_used() const { return used_ + external_; }
  bool memory_exhausted() const { return exhausted_; }
  const SandboxLimits& limits() const { return limits_; }

 private:
  static void* Alloc(void* ud, void* ptr, std::size_t osize, std::size_t nsize);
  static void Hook(lua_State* L, lua_Debug* ar);

  void Watchdog();
  bool Arm();      // true when this call is the outermost one (and now armed)
  void Excuse(long long ns);  // engine work left out of the running call's budget
  void Disarm();

  lua_State* L_ = nullptr;
  SandboxLimits limits_;
  std::size_t used_ = 0;      // the Lua heap
  std::size_t external_ = 0;  // charged by the engine for the script (Charge / Release)
  bool exhausted_ = false;
  // Watchdog state, guarded by mutex_.
  std::mutex mutex_;
  std::condition_variable wake_;
  bool armed_ = false, stop_ = false, fired_ = false;
  long call_id_ = 0;
  int depth_ = 0;                  // calls under way (nested ones run under the outer budget)
  std::atomic<bool> spent_{false};  // the outermost call's budget is spent
  std::atomic<long long> excused_ns_{0};  // engine work (EngineWork) in the outermost call
  std::atomic<long long> worker_ns_{0};   // worker CPU time it waited for (ChargeWorkerCpu)
  clockid_t cpu_clock_{};   // CPU clock of the thread making the calls
  std::thread watchdog_;
};

}  // namespace uavm::lua
