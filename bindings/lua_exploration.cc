// lua_exploration.cc — uavm.Explorer: frontier exploration of a building's inside in Lua.
//
//   local ex = uavm.Explorer { clearance = 0.75, budget_m = 300 }  -- OccupancyGridParams and FrontierParams keys
//   ex:update(ctx.scan, pose)                 -- true when the scan was new (mapped); pose with roll, pitch
//   ex:plan(ctx.pose)                         -- asks for the next frontier (planned off the tick) ...
//   local goal, why = ex:goal()               -- ... and takes it, a tick later: as next_goal's
//   ex:plan_to(ctx.pose, target [, radius])   -- asks for a path likewise (back to the window); ex:goal()
//   local goal, why = ex:next_goal(ctx.pose)  -- at once: {x, y, z, yaw, distance, frontier = {x, y}} or nil, reason
//   ex:path_to(ctx.pose, target [, radius])   -- the same towards a point, at once
//   ex:block(a, b), ex:give_up(point)         -- a virtual wall (the entry window); a frontier not to aim at
//   ex:explored_fraction(), ex:stats(), ex:map(), ex:reset([centre]), ex:pending()
//
// The map is centred on the first pose given (the entry) unless reset elsewhere. Options
// are read through the parameter descriptions (engine/parameters.cc), strictly.
//
// Off the tick: the first kWorkersPerState explorers of a Lua state each own an
// ExplorerWorker (bindings/explorer_worker.h), a thread that maps the scans update hands
// it and makes the plans plan / plan_to ask for, in call order; every other method waits
// for those jobs first, so results depend on the calls alone, never on timing. Further
// explorers (and any whose thread could not be started) run the same calls synchronously:
// a script cannot multiply threads. The worker's CPU time a call waits for is charged to
// the script's budget as engine work (Sandbox::ChargeWorkerCpu), and the explorer's memory
// (its grid, scratch and scan buffers: ~12 MB at the defaults) to its memory cap.
#include "bindings/lua_exploration.h"

#include <lua5.4/lua.hpp>

#include <cmath>
#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <system_error>
#include <vector>

#include "bindings/engine_config.h"
#include "bindings/explorer_worker.h"
#include "bindings/lua_engine_objects.h"
#include "bindings/lua_sandbox.h"
#include "engine/parameters.h"
#include "engine/planning/frontier_exploration.h"

