// mission_host_test.cc — The Lua host: sandbox, failure isolation, hot reload.
#include "bindings/mission_host.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <lua5.4/lua.hpp>

#include <fstream>
#include <sys/stat.h>
#include <utime.h>

namespace uavm::lua {
namespace {

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

// Rewrites a file and moves its modification time on, so that a reload sees a change
// even within the file system's time resolution.
void Rewrite(const std::string& path, const std::string& text, int bump_s) {
  std::ofstream(path) << text;
  struct stat st;
  stat(path.c_str(), &st);
  utimbuf t{st.st_atime, st.st_mtime + bump_s};
  utime(path.c_str(), &t);
}

MissionInput Input(double t) {
  MissionInput in;
  in.t = t;
  in.pose.position = {1.0, 2.0, 3.0};
  return in;
}

const char* kV1 = R"(
local M = { count = 0 }
function M.tick(ctx, cmd) M.count = M.count + 1; cmd:log("v1 " .. M.count); cmd:hover() end
return M
)";

TEST(MissionHost, HotReloadCarriesStateAndRefusesBrokenEdits) {
  const std::string path = Write("reload_mission.lua", kV1);
  MissionHost host(path);
  std::string error;
  ASSERT_TRUE(host.Load({}, Input(0), &error)) << error;
  for (int i = 1; i <= 3; ++i) host.Tick(Input(0.02 * i));
  EXPECT_EQ(host.log().back().substr(11), "v1 3");
  EXPECT_FALSE(host.CheckReload(Input(0.08)));  // unchanged: nothing to do

  // A new version: its data starts where the old one's was.
  Rewrite(path, R"(
local M = { count = 0 }
function M.tick(ctx, cmd) M.count = M.count + 10; cmd:log("v2 " .. M.count); cmd:hover() end
return M
)", 1);
  ASSERT_TRUE(host.CheckReload(Input(0.1)));
  host.Tick(Input(0.1));
  EXPECT_EQ(host.log().back().substr(11), "v2 13");

  // A broken edit: refused with file:line, the running version keeps flying.
  Rewrite(path, "local M = {}\nfunction M.tick(ctx, cmd)\n  this is not lua\nend\nreturn M\n", 2);
  EXPECT_FALSE(host.CheckReload(Input(0.12)));
  EXPECT_NE(host.last_error().find("reload_mission.lua:3:"), std::string::npos) << host.last_error();
  host.Tick(Input(0.14));
  EXPECT_EQ(host.log().back().substr(11), "v2 23");

  // A version whose init fails is refused too.
  Rewrite(path, "local M = {}\nfunction M.init() error('no') end\nfunction M.tick() end\nreturn M\n", 3);
  EXPECT_FALSE(host.CheckReload(Input(0.16)));
  host.Tick(Input(0.18));
  EXPECT_EQ(host.log().back().substr(11), "v2 33");

  // on_reload decides what carries over when the shape changed.
  Rewrite(path, R"(
local M = { total = 0 }
function M.on_reload(old, ctx) M.total = old.count * 100 end
function M.tick(ctx, cmd) M.total = M.total + 1; cmd:log("v3 " .. M.total); cmd:hover() end
return M
)", 4);
  ASSERT_TRUE(host.CheckReload(Input(0.2)));
  host.Tick(Input(0.22));
  EXPECT_EQ(host.log().back().substr(11), "v3 3301");
  EXPECT_EQ(host.reloads(), 2);
}

TEST(MissionHost, ErrorsHoverAndTheHostKeepsTicking) {
  const std::string path = Write("failing.lua", R"(
local M = {}
function M.tick(ctx, cmd)
  cmd:line({ x = 1, y = 2, z = 3 })
  if ctx.t > 0.05 then error("boom") end
end
return M
)");
  MissionHost host(path);
  std::string error;
  ASSERT_TRUE(host.Load({}, Input(0), &error)) << error;
  EXPECT_EQ(host.Tick(Input(0.02)).kind, MissionCommand::Kind::kTrajectory);
  const MissionCommand& c = host.Tick(Input(0.06));
  EXPECT_EQ(c.kind, MissionCommand::Kind::kHover);  // in the same tick
  EXPECT_NE(host.last_error().find("failing.lua:5: boom"), std::string::npos) << host.last_error();
  EXPECT_NE(host.last_error().find("stack traceback"), std::string::npos);
  EXPECT_EQ(host.errors(), 1);
  host.Tick(Input(0.08));
  EXPECT_EQ(host.errors(), 2);
}

TEST(MissionHost, SandboxHasNoWayOut) {
  const std::string path = Write("escape.lua", R"(
local M = {}
function M.init(ctx, params)
  M.io = io == nil
  M.execute = os.execute == nil
  M.dofile = dofile == nil
  M.binary = not pcall(load, string.dump(function() end))  or select(1, load(string.dump(function() end))) == nil
  M.require_outside = not pcall(require, "etc.passwd")
  M.clock = type(os.clock()) == "number"
end
function M.tick(ctx, cmd)
  assert(M.io and M.execute and M.dofile and M.binary and M.require_outside and M.clock, "sandbox leak")
  cmd:hover()
end
return M
)");
  MissionHost host(path);
  std::string error;
  ASSERT_TRUE(host.Load({}, Input(0), &error)) << error;
  host.Tick(Input(0.02));
  EXPECT_EQ(host.errors(), 0) << host.last_error();
}

TEST(MissionHost, BadMissionFilesAreRefusedWithTheReason) {
  std::string error;
  MissionHost missing("/nonexistent/m.lua");
  EXPECT_FALSE(missing.Load({}, Input(0), &error));
  EXPECT_NE(error.find("/nonexistent/m.lua"), std::string::npos) << error;
  MissionHost no_tick(Write("no_tick.lua", "return {}"));
  EXPECT_FALSE(no_tick.Load({}, Input(0), &error));
  EXPECT_NE(error.find("no tick(ctx, cmd) function"), std::string::npos) << error;
  MissionHost not_table(Write("not_table.lua", "return 3"));
  EXPECT_FALSE(not_table.Load({}, Input(0), &error));
  EXPECT_NE(error.find("must return a table"), std::string::npos) << error;
}

TEST(MissionHost, WrongArgumentsReadLikeLua) {
  const std::string path = Write("badargs.lua", R"(
local M = {}
function M.tick(ctx, cmd) cmd:line({ x = 1, y = 2 }, { speed = 1 }) end
return M
)");
  MissionHost host(path);
  std::string error;
  ASSERT_TRUE(host.Load({}, Input(0), &error)) << error;
  host.Tick(Input(0.02));
  EXPECT_NE(host.last_error().find("bad argument #1 to 'line' (goal.z must be a number)"), std::string::npos)
      << host.last_error();
  const std::string path2 = Write("badopt.lua", R"(
local M = {}
function M.tick(ctx, cmd) cmd:line({ x = 1, y = 2, z = 3 }, { sped = 1 }) end
return M
)");
  MissionHost host2(path2);
  ASSERT_TRUE(host2.Load({}, Input(0), &error)) << error;
  host2.Tick(Input(0.02));
  EXPECT_NE(host2.last_error().find("unknown option 'sped'"), std::string::npos) << host2.last_error();
}

}  // namespace
}  // namespace uavm::lua
