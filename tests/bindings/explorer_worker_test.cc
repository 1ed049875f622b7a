// explorer_worker_test.cc — The frontier explorer off the tick (bindings/explorer_worker.h):
// its jobs give exactly what the synchronous calls give, in Lua too (uavm.Explorer's
// plan / plan_to / goal against next_goal / path_to); threads are bounded per Lua state and
// given back; a script waiting on the worker in a loop is still stopped by the CPU budget;
// and the whole mission flies identically twice.
#include <gtest/gtest.h>
#include <lua5.4/lua.hpp>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "bindings/explorer_worker.h"
#include "bindings/lua_sandbox.h"
#include "bindings/mission_host.h"
#include "programs/sim_mission.h"
#include "programs/summary_json.h"

namespace uavm {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A 20 x 12 m room (inside faces at x = 0, 20, y = 0, 12) with a door gap in its north wall
// at x 9..10 opening onto nothing: the range from p along a.
double RoomRange(const Eigen::Vector2d& p, double a) {
  const Eigen::Vector2d d(std::cos(a), std::sin(a));
  double r = std::numeric_limits<double>::infinity();
  if (d.x() > 1e-9) r = std::min(r, (20.0 - p.x()) / d.x());
  if (d.x() < -1e-9) r = std::min(r, -p.x() / d.x());
  if (d.y() < -1e-9) r = std::min(r, -p.y() / d.y());
  if (d.y() > 1e-9) {
    const double t = (12.0 - p.y()) / d.y(), x = p.x() + t * d.x();
    if (x < 9.0 || x > 10.0) r = std::min(r, t);
  }
  return r;
}

PreparedScan Scan(const Eigen::Vector2d& p) {
  PreparedScan s;
  s.angle_min = -kPi;
  s.angle_increment = 2 * kPi / 720;
  s.circular = true;
  for (int i = 0; i < 720; ++i) {
    const double a = s.Bearing(i), r = RoomRange(p, a);
    s.ranges.push_back(r);
    s.points.push_back(std::isfinite(r) ? Eigen::Vector2d(r * Eigen::Vector2d(std::cos(a), std::sin(a)))
                                        : Eigen::Vector2d::Zero());
  }
  return s;
}

Pose At(double x, double y) {
  Pose p;
  p.position = {x, y, 1.5};
  return p;
}

void ExpectSamePlan(const ExplorationPlan& a, const ExplorationPlan& b) {
  EXPECT_EQ(a.status, b.status);
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  for (std::size_t i = 0; i < a.waypoints.size(); ++i) EXPECT_EQ(a.waypoints[i], b.waypoints[i]) << i;
  EXPECT_EQ(a.frontier, b.frontier);
  EXPECT_EQ(a.path_length, b.path_length);
}

void ExpectSameExplorer(const FrontierExplorer& a, const FrontierExplorer& b) {
  const OccupancyGrid &ga = a.grid(), &gb = b.grid();
  ASSERT_EQ(ga.touched_min(), gb.touched_min());
  ASSERT_EQ(ga.touched_max(), gb.touched_max());
  for (int i = 0; i < ga.width() * ga.height(); ++i) ASSERT_EQ(ga.LogOdds(i), gb.LogOdds(i)) << "cell " << i;
  EXPECT_EQ(a.flown(), b.flown());
  EXPECT_EQ(a.clusters().size(), b.clusters().size());
  EXPECT_EQ(a.given_up().size(), b.given_up().size());
  EXPECT_EQ(a.ExploredFraction(), b.ExploredFraction());
}

// The worker runs the very calls, in order: plans, the map and the statistics equal the
// synchronous explorer's, whether each job is waited for at once or the queue overflows.
TEST(ExplorerWorker, JobsGiveExactlyWhatTheSynchronousCallsGive) {
  lua::ExplorerWorker worker({}, {});
  FrontierExplorer sync;
  worker.explorer().Reset({2, 6});
  sync.Reset({2, 6});
  int plans = 0;
  for (double x = 2; x <= 8; x += 0.5) {
    worker.SubmitUpdate(Scan({x, 6}), At(x, 6));
    sync.Update(Scan({x, 6}), At(x, 6));
    if (static_cast<int>(2 * x) % 3 == 0) {
      worker.SubmitPlan({x, 6});
      ExpectSamePlan(worker.plan(), sync.Plan({x, 6}));
      ++plans;
    }
  }
  EXPECT_GT(plans, 2);
  EXPECT_EQ(worker.plan().status, ExplorationStatus::kGoal);  // the door gap is a frontier
  // More jobs than the queue holds, none waited for: the submit waits for the oldest.
  for (int k = 0; k < 3 * lua::ExplorerWorker::kQueueDepth; ++k) {
    const double y = 4.0 + 0.25 * k;
    worker.SubmitUpdate(Scan({8, y}), At(8, y));
    sync.Update(Scan({8, y}), At(8, y));
  }
  worker.SubmitPlanTo({8, 7}, {2, 3}, 0.5);
  ExpectSamePlan(worker.plan(), sync.PlanTo({8, 7}, {2, 3}, 0.5));
  worker.SubmitPlan({8, 7});
  ExpectSamePlan(worker.plan(), sync.Plan({8, 7}));
  ExpectSameExplorer(worker.explorer(), sync);
  EXPECT_GT(worker.TakeWaitedCpu(), 0.0);  // the jobs' CPU time, to charge to the script
  EXPECT_EQ(worker.TakeWaitedCpu(), 0.0);  // once
  EXPECT_EQ(worker.TakeError(), "");
}

// A worker destroyed with jobs queued ends at once (the one under way first).
TEST(ExplorerWorker, DestroyedWithJobsQueuedJoins) {
  for (int i = 0; i < 3; ++i) {
    lua::ExplorerWorker worker({}, {});
    worker.explorer().Reset({2, 6});
    for (int k = 0; k < lua::ExplorerWorker::kQueueDepth + 2; ++k) {
      worker.SubmitUpdate(Scan({2.0 + k, 6}), At(2.0 + k, 6));
      worker.SubmitPlan({2.0 + k, 6});
    }
  }
  SUCCEED();
}

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

// Runs `chunk` as one budgeted call of a mission sandbox: "" or the error.
std::string RunChunk(lua::MissionHost& host, const std::string& chunk) {
  lua_State* L = host.sandbox().L();
  if (luaL_loadbufferx(L, chunk.data(), chunk.size(), "=explorer", "t") != LUA_OK) {
    std::string e = lua_tostring(L, -1);
    lua_pop(L, 1);
    return e;
  }
  std::string error;
  if (!host.sandbox().Call(0, 0, &error) && error.empty()) error = "?";
  return error;
}

// The room of RoomRange as a uavm.Scan from (px, py), in Lua.
const char* kLuaRoom = R"(
local function room_scan(px, py)
  local r = {}
  for i = 0, 719 do
    local a = -math.pi + i * 2 * math.pi / 720
    local dx, dy, best = math.cos(a), math.sin(a), math.huge
    if dx > 1e-9 then best = math.min(best, (20 - px) / dx) end
    if dx < -1e-9 then best = math.min(best, -px / dx) end
    if dy < -1e-9 then best = math.min(best, -py / dy) end
    if dy > 1e-9 then
      local t = (12 - py) / dy
      local x = px + t * dx
      if x < 9 or x > 10 then best = math.min(best, t) end
    end
    r[i + 1] = best
  end
  return uavm.Scan { ranges = r, angle_min = -math.pi, angle_increment = 2 * math.pi / 720, range_max = 1e9 }
end
local function same(a, b, what)
  assert((a == nil) == (b == nil), what .. ": one is nil")
  if a == nil then return end
  for _, k in ipairs { "x", "y", "z", "yaw", "distance", "gx", "gy", "waypoints" } do
    assert(a[k] == b[k], string.format("%s.%s: %s vs %s", what, k, tostring(a[k]), tostring(b[k])))
  end
  assert(a.frontier.x == b.frontier.x and a.frontier.y == b.frontier.y, what .. ".frontier")
end
)";

