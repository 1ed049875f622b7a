// attacks_test.cc — Attacks that need no simulator flight: the sandbox's budget escapes
// and long C calls, the REPL's printer, completion and nested reload(), half-open TCP
// peers at the attach socket, and hostile world files. Each would abort, crash or hang
// the engine before issue 10 (the ctest TIMEOUT catches a hang).
#include <gtest/gtest.h>
#include <lua5.4/lua.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "bindings/lua_sandbox.h"
#include "bindings/mission_host.h"
#include "engine/command/mission_command.h"
#include "drivers/sim/world_loader.h"
#include "runtime/engine_loop.h"
#include "runtime/repl_evaluator.h"
#include "runtime/repl_server.h"

namespace uavm {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

// Runs `chunk` as one budgeted call in a fresh mission sandbox; returns the error ("" when
// it returned) and the wall time it took.
struct Outcome {
  std::string error;
  double seconds = 0;
};
Outcome RunChunk(lua::MissionHost& host, const std::string& chunk) {
  lua_State* L = host.sandbox().L();
  Outcome o;
  const auto start = std::chrono::steady_clock::now();
  if (luaL_loadbufferx(L, chunk.data(), chunk.size(), "=attack", "t") != LUA_OK) {
    o.error = lua_tostring(L, -1);
    lua_pop(L, 1);
    return o;
  }
  if (!host.sandbox().Call(0, 0, &o.error) && o.error.empty()) o.error = "?";
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return o;
}

struct Sandboxed {
  explicit Sandboxed(double budget_s = 0.005)
      : host(Write("attack_mission.lua", "return { tick = function(ctx, cmd) cmd:hover() end }"), {},
             lua::SandboxLimits{16u << 20, budget_s}) {}
  lua::MissionHost host;
};

TEST(AttackSandbox, PcallAroundARunawayLoopCannotSwallowTheBudget) {
  Sandboxed s;
  const Outcome o = RunChunk(s.host, "while true do pcall(function() while true do end end) end");
  EXPECT_NE(o.error.find("attack:1: CPU budget of"), std::string::npos) << o.error;
  EXPECT_LT(o.seconds, 5.0);
  // The state works on afterwards, unhooked.
  EXPECT_EQ(RunChunk(s.host, "local n = 0 for i = 1, 1000 do n = n + i end assert(n == 500500)").error, "");
}

TEST(AttackSandbox, XpcallHandlersThatNeverReturnAreSkippedOnceTheBudgetIsSpent) {
  Sandboxed s;
  const Outcome o = RunChunk(s.host, "while true do xpcall(function() while true do end end, function() while true do end end) end");
  EXPECT_NE(o.error.find("CPU budget of"), std::string::npos) << o.error;
  // Ordinary xpcall still calls its handler.
  EXPECT_EQ(RunChunk(s.host, "local ok, m = xpcall(error, function(e) return 'handled ' .. e end, 'x') assert(m == 'handled x')").error, "");
}

TEST(AttackSandbox, FinalizersAreRefused) {
  Sandboxed s;
  const Outcome o = RunChunk(s.host, "setmetatable({}, {__gc = function() while true do end end})");
  EXPECT_NE(o.error.find("attack:1: setmetatable: __gc is not allowed"), std::string::npos) << o.error;
  EXPECT_NE(RunChunk(s.host, "setmetatable({}, {__gc = false})").error, "");
  EXPECT_EQ(RunChunk(s.host, "setmetatable({}, {__index = {}})").error, "");
}

TEST(AttackSandbox, CloseHandlersRunUnderTheBudget) {
  Sandboxed s;
  const Outcome o = RunChunk(s.host, "local x <close> = setmetatable({}, {__close = function() while true do end end}) "
                                     "while true do end");
  EXPECT_NE(o.error.find("CPU budget of"), std::string::npos) << o.error;
  EXPECT_LT(o.seconds, 5.0);
}

// Engine work done for the script (Sandbox::EngineWork: frontier plans) is left out of
// the budget only up to one budget per call: a script planning in a loop is still stopped.
TEST(AttackSandbox, EngineWorkInALoopIsStillStopped) {
  Sandboxed s;
  const Outcome o = RunChunk(s.host,
      "local r = {} for i = 1, 720 do r[i] = 4 + (i % 90) / 90 end "
      "local scan = uavm.Scan { ranges = r, angle_min = -math.pi, angle_increment = 2 * math.pi / #r } "
      "local ex = uavm.Explorer {} "
      "local pose = { x = 0, y = 0, z = 1, yaw = 0 } "
      "ex:update(scan, pose) "
      "while true do ex:next_goal(pose) end");
  EXPECT_NE(o.error.find("CPU budget of"), std::string::npos) << o.error;
  EXPECT_LT(o.seconds, 5.0);
}

TEST(AttackSandbox, LongCCallsAreBoundedBeforeTheyStart) {
  Sandboxed s;
  EXPECT_NE(RunChunk(s.host, "string.find(('a'):rep(60000), '.-b')").error.find("attack:1: string.find: the pattern could take"),
            std::string::npos);
  EXPECT_NE(RunChunk(s.host, "('a'):rep(60000):match('(.-)(.-)b')").error.find("string.match"), std::string::npos);
  const std::string plain = RunChunk(s.host, "local a = ('a'):rep(400000) a:find(('a'):rep(200000) .. 'b', 1, true)").error;
  EXPECT_NE(plain.find("string.find"), std::string::npos) << plain;
  EXPECT_EQ(RunChunk(s.host, "assert(string.rep('', 1 << 62) == '')").error, "");
  EXPECT_NE(RunChunk(s.host, "string.rep('ab', 1 << 40)").error.find("beyond the memory cap"), std::string::npos);
  EXPECT_NE(RunChunk(s.host, "table.move({}, 1, 1 << 50, 2)").error.find("table.move"), std::string::npos);
  EXPECT_NE(RunChunk(s.host, "table.insert(setmetatable({}, {__len = function() return 1 << 60 end}), 1, 0)").error.find("table.insert"),
            std::string::npos);
  EXPECT_NE(RunChunk(s.host, "load(('x = 1 '):rep(300000))").error.find("load: a chunk of"), std::string::npos);
  // Building the table takes a few milliseconds itself: under a budget that leaves it
  // room, so that what stops the script is the sort's bound, not the budget.
  Sandboxed roomy(2.0);
  const std::string sort = RunChunk(roomy.host, "local t = {} for i = 1, 300000 do t[i] = -i end table.sort(t)").error;
  EXPECT_NE(sort.find("table.sort"), std::string::npos) << sort;
  EXPECT_NE(RunChunk(s.host, "os.date(('%c'):rep(1000000))").error.find("os.date: a format of"), std::string::npos);
  // Ordinary use is untouched.
  EXPECT_EQ(RunChunk(s.host, "assert(('key = value'):match('^(%w+)%s*=%s*(%w+)$') == 'key')"
                             "assert(select(2, ('a,b,c'):gsub(',', ';')) == 2)"
                             "local t = {3, 1, 2} table.sort(t) assert(t[1] == 1)"
                             "assert(load('return 1 + 1')() == 2) assert(#os.date('%Y') == 4)"
                             "assert(table.concat({'a', 'b'}, '-') == 'a-b')").error, "");
}

TEST(AttackSandbox, HostileSortComparatorIsStopped) {
  Sandboxed s;
  const Outcome o = RunChunk(s.host, "local t = {} for i = 1, 100 do t[i] = i end "
                                     "table.sort(t, function(a, b) pcall(function() while true do end end) return a < b end)");
  EXPECT_NE(o.error.find("CPU budget of"), std::string::npos) << o.error;
}

TEST(AttackSandbox, NestedCallsRunUnderTheOuterBudget) {
  Sandboxed s;
  lua::Sandbox& sb = s.host.sandbox();
  lua_State* L = sb.L();
  // A C function that makes a nested budgeted call (as the REPL's reload() does).
  lua_pushlightuserdata(L, &sb);
  lua_pushcclosure(L, [](lua_State* L) -> int {
    auto* sb = static_cast<lua::Sandbox*>(lua_touserdata(L, lua_upvalueindex(1)));
    std::string error;
    luaL_loadstring(L, "return 1");
    sb->Call(0, 0, &error);
    return 0;
  }, 1);
  lua_setglobal(L, "nested");
  const Outcome o = RunChunk(s.host, "nested() while true do end");
  EXPECT_NE(o.error.find("CPU budget of"), std::string::npos) << o.error;
  EXPECT_LT(o.seconds, 5.0);
}

TEST(AttackSandbox, SharedAndEngineMetatablesAreLocked) {
  Sandboxed s;
  EXPECT_EQ(RunChunk(s.host, "assert(getmetatable('') == 'string')").error, "");
  EXPECT_NE(RunChunk(s.host, "setmetatable(uavm.Scan{ranges = {1}, angle_min = 0, angle_increment = 1}, {})").error, "");
  EXPECT_EQ(RunChunk(s.host, "assert(getmetatable(uavm.Scan{ranges = {1}, angle_min = 0, angle_increment = 1}) == 'uavm.Scan')").error, "");
  EXPECT_EQ(RunChunk(s.host, "assert(getmetatable(uavm.WallFollower{}) == 'uavm.WallFollower')").error, "");
}

TEST(AttackSandbox, EngineObjectsCountAgainstTheMemoryCap) {
  Sandboxed s(2.0);  // 16 MB, and CPU enough to reach them on a busy machine
  const Outcome o = RunChunk(s.host, "local r = {} for i = 1, 2000 do r[i] = 1 end keep = {} "
                                     "for i = 1, 1e6 do keep[i] = uavm.Scan{ranges = r, angle_min = 0, angle_increment = 1} end");
  EXPECT_NE(o.error.find("memory cap reached (16777216 bytes): a uavm.Scan's beams"), std::string::npos) << o.error;
  EXPECT_LE(s.host.sandbox().memory_used(), 16u << 20);
  // Freed objects give their charge back.
  EXPECT_EQ(RunChunk(s.host, "keep = nil").error, "");
  lua_gc(s.host.sandbox().L(), LUA_GCCOLLECT);
  EXPECT_LT(s.host.sandbox().memory_used(), 4u << 20);
  EXPECT_EQ(RunChunk(s.host, "uavm.Scan{ranges = {1, 2}, angle_min = 0, angle_increment = 1}").error, "");
}

TEST(AttackHost, AFailingMissionIsAbandonedAndAHotReloadBringsItBack) {
  const std::string path = Write("attack_failing.lua", "return { tick = function(ctx, cmd) error('broken') end }");
  lua::MissionHost host(path);
  lua::MissionInput in;
  std::string error;
  ASSERT_TRUE(host.Load({}, in, &error)) << error;
  for (int i = 0; i < 250; ++i) {
    in.t = 0.02 * i;
    EXPECT_EQ(host.Tick(in).kind, MissionCommand::Kind::kHover);  // the failsafe hover, in the failing tick
  }
  EXPECT_TRUE(host.abandoned());
  EXPECT_NE(host.last_error().find("mission abandoned after 250 failed ticks in a row"), std::string::npos);
  EXPECT_EQ(host.Tick(in).kind, MissionCommand::Kind::kHover);
  EXPECT_EQ(host.errors(), 250);  // no longer called
  Write("attack_failing.lua", "return { tick = function(ctx, cmd) cmd:line({x = 1, y = 0, z = 1}) end } -- fixed");
  ASSERT_TRUE(host.CheckReload(in)) << host.last_error();
  EXPECT_FALSE(host.abandoned());
  EXPECT_EQ(host.Tick(in).kind, MissionCommand::Kind::kTrajectory);
}

TEST(AttackHost, MetatablesOnCtxNeverRunOnTheHostsWrites) {
  const std::string path = Write("attack_ctx.lua", R"(
    local M = {}
    function M.tick(ctx, cmd)
      if not getmetatable(ctx) then
        ctx.pose, ctx.windows, ctx.best = nil, nil, nil
        setmetatable(ctx, {__index = function() while true do end end, __newindex = function() error('written') end})
      end
      cmd:hover()
    end
    return M)");
  lua::MissionHost host(path);
  lua::MissionInput in;
  std::string error;
  ASSERT_TRUE(host.Load({}, in, &error)) << error;
  for (int i = 0; i < 5; ++i) host.Tick(in);
  EXPECT_EQ(host.errors(), 0) << host.last_error();
}

TEST(AttackHost, LogLinesAreBoundedAndDropsCounted) {
  const std::string path = Write("attack_log.lua", R"(
    local line = ("x"):rep(100000)
    return { tick = function(ctx, cmd) for i = 1, 3000 do cmd:log(line) end cmd:hover() end })");
  lua::MissionHost host(path, {}, lua::SandboxLimits{64u << 20, 1.0});
  lua::MissionInput in;
  std::string error;
  ASSERT_TRUE(host.Load({}, in, &error)) << error;
  for (int i = 0; i < 5; ++i) host.Tick(in);
  EXPECT_EQ(host.errors(), 0) << host.last_error();
  ASSERT_EQ(host.log().size(), 10000u);
  EXPECT_LT(host.log().front().size(), 1100u);
  EXPECT_NE(host.log().front().find("bytes cut"), std::string::npos);
  EXPECT_EQ(host.log_dropped(), 5u * 3000u - 9999u);
  EXPECT_NE(host.log().back().find(std::to_string(host.log_dropped()) + " more lines dropped"), std::string::npos);
}

// --- the REPL --------------------------------------------------------------------------

struct Repl {
  Repl() {
    runtime::EngineLoopConfig c;
    c.mission = Write("attack_repl_mission.lua", "local M = {} function M.tick(ctx, cmd) cmd:hover() end return M");
    loop = std::make_unique<runtime::EngineLoop>(c);
    runtime::TickInput u;
    u.pose.position = {1, 2, 3};
    std::string error;
    EXPECT_TRUE(loop->Start(u, &error)) << error;
    loop->Tick(u);
    repl = std::make_unique<runtime::ReplEvaluator>(loop.get());
  }
  std::unique_ptr<runtime::EngineLoop> loop;
  std::unique_ptr<runtime::ReplEvaluator> repl;
};

TEST(AttackRepl, PrintingAHostileValueIsAnError) {
  Repl r;
  auto e = r.repl->Evaluate("setmetatable({}, {__tostring = function() error('tostring raised') end})");
  EXPECT_EQ(e.status, runtime::ReplResult::Status::kError);
  EXPECT_NE(e.output.find("tostring raised"), std::string::npos) << e.output;
  e = r.repl->Evaluate("setmetatable({}, {__name = 'x', __tostring = function() while true do end end})");
  EXPECT_EQ(e.status, runtime::ReplResult::Status::kError);
  EXPECT_NE(e.output.find("CPU budget"), std::string::npos) << e.output;
  e = r.repl->Evaluate("print(setmetatable({}, {__tostring = function() while true do end end}))");
  EXPECT_EQ(e.status, runtime::ReplResult::Status::kError);
  EXPECT_EQ(r.repl->Evaluate("1 + 1").output, "2\n");  // the prompt works on
}

TEST(AttackRepl, CompletionRunsNoScriptCode) {
  Repl r;
  r.repl->Evaluate("setmetatable(mission, {__index = function() while true do end end})");
  r.repl->Evaluate("string.hostile = setmetatable({}, {__index = function() error('ran') end})");
  const auto a = r.repl->Complete("mission.ti");
  EXPECT_NE(std::find(a.begin(), a.end(), "mission.tick"), a.end());
  EXPECT_TRUE(r.repl->Complete("string.hostile.x.").empty());
  EXPECT_FALSE(r.repl->Complete("str").empty());
}

TEST(AttackRepl, ReloadDoesNotDisarmTheBudget) {
  Repl r;
  const auto start = std::chrono::steady_clock::now();
  const auto e = r.repl->Evaluate("reload() while true do end");
  EXPECT_EQ(e.status, runtime::ReplResult::Status::kError);
  EXPECT_NE(e.output.find("CPU budget"), std::string::npos) << e.output;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

TEST(AttackReplServer, HalfOpenPeersDoNotLockTheOperatorOut) {
  Repl r;
  runtime::ReplServer server;
  runtime::ReplListenOptions o;
  o.tcp_address = "127.0.0.1:0";
  o.token = "0123456789abcdef-token";
  std::string error;
  ASSERT_TRUE(server.Listen(o, &error)) << error;
  const int port = std::stoi(server.address().substr(server.address().rfind(':') + 1));
  auto connect_tcp = [&] {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    EXPECT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    return fd;
  };
  std::vector<int> silent;
  for (int i = 0; i < 20; ++i) silent.push_back(connect_tcp());  // more than max_clients and the pending limit
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto op_start = std::chrono::steady_clock::now();
  const int op = connect_tcp();
  std::string frames;
  runtime::EncodeFrame('A', o.token, &frames);
  runtime::EncodeFrame('E', "6 * 7", &frames);
  ASSERT_EQ(write(op, frames.data(), frames.size()), static_cast<ssize_t>(frames.size()));
  std::string in;
  std::optional<runtime::ReplFrame> reply;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!reply && std::chrono::steady_clock::now() < until) {
    server.Serve(r.repl.get(), 0.005);
    char buf[256];
    const ssize_t n = recv(op, buf, sizeof buf, MSG_DONTWAIT);
    if (n > 0) in.append(buf, static_cast<std::size_t>(n));
    bool bad = false;
    reply = runtime::DecodeFrame(&in, 1 << 20, &bad);
    if (!reply) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(reply);
  std::printf("operator answered after %.3f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - op_start).count());
  EXPECT_EQ(reply->kind, 'O');
  EXPECT_EQ(reply->payload, "42\n");
  // The silent peers are closed once their 2 s are up.
  std::this_thread::sleep_for(std::chrono::milliseconds(2600));
  for (const int fd : silent) {
    char buf[256];
    ssize_t n = 0, total = 0;
    while ((n = recv(fd, buf, sizeof buf, MSG_DONTWAIT)) > 0) total += n;
    EXPECT_EQ(n, 0) << "a silent peer is still connected";
    close(fd);
  }
  close(op);
}

// --- world files -------------------------------------------------------------------------

std::string WorldError(const std::string& source) {
  try {
    sim::LoadWorldString(source, "attack_world.lua");
  } catch (const sim::WorldError& e) {
    return e.what();
  }
  return "";
}

TEST(AttackWorld, BudgetEscapesAndFinalizersAreNotOffered) {
  EXPECT_NE(WorldError("while true do pcall(function() while true do end end) end").find("attack_world.lua:1:"), std::string::npos);
  EXPECT_NE(WorldError("setmetatable({}, {__gc = function() while true do end end}) return {}").find("attack_world.lua:1:"),
            std::string::npos);
  EXPECT_NE(WorldError("string.find(('a'):rep(60000), '.-b') return {}").find("attack_world.lua:1:"), std::string::npos);
  EXPECT_NE(WorldError("table.move({}, 1, 1 << 50, 2) return {}").find("attack_world.lua:1:"), std::string::npos);
}

TEST(AttackWorld, MemoryIsCapped) {
  const std::string e = WorldError("local t = {} for i = 1, 1e9 do t[i] = {i, i, i} end return {}");
  EXPECT_NE(e.find("not enough memory"), std::string::npos) << e;
}

// Found by uavm_fuzz_mission_host (branch fuzz, docs/fuzzing.md): a refused uavm.Scan{}
// (a beam that is not a number, or angle_increment <= 0) had charged its beams to the
// script's memory budget and leaked them (a Lua error skipped the C++ destructors), so that
// refused scans in a pcall loop used up the cap for good.
TEST(AttackSandbox, RefusedScansChargeAndLeakNothing) {
  Sandboxed s(10.0);  // 16 MB; 3000 refused scans of 1000 beams would have charged 24 MB
  const Outcome o = RunChunk(s.host, R"(
    local beams = {} for i = 1, 1000 do beams[i] = 1.0 end
    local bad = {} for i = 1, 999 do bad[i] = 1.0 end bad[1000] = 'x'
    for i = 1, 1500 do
      assert(not pcall(uavm.Scan, {ranges = bad, angle_min = 0, angle_increment = 0.01}))
      assert(not pcall(uavm.Scan, {ranges = beams, angle_min = 0, angle_increment = 0}))
      assert(not pcall(uavm.Scan, {ranges = beams, angle_increment = 0.01, colour = 'red'}))
    end
    local ok, err = pcall(uavm.Scan, {ranges = beams, angle_min = 0, angle_increment = 0.01})
    assert(ok, err))");
  EXPECT_EQ(o.error, "");
}

}  // namespace
}  // namespace uavm