namespace uavm::lua {

namespace {

constexpr const char* kExplorerMeta = "uavm.Explorer";
constexpr const char* kScanMeta = "uavm.Scan";

// Explorers with a worker thread of their own in one Lua state; further ones are synchronous.
constexpr int kWorkersPerState = 2;
const char kWorkerCountKey = 0;  // registry: the state's explorers with a worker

int WorkerCount(lua_State* L) {
  lua_rawgetp(L, LUA_REGISTRYINDEX, &kWorkerCountKey);
  const int n = static_cast<int>(lua_tointeger(L, -1));
  lua_pop(L, 1);
  return n;
}

void SetWorkerCount(lua_State* L, int n) {
  lua_pushinteger(L, n);
  lua_rawsetp(L, LUA_REGISTRYINDEX, &kWorkerCountKey);
}

struct ExplorerUd {
  // Exactly one of the two: the explorer on a worker thread, or held here and run in the call.
  std::unique_ptr<ExplorerWorker> worker;
  std::unique_ptr<FrontierExplorer> local;
  PreparedScan prepared;
  BeamDefects defects;
  std::vector<double> last_ranges;  // the scan mapped last: ctx.scan is the same until a new one
  Pose last_pose;
  bool started = false;
  ExplorationPlan plan;             // the last frontier plan (stats' status)
  ExplorationPlan local_request;    // a synchronous explorer's requested plan
  bool requested = false;           // plan / plan_to asked, goal not yet taken
  bool request_is_frontier = false; // by plan (a frontier), not plan_to
  Pose request_pose;
  std::size_t charged = 0;          // bytes charged to the sandbox
};

ExplorerUd* Check(lua_State* L) { return static_cast<ExplorerUd*>(luaL_checkudata(L, 1, kExplorerMeta)); }

// nil, "no scan mapped yet": what every query answers before the first update (or block).
int PushNothingMapped(lua_State* L) {
  lua_pushnil(L);
  lua_pushliteral(L, "no scan mapped yet");
  return 2;
}

// Charges what the worker's jobs that the call waited for cost, and raises a job's failure.
void Settle(lua_State* L, ExplorerUd* ud) {
  if (!ud->worker) return;
  ud->worker->Wait();
  Sandbox::ChargeWorkerCpu(L, ud->worker->TakeWaitedCpu());
  {
    std::string e = ud->worker->TakeError();
    if (e.empty()) return;
    lua_pushlstring(L, e.data(), e.size());
  }
  lua_error(L);
}

// The explorer, every job it was given done.
FrontierExplorer& Explorer(lua_State* L, ExplorerUd* ud) {
  if (!ud->worker) return *ud->local;
  Settle(L, ud);
  return ud->worker->explorer();
}

double Number(lua_State* L, int idx, const char* key, int arg, double def, bool required) {
  lua_getfield(L, idx, key);
  double v = def;
  if (lua_type(L, -1) == LUA_TNUMBER) v = lua_tonumber(L, -1);
  else if (required || !lua_isnil(L, -1))
    luaL_argerror(L, arg, lua_pushfstring(L, "field '%s' must be a number, got %s", key, luaL_typename(L, -1)));
  lua_pop(L, 1);
  return v;
}

Pose PoseArg(lua_State* L, int arg) {
  luaL_checktype(L, arg, LUA_TTABLE);
  Pose p;
  p.position = {Number(L, arg, "x", arg, 0, true), Number(L, arg, "y", arg, 0, true), Number(L, arg, "z", arg, 0, true)};
  p.yaw = Number(L, arg, "yaw", arg, 0, false);
  p.roll = Number(L, arg, "roll", arg, 0, false);
  p.pitch = Number(L, arg, "pitch", arg, 0, false);
  return p;
}

Eigen::Vector2d PointArg(lua_State* L, int arg) {
  luaL_checktype(L, arg, LUA_TTABLE);
  return {Number(L, arg, "x", arg, 0, true), Number(L, arg, "y", arg, 0, true)};
}

// Reads both parameter groups from the table at 1; pushes the error and returns true on a
// bad one. Every C++ object is gone when it returns (luaL_argerror jumps).
bool PushOptionsError(lua_State* L, OccupancyGridParams* grid, FrontierParams* frontier) {
  std::vector<ParamRef> fields = Bind(Description<OccupancyGridParams>(), grid);
  for (const ParamRef& r : Bind(Description<FrontierParams>(), frontier)) fields.push_back(r);
  std::string e = ReadParamOptions(L, 1, fields);
  if (e.empty()) e = Validate(*grid);
  if (e.empty()) e = Validate(*frontier);
  if (e.empty()) return false;
  lua_pushlstring(L, e.data(), e.size());
  return true;
}

// uavm.Explorer([opts])
int NewExplorerL(lua_State* L) {
  OccupancyGridParams grid;
  FrontierParams frontier;
  if (!lua_isnoneornil(L, 1)) {
    luaL_checktype(L, 1, LUA_TTABLE);
    if (PushOptionsError(L, &grid, &frontier)) return luaL_argerror(L, 1, lua_tostring(L, -1));
  }
  // Charged at its largest (scans of ScanLimits' most beams in every buffer), before anything
  // is made: a refused charge leaves nothing behind. (The userdata itself is on the Lua heap,
  // counted by the allocator.)
  const int beams = ScanLimits{}.max_beams;
  const std::size_t bytes = sizeof(ExplorerWorker) + FrontierExplorer::MemoryBytes(grid) + ExplorerWorker::MaxBufferBytes(beams) +
                            static_cast<std::size_t>(beams) * (2 * sizeof(double) + sizeof(Eigen::Vector2d));
  Sandbox::ChargeOrRaise(L, bytes, "a uavm.Explorer");
  const int workers = WorkerCount(L);
  void* mem = lua_newuserdatauv(L, sizeof(ExplorerUd), 0);
  ExplorerUd* ud = new (mem) ExplorerUd();
  ud->charged = bytes;
  luaL_setmetatable(L, kExplorerMeta);  // from here on __gc releases the charge
  bool no_memory = false;
  try {
    if (workers < kWorkersPerState) {
      try {
        ud->worker = std::make_unique<ExplorerWorker>(grid, frontier);
        SetWorkerCount(L, workers + 1);
      } catch (const std::system_error&) {  // no thread to be had: synchronous
        ud->worker.reset();
      }
    }
    if (!ud->worker) ud->local = std::make_unique<FrontierExplorer>(grid, frontier);
  } catch (const std::bad_alloc&) {  // no C++ exception may cross the Lua C call
    no_memory = true;
  }
  if (no_memory) return luaL_error(L, "uavm.Explorer: out of memory for its grid");  // __gc releases the charge
  return 1;
}

// ex:update(scan, pose) -> true when mapped, false when it was the scan mapped last;
// nil, reason for a refused scan.
int UpdateL(lua_State* L) {
  ExplorerUd* ud = Check(L);
  const LaserScan& scan = *static_cast<LaserScan*>(luaL_checkudata(L, 2, kScanMeta));
  const Pose pose = PoseArg(L, 3);
  if (ud->started && scan.ranges == ud->last_ranges && pose.position == ud->last_pose.position &&
      pose.yaw == ud->last_pose.yaw) {
    lua_pushboolean(L, false);
    return 1;
  }
  const ScanRejection r = PrepareScan(scan, ScanLimits{}, &ud->prepared, &ud->defects);
  if (r != ScanRejection::kNone) {
    lua_pushnil(L);
    lua_pushstring(L, ToString(r));
    return 2;
  }
  if (!ud->started) {
    Explorer(L, ud).Reset(pose.position.head<2>());
    ud->started = true;
  }
  ud->last_ranges = scan.ranges;
  ud->last_pose = pose;
  if (ud->worker) {
    ud->worker->SubmitUpdate(ud->prepared, pose);  // waits only when kQueueDepth jobs are queued
    Sandbox::ChargeWorkerCpu(L, ud->worker->TakeWaitedCpu());
  } else {
    const Sandbox::EngineWork work(L);
    ud->local->Update(ud->prepared, pose);
  }
  lua_pushboolean(L, true);
  return 1;
}

// The first waypoint of a plan as {x, y, z, yaw, distance, gx, gy, waypoints, frontier = {x, y}}
// (z the pose's, yaw along the leg), or nil, reason.
int PushPlan(lua_State* L, const ExplorationPlan& plan, const Pose& pose) {
  if (plan.status != ExplorationStatus::kGoal) {
    lua_pushnil(L);
    lua_pushstring(L, ToString(plan.status));
    return 2;
  }
  const Eigen::Vector2d w = plan.waypoints.front();
  const Eigen::Vector2d d = w - pose.position.head<2>();
  lua_createtable(L, 0, 7);
  const int t = lua_gettop(L);
  auto set = [&](const char* k, double v) {
    lua_pushnumber(L, v);
    lua_setfield(L, t, k);
  };
  set("x", w.x());
  set("y", w.y());
  set("z", pose.position.z());
  set("yaw", d.norm() > 0.05 ? std::atan2(d.y(), d.x()) : pose.yaw);
  set("distance", plan.path_length);
  set("gx", plan.waypoints.back().x());  // the end of the path
  set("gy", plan.waypoints.back().y());
  lua_createtable(L, 0, 2);
  lua_pushnumber(L, plan.frontier.x());
  lua_setfield(L, -2, "x");
  lua_pushnumber(L, plan.frontier.y());
  lua_setfield(L, -2, "y");
  lua_setfield(L, t, "frontier");
  lua_pushinteger(L, static_cast<lua_Integer>(plan.waypoints.size()));
  lua_setfield(L, t, "waypoints");
  return 1;
}

// ex:next_goal(pose) -> {x, y, z, yaw, distance, gx, gy, waypoints, frontier = {x, y}} or nil, reason
int NextGoalL(lua_State* L) {
  ExplorerUd* ud = Check(L);
  const Pose pose = PoseArg(L, 2);
  if (!ud->started) return PushNothingMapped(L);
  FrontierExplorer& ex = Explorer(L, ud);
  {
    const Sandbox::EngineWork work(L);  // bounded by the grid's size, not the script's to pay
    ud->plan = ex.Plan(pose.position.head<2>());
  }
  return PushPlan(L, ud->plan, pose);
}

// ex:path_to(pose, target [, radius]) -> the first waypoint as next_goal's, or nil, reason:
// through the mapped free space to within radius (0.5 m) of target.
int PathToL(lua_State* L) {
  ExplorerUd* ud = Check(L);
  const Pose pose = PoseArg(L, 2);
  const Eigen::Vector2d target = PointArg(L, 3);
  const double radius = luaL_optnumber(L, 4, 0.5);
  if (!ud->started) return PushNothingMapped(L);
  FrontierExplorer& ex = Explorer(L, ud);
  ExplorationPlan plan;
  {
    const Sandbox::EngineWork work(L);
    plan = ex.PlanTo(pose.position.head<2>(), target, radius);
  }
  return PushPlan(L, plan, pose);
}

// ex:plan(pose) -> true, or nil, reason: asks for next_goal(pose), made off the tick; the
// result is taken by ex:goal() (a later tick). A request not yet taken is replaced.
int PlanL(lua_State* L) {
  ExplorerUd* ud = Check(L);
  const Pose pose = PoseArg(L, 2);
  if (!ud->started) return PushNothingMapped(L);
  ud->requested = true;
  ud->request_is_frontier = true;
  ud->request_pose = pose;
  if (ud->worker) {
    ud->worker->SubmitPlan(pose.position.head<2>());
    Sandbox::ChargeWorkerCpu(L, ud->worker->TakeWaitedCpu());
  } else {
    const Sandbox::EngineWork work(L);
    ud->local_request = ud->local->Plan(pose.position.head<2>());
  }
  lua_pushboolean(L, true);
  return 1;
}

// ex:plan_to(pose, target [, radius]) -> true, or nil, reason: asks for path_to's result,
// made off the tick; taken by ex:goal().
int PlanToL(lua_State* L) {
  ExplorerUd* ud = Check(L);
  const Pose pose = PoseArg(L, 2);
  const Eigen::Vector2d target = PointArg(L, 3);
  const double radius = luaL_optnumber(L, 4, 0.5);
  if (!ud->started) return PushNothingMapped(L);
  ud->requested = true;
  ud->request_is_frontier = false;
  ud->request_pose = pose;
  if (ud->worker) {
    ud->worker->SubmitPlanTo(pose.position.head<2>(), target, radius);
    Sandbox::ChargeWorkerCpu(L, ud->worker->TakeWaitedCpu());
  } else {
    const Sandbox::EngineWork work(L);
    ud->local_request = ud->local->PlanTo(pose.position.head<2>(), target, radius);
  }
  lua_pushboolean(L, true);
  return 1;
}

// ex:goal() -> the result of the last plan / plan_to, as next_goal / path_to return it
// (waiting for it if need be), once; nil, "no plan requested" otherwise.
int GoalL(lua_State* L) {
  ExplorerUd* ud = Check(L);
  if (!ud->requested) {
    lua_pushnil(L);
    lua_pushliteral(L, "no plan requested");
    return 2;
  }
  Settle(L, ud);
  ud->requested = false;
  const ExplorationPlan& plan = ud->worker ? ud->worker->plan() : ud->local_request;
  if (ud->request_is_frontier) ud->plan = plan;
  return PushPlan(L, plan, ud->request_pose);
}

// ex:pending() -> true while a plan asked for has not been taken by ex:goal().
int PendingL(lua_State* L) {
  lua_pushboolean(L, Check(L)->requested);
  return 1;
}

// ex:give_up(point): frontiers near it are no longer aimed at.
int GiveUpL(lua_State* L) {
  ExplorerUd* ud = Check(L);
  const Eigen::Vector2d p = PointArg(L, 2);
  Explorer(L, ud).GiveUp(p);
  return 0;
}

// ex:block(a, b): the segment a-b becomes a wall in the map (nothing plans through it).
int BlockL(lua_State* L) {
  ExplorerUd* ud = Check(L);
  const Eigen::Vector2d a = PointArg(L, 2), b = PointArg(L, 3);
  FrontierExplorer& ex = Explorer(L, ud);
  if (!ud->started) {
    ex.Reset(0.5 * (a + b));
    ud->started = true;
  }
  ex.grid().MarkSegmentOccupied(a, b);
  return 0;
}

// ex:reset([centre]): forgets the map; the next update (or centre) centres it.
int ResetL(lua_State* L) {
  ExplorerUd* ud = Check(L);
  FrontierExplorer& ex = Explorer(L, ud);
  ud->started = false;
  ud->requested = false;
  ud->last_ranges.clear();
  if (!lua_isnoneornil(L, 2)) {
    ex.Reset(PointArg(L, 2));
    ud->started = true;
  }
  return 0;
}

int ExploredFractionL(lua_State* L) {
  ExplorerUd* ud = Check(L);
  lua_pushnumber(L, Explorer(L, ud).ExploredFraction());
  return 1;
}

// ex:stats() -> {flown, free_m2, occupied_m2, reachable_m2, clusters, given_up, explored_fraction, status,
//                threaded (the explorer has a worker thread)}
int StatsL(lua_State* L) {
  ExplorerUd* ud = Check(L);
  const FrontierExplorer& e = Explorer(L, ud);
  lua_createtable(L, 0, 9);
  const int t = lua_gettop(L);
  auto set = [&](const char* k, double v) {
    lua_pushnumber(L, v);
    lua_setfield(L, t, k);
  };
  set("flown", e.flown());
  set("free_m2", e.grid().FreeArea());
  set("occupied_m2", e.grid().OccupiedArea());
  set("reachable_m2", e.reachable_free_area());
  lua_pushinteger(L, static_cast<lua_Integer>(e.clusters().size()));
  lua_setfield(L, t, "clusters");
  lua_pushinteger(L, static_cast<lua_Integer>(e.given_up().size()));
  lua_setfield(L, t, "given_up");
  set("explored_fraction", e.ExploredFraction());
  lua_pushstring(L, ToString(ud->plan.status));
  lua_setfield(L, t, "status");
  lua_pushboolean(L, ud->worker != nullptr);
  lua_setfield(L, t, "threaded");
  return 1;
}

// ex:map() -> {resolution, x0, y0, width, height, rows = {"..#  ", ...}} over the cells
// touched: '.' free, '#' occupied, ' ' unknown; rows[1] is the southmost.
int MapL(lua_State* L) {
  ExplorerUd* ud = Check(L);
  const OccupancyGrid& g = Explorer(L, ud).grid();
  lua_createtable(L, 0, 6);
  const int t = lua_gettop(L);
  lua_pushnumber(L, g.resolution());
  lua_setfield(L, t, "resolution");
  if (g.empty()) {
    lua_pushinteger(L, 0);
    lua_setfield(L, t, "width");
    return 1;
  }
  const Cell lo = g.touched_min(), hi = g.touched_max();
  const Eigen::Vector2d o = g.Center(lo) - Eigen::Vector2d::Constant(0.5 * g.resolution());
  lua_pushnumber(L, o.x());
  lua_setfield(L, t, "x0");
  lua_pushnumber(L, o.y());
  lua_setfield(L, t, "y0");
  lua_pushinteger(L, hi.x - lo.x + 1);
  lua_setfield(L, t, "width");
  lua_pushinteger(L, hi.y - lo.y + 1);
  lua_setfield(L, t, "height");
  lua_createtable(L, hi.y - lo.y + 1, 0);
  luaL_Buffer b;
  for (int y = lo.y; y <= hi.y; ++y) {
    luaL_buffinit(L, &b);
    for (int x = lo.x; x <= hi.x; ++x) {
      const CellState s = g.State(Cell{x, y});
      luaL_addchar(&b, s == CellState::kFree ? '.' : s == CellState::kOccupied ? '#' : ' ');
    }
    luaL_pushresult(&b);
    lua_rawseti(L, -2, y - lo.y + 1);
  }
  lua_setfield(L, t, "rows");
  return 1;
}

// __gc (also at lua_close): joins the worker (a job under way ends first), gives back the
// charge and the worker's place. Once only: the metatable goes with the object.
int GcL(lua_State* L) {
  void* mem = lua_touserdata(L, 1);
  if (!mem || !lua_getmetatable(L, 1)) return 0;
  lua_pop(L, 1);
  auto* ud = static_cast<ExplorerUd*>(mem);
  if (ud->worker) SetWorkerCount(L, WorkerCount(L) - 1);
  if (Sandbox* sb = Sandbox::Of(L)) sb->Release(ud->charged);
  ud->~ExplorerUd();
  lua_pushnil(L);
  lua_setmetatable(L, 1);
  return 0;
}

int ToStringL(lua_State* L) {
  ExplorerUd* ud = Check(L);
  const FrontierExplorer& e = Explorer(L, ud);
  lua_pushfstring(L, "uavm.Explorer(%f m2 free, %d frontier clusters, %f m flown)", e.grid().FreeArea(),
                  static_cast<int>(e.clusters().size()), e.flown());
  return 1;
}

}  // namespace

void RegisterExploration(lua_State* L) {
  static const luaL_Reg methods[] = {{"update", UpdateL},
                                     {"next_goal", NextGoalL},
                                     {"path_to", PathToL},
                                     {"plan", PlanL},
                                     {"plan_to", PlanToL},
                                     {"goal", GoalL},
                                     {"pending", PendingL},
                                     {"give_up", GiveUpL},
                                     {"block", BlockL},
                                     {"reset", ResetL},
                                     {"explored_fraction", ExploredFractionL},
                                     {"stats", StatsL},
                                     {"map", MapL},
                                     {nullptr, nullptr}};
  DefineClass(L, kExplorerMeta, methods, GcL, ToStringL);
  lua_pushcfunction(L, NewExplorerL);
  lua_setfield(L, -2, "Explorer");
}

}  // namespace uavm::lua