// plan / plan_to then goal, threaded or not, equal next_goal / path_to; the third explorer
// of a state has no thread; a collected one gives its thread back.
TEST(LuaExplorer, PlanAndGoalEqualNextGoalThreadedOrNot) {
  lua::MissionHost host(Write("explorer_mission.lua", "return { tick = function(ctx, cmd) cmd:hover() end }"), {},
                        lua::SandboxLimits{64u << 20, 30.0});
  const std::string e = RunChunk(host, std::string(kLuaRoom) + R"(
local a, b, c = uavm.Explorer {}, uavm.Explorer {}, uavm.Explorer {}
assert(a:stats().threaded and b:stats().threaded, "the first two have a worker")
assert(not c:stats().threaded, "the third is synchronous")
local g, why = a:goal()
assert(g == nil and why == "no plan requested", tostring(why))
assert(a:plan({ x = 2, y = 6, z = 1.5 }) == nil, "no scan mapped yet")
local goals = 0
for step = 0, 12 do
  local pose = { x = 2 + 0.5 * step, y = 6, z = 1.5, yaw = 0.1 * step }
  local scan = room_scan(pose.x, pose.y)
  assert(a:update(scan, pose) == true and c:update(scan, pose) == true)
  assert(a:update(scan, pose) == false, "the same scan again is not mapped")
  if step % 3 == 0 then
    assert(a:plan(pose) and a:pending())
    assert(c:plan(pose) and c:pending())
    local ga, wa = a:goal()
    local gc, wc = c:goal()
    assert(not a:pending() and a:goal() == nil, "a goal is taken once")
    same(ga, c:next_goal(pose), "plan vs next_goal " .. step)
    same(ga, gc, "threaded vs synchronous " .. step)
    assert(wa == wc)
    if ga then goals = goals + 1 end
  end
end
assert(goals >= 3, "frontier goals planned: " .. goals)
local pose = { x = 8, y = 6, z = 1.5 }
a:plan_to(pose, { x = 2, y = 3 }, 0.5)
local way = a:goal()
assert(way, "a way back")
same(way, c:path_to(pose, { x = 2, y = 3 }, 0.5), "plan_to vs path_to")
a:give_up({ x = 9.5, y = 11.5 })
c:give_up({ x = 9.5, y = 11.5 })
a:plan(pose)
same(a:goal(), c:next_goal(pose), "after give_up")
local sa, sc = a:stats(), c:stats()
for _, k in ipairs { "flown", "free_m2", "occupied_m2", "reachable_m2", "clusters", "given_up", "explored_fraction", "status" } do
  assert(sa[k] == sc[k], k .. ": " .. tostring(sa[k]) .. " vs " .. tostring(sc[k]))
end
local ma, mc = a:map(), c:map()
assert(ma.width == mc.width and ma.height == mc.height and table.concat(ma.rows) == table.concat(mc.rows))
a, b = nil, nil
collectgarbage()
assert(uavm.Explorer {}:stats().threaded, "a collected explorer gives its thread back")
)");
  EXPECT_EQ(e, "");
}

