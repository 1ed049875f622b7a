// fuzz_regressions_lua_test.cc — Leaks in the Lua layer the long fuzz runs found
// (docs/fuzzing.md, "Long runs to 10^6"), each as the mission that reached it. Lua errors
// are longjmps (Debian's liblua5.4 is C): a C++ object alive in a C function's frame when
// it raises is never destroyed. LeakSanitizer reports it; in a build without sanitizers
// the test sees the heap grow.
#include <malloc.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "bindings/mission_host.h"

namespace uavm {
namespace {

std::string WriteMission(const std::string& name, const std::string& source) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << source;
  return path;
}

std::size_t HeapInUse() { return mallinfo2().uordblks; }

// uavm_fuzz_mission_host, after 51 111 executions: cmd:line with an unknown option whose
// name is longer than a short string copied the name into a std::string before raising
// "unknown option": 75 bytes lost per refused call, for good.
TEST(FuzzRegressionsLua, RefusedLineOptionsLeakNothing) {
  const std::string mission = WriteMission("refused_line_options.lua", R"(
    local M = {}
    local key = string.rep('l', 300)
    function M.tick(ctx, cmd)
      for i = 1, 20000 do
        local ok, err = pcall(cmd.line, cmd, {x = 1, y = 0, z = 1.5}, {[key] = 0.5})
        assert(not ok and err:find('unknown option', 1, true), err)
      end
      cmd:hover()
    end
    return M)");
  lua::MissionHost host(mission, {}, lua::SandboxLimits{16u << 20, 20.0});
  lua::MissionInput in;
  in.pose.position = {0, 0, 1.5};
  std::string error;
  ASSERT_TRUE(host.Load({}, in, &error)) << error;
  host.Tick(in);  // the allocator's own first growth
  ASSERT_EQ(host.errors(), 0) << host.last_error();
  const std::size_t before = HeapInUse();
  for (int i = 0; i < 3; ++i) host.Tick(in);
  EXPECT_EQ(host.errors(), 0) << host.last_error();
  // 60 000 refused calls leaked 60 000 copies of 300 bytes (18 MB) before the fix.
  EXPECT_LT(HeapInUse(), before + (4u << 20)) << "heap grew by " << (HeapInUse() - before) << " bytes";
}

}  // namespace
}  // namespace uavm
