// world_loader_fuzz.cc — libFuzzer: any bytes as a world file. Loaded or refused with a
// WorldError; what loads builds its scene and answers a few ray casts. Anything else (an
// abort, a sanitizer report, a hang past -timeout, memory past -rss_limit_mb) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "drivers/sim/scene.h"
#include "drivers/sim/world_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string source(reinterpret_cast<const char*>(data), size);
  try {
    const uavm::sim::World world = uavm::sim::LoadWorldString(source, "fuzz.lua");
    const uavm::sim::Scene scene(world);
    uavm::sim::SceneHit hit;
    const Eigen::Vector3d origin = world.start.position;
    for (const Eigen::Vector3d& dir : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(0, 0, 1)}) {
      if (scene.Cast(origin, dir, 100.0, &hit)) scene.Sunlit(origin, dir, hit);
      scene.Smoke(origin, dir, 100.0);
    }
    scene.Clearance(origin, Eigen::Vector3d(0.4, 0.4, 0.2), world.start.yaw, 5.0);
  } catch (const uavm::sim::WorldError&) {
  }
  return 0;
}