// Each explorer is charged its grid against the memory cap: a script cannot make them
// without bound (nor their threads).
TEST(LuaExplorer, ExplorersAreChargedAgainstTheMemoryCap) {
  lua::MissionHost host(Write("explorer_mission.lua", "return { tick = function(ctx, cmd) cmd:hover() end }"), {},
                        lua::SandboxLimits{32u << 20, 1.0});
  const std::string e = RunChunk(host, "local keep = {} for i = 1, 100 do keep[i] = uavm.Explorer {} end");
  EXPECT_NE(e.find("memory cap reached"), std::string::npos) << e;
  EXPECT_NE(e.find("a uavm.Explorer"), std::string::npos) << e;
  // Unreferenced ones are collected to make room.
  EXPECT_EQ(RunChunk(host, "for i = 1, 20 do local ex = uavm.Explorer {} end"), "");
}

// Waiting on the worker costs the waiting thread no CPU: the jobs' CPU time is charged to
// the call, so a script planning in a loop is stopped as its synchronous form is.
TEST(LuaExplorer, PlanningInALoopOnTheWorkerIsStillStopped) {
  lua::MissionHost host(Write("explorer_mission.lua", "return { tick = function(ctx, cmd) cmd:hover() end }"), {},
                        lua::SandboxLimits{64u << 20, 0.005});
  const auto start = std::chrono::steady_clock::now();
  const std::string e = RunChunk(host, std::string(kLuaRoom) + R"(
local ex = uavm.Explorer {}
assert(ex:stats().threaded)
local pose = { x = 4, y = 6, z = 1.5 }
ex:update(room_scan(4, 6), pose)
plans = 0
while true do ex:plan(pose) ex:goal() plans = plans + 1 end
)");
  EXPECT_NE(e.find("CPU budget of"), std::string::npos) << e;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  // Stopped at two budgets of the worker's CPU time (each plan here takes ~0.5 ms of it),
  // not after the waiting thread's own CPU time has slowly reached the budget (~100 plans
  // and more when the wait is not charged).
  lua_State* L = host.sandbox().L();
  lua_getglobal(L, "plans");
  const lua_Integer plans = lua_tointeger(L, -1);
  lua_pop(L, 1);
  RecordProperty("plans", static_cast<int>(plans));
  EXPECT_LT(plans, 40);
}

// The same mission twice: the same flight to the last digit of the summary, though the
// worker's timing differs from run to run.
TEST(ExplorerDeterminism, TheWholeMissionFliesIdenticallyTwice) {
  auto fly = [] {
    programs::SimMissionOptions o;
    o.mission = std::string(UAVM_SOURCE_DIR) + "/missions/enter_explore_exit.lua";
    o.world = std::string(UAVM_SOURCE_DIR) + "/examples/worlds/mbzirc_building.lua";
    o.library_dirs = {std::string(UAVM_SOURCE_DIR) + "/missions"};
    o.time_limit = 300;
    programs::SimMission sim(o);
    std::string error;
    EXPECT_TRUE(sim.Start(&error)) << error;
    while (sim.Tick()) {
    }
    programs::Json j = sim.Summary().ToJson();
    j["wall_time_s"] = 0;
    j["real_time_factor"] = 0;
    const Eigen::Vector3d p = sim.simulator().truth().position;
    char at[128];
    std::snprintf(at, sizeof at, " at %a %a %a", p.x(), p.y(), p.z());  // every bit
    return j.dump() + at;
  };
  const std::string first = fly(), second = fly();
  EXPECT_NE(first.find("\"success\":true"), std::string::npos) << first;
  EXPECT_EQ(first, second);
}

}  // namespace
}  // namespace uavm
