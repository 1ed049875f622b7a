// mission_host_fuzz.cc — libFuzzer: any bytes as a mission's Lua source, loaded by a
// MissionHost (8 MB memory cap, 2 ms CPU budget per call) and ticked a few times with a
// context that has an estimate, a-priori windows and a scan. Lua errors, refused binary
// chunks, spent budgets and the memory cap are all fine outcomes; an abort, a sanitizer
// report, a hang past -timeout or a command that is not a hover after a failed tick is a
// bug. The file is written to a scratch path of this process (MissionHost loads missions
// from files, as the engine does), in memory where possible.
#include <unistd.h>

#include <cstddef>
#include <cstdlib>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "bindings/mission_host.h"
#include "tests/fuzz/fuzz_input.h"

namespace {

// In memory (/dev/shm) when there is one: rewriting a file on ext4 (truncate, write,
// close) makes the kernel flush it to disk on close, and the target then spent nearly all
// of its time waiting for the disk (17 executions/s, a few % of one core busy).
const std::string& ScratchPath() {
  static const std::string path = [] {
    const char* dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    return std::string(dir) + "/uavm_fuzz_mission_" + std::to_string(getpid()) + ".lua";
  }();
  static const bool removed_at_exit = [] { return std::atexit([] { unlink(path.c_str()); }) == 0; }();
  (void)removed_at_exit;
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace uavm;
  using uavm::fuzz::Check;
  {
    std::ofstream f(ScratchPath(), std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  static const std::vector<AprioriWindow> apriori = {{1.2, 1.0, 1.5}};
  static const std::vector<WindowEstimate> windows = [] {
    WindowEstimate e;
    e.id = 3;
    e.x << 5, 0, 1.5, 0, 1.2, 1.0;
    e.safe = true;
    return std::vector<WindowEstimate>{e};
  }();
  static const PreparedScan scan = [] {
    LaserScan s;
    s.angle_min = -3.14;
    s.angle_increment = 0.01;
    s.ranges.assign(600, 4.0);
    PreparedScan p;
    BeamDefects d;
    PrepareScan(s, ScanLimits{}, &p, &d);
    return p;
  }();

  lua::MissionHost host(ScratchPath(), {}, lua::SandboxLimits{8u << 20, 0.002});
  lua::MissionInput in;
  in.pose.position = {0, 0, 1.5};
  in.windows = &windows;
  in.best_id = 3;
  in.altitude = 1.5;
  in.range_down = 1.5;
  in.apriori = &apriori;
  in.scan = &scan;
  std::string error;
  if (!host.Load({{"speed", "0.5"}, {"name", "fuzz"}}, in, &error)) return 0;
  for (int i = 0; i < 4; ++i) {
    in.t = 0.02 * i;
    in.scan_seq = static_cast<std::uint64_t>(i / 2 + 1);
    in.inside = i >= 2;
    const int errors_before = host.errors();
    const MissionCommand& cmd = host.Tick(in);
    if (host.errors() > errors_before) Check(cmd.kind == MissionCommand::Kind::kHover);
  }
  host.StateName();
  return 0;
}
