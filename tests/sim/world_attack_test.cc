// world_attack_test.cc — Issue 10, cause 8 (and the UAV model of cause 5): absurd but
// finite values in a world are refused by key path; whatever loads builds a scene of
// bounded size; the UAV model survives any reference and step.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "drivers/sim/scene.h"
#include "drivers/sim/uav_model.h"
#include "drivers/sim/world.h"
#include "drivers/sim/world_loader.h"

namespace uavm::sim {
namespace {

// A world as a template: every number is a slot %0, %1, ... with its usual value.
struct WorldTemplate {
  std::string text;
  std::vector<std::string> values;
  std::string With(int slot, const std::string& v) const {
    std::string out;
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '%') {
        std::size_t j = i + 1;
        int k = 0;
        while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) k = 10 * k + (text[j++] - '0');
        out += k == slot ? v : values[static_cast<std::size_t>(k)];
        i = j - 1;
      } else {
        out += text[i];
      }
    }
    return out;
  }
};

WorldTemplate Hut() {
  WorldTemplate t;
  t.text = R"(return {
  ground = { z = %0 },
  bounds = { min = { %1, -30, -1 }, max = { 30, %2, 15 } },
  walls = {
    { center = { %3, -1.5, 1 }, size = { %4, 0.05, %5 }, yaw = %6,
      openings = { { name = "entrance", offset = %7, z = %8, width = %9, height = %10 } } },
    { center = { 0, 1.5, 1 }, size = { 2.5, 0.05, 2 }, yaw = 3.14 },
  },
  ceilings = { { center = { 0, %11, 2.02 }, size = { %12, 3, 0.05 } } },
  obstacles = { { center = { %13, 5, 0.5 }, size = { 1, %14, 1 } } },
  smoke = { { center = { 0, 0, 1 }, size = { 2, 2, 2 }, density = %15 } },
  start = { position = { -6, %16, 1 }, yaw = %17 },
  apriori_windows = { { width = %18, height = 2, altitude = %19 } },
})";
  t.values = {"0", "-30", "30", "0", "2.5", "2", "0", "0", "1", "2", "2", "0", "2.5", "4", "1", "0.5", "-9", "1.5",
              "2", "1"};
  return t;
}

TEST(WorldAttack, TheTemplateLoads) {
  const WorldTemplate t = Hut();
  const World w = LoadWorldString(t.With(-1, ""), "hut.lua");
  Scene scene(w);
  EXPECT_EQ(w.walls.size(), 2u);
}

TEST(WorldAttack, AbsurdFiniteValuesAreRefusedByKeyPath) {
  const WorldTemplate t = Hut();
  const std::vector<std::pair<int, std::string>> key = {
      {0, "ground.z"},          {1, "bounds.min[1]"},       {2, "bounds.max[2]"},
      {3, "walls[1].center[1]"}, {4, "walls[1].size[1]"},   {5, "walls[1].size[3]"},
      {6, "walls[1].yaw"},      {7, "walls[1].openings[1].offset"}, {8, "walls[1].openings[1].z"},
      {9, "walls[1].openings[1].width"}, {10, "walls[1].openings[1].height"}, {11, "ceilings[1].center[2]"},
      {12, "ceilings[1].size[1]"}, {13, "obstacles[1].center[1]"}, {14, "obstacles[1].size[2]"},
      {15, "smoke[1].density"},  {16, "start.position[2]"}, {17, "start.yaw"},
      {18, "apriori_windows[1].width"}, {19, "apriori_windows[1].altitude"}};
  for (const char* bad : {"1e9", "2^31", "-1e9", "-2^31", "1e300"}) {
    for (const auto& [slot, path] : key) {
      const std::string source = t.With(slot, bad);
      try {
        const World w = LoadWorldString(source, "mutated.lua");
        ADD_FAILURE() << path << " = " << bad << " was accepted (" << w.walls.size() << " walls)";
      } catch (const WorldError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("mutated.lua: " + path + ":"), std::string::npos) << what;
        EXPECT_NE(what.find("expected a number in"), std::string::npos) << what;
      }
    }
  }
  // The message names the range and the unit.
  try {
    LoadWorldString(t.With(4, "1e9"), "w.lua");
    FAIL();
  } catch (const WorldError& e) {
    EXPECT_EQ(std::string(e.what()), "w.lua: walls[1].size[1]: expected a number in (0, 1000] m, got 1e+09");
  }
}

TEST(WorldAttack, CountsAreBounded) {
  try {
    LoadWorldString("local o = {} for i = 1, 30000 do o[i] = { center = {0, 0, 0}, size = {1, 1, 1} } end\n"
                    "return { obstacles = o, start = { position = {0, 0, 1} } }",
                    "many.lua");
    FAIL() << "30000 obstacles accepted";
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("many.lua: obstacles: 30000 entries is more than 20000"), std::string::npos)
        << e.what();
  }
}

TEST(WorldAttack, AWorldFileCannotExhaustMemory) {
  try {
    LoadWorldString("local t = {} for i = 1, 1e9 do t[i] = ('x'):rep(1000) .. i end return t", "bomb.lua");
    FAIL();
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("memory"), std::string::npos) << e.what();
  }
}

TEST(WorldAttack, MetamethodsOnTheReturnedTableRunNothing) {
  // Raw reads: the raising __index is never called; the missing start is reported.
  try {
    LoadWorldString("return setmetatable({}, { __index = function() error('boom') end })", "meta.lua");
    FAIL();
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("meta.lua: start: missing"), std::string::npos) << e.what();
  }
  // An endless __index does not hang the loader either.
  EXPECT_THROW(LoadWorldString("return setmetatable({}, { __index = function() while true do end end })", "loop.lua"),
               WorldError);
}

// The largest valid-looking worlds: boxes at the corners of the coordinate range and as
// big as allowed. The scene's structures stay bounded (the roof grid coarsens).
TEST(WorldAttack, ExtremeButValidWorldsBuildABoundedScene) {
  std::ostringstream src;
  src << "local o = {}\n"
         "for i = 1, 400 do o[i] = { center = { (i % 2 == 0) and 9999 or -9999, (i % 3 == 0) and 9999 or -9999, 0 },"
         " size = {1000, 1000, 1000} } end\n"
         "return { obstacles = o, start = { position = {0, 0, 1} } }";
  const World w = LoadWorldString(src.str(), "big.lua");
  Scene scene(w);
  SceneHit hit;
  EXPECT_TRUE(scene.Cast(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 1, 0).normalized(), 1e5, &hit));
}

// Random mutations of the template: every result loads (and builds its scene) or is
// refused with a WorldError; nothing else escapes.
TEST(WorldAttack, MutatedWorldsLoadOrAreRefused) {
  const WorldTemplate t = Hut();
  std::mt19937 rng(8);
  const std::vector<std::string> values = {"0",    "-0.0", "1e-300", "1e9",   "2^31", "-2^31", "1e4",   "-1e4",
                                           "1000", "999.9", "0/0",   "1/0",   "-1/0", "'x'",   "{}",    "true",
                                           "nil",  "2^53", "3.5",   "-1000", "0.001", "50",    "100.5", "math.pi * 30"};
  int loaded = 0, refused = 0;
  for (int trial = 0; trial < 600; ++trial) {
    std::string source = t.text;
    WorldTemplate m = t;
    for (int k = 0; k < 3; ++k) m.values[rng() % m.values.size()] = values[rng() % values.size()];
    source = m.With(-1, "");
    try {
      const World w = LoadWorldString(source, "m.lua");
      Scene scene(w);
      ++loaded;
    } catch (const WorldError&) {
      ++refused;
    }
  }
  EXPECT_EQ(loaded + refused, 600);
  EXPECT_GT(loaded, 0);
  EXPECT_GT(refused, 0);
}

TEST(UavModelAttack, TinyHugeAndNotFiniteStepsAndReferences) {
  UavModel uav;
  uav.Reset(Eigen::Vector3d(0, 0, 1), 0);
  for (double dt : {1e-300, 1e-12, 1e300, std::numeric_limits<double>::infinity(), std::nan(""), -1.0}) {
    TrajectoryReference ref;
    ref.dt = dt;
    ref.Push({0, 0, 1, 0});
    ref.Push({1, 0, 1, 0});
    ref.Push({2, 0, 1, 0});
    uav.SetReference(ref, 0.0);
    for (double t : {0.0, 0.02, 1.0, 1e9, 1e300}) uav.Step(t, 0.02, uav.state().position, uav.state().yaw, Eigen::Vector3d::Zero());
    EXPECT_TRUE(uav.state().position.allFinite()) << dt;
  }
  // Steps of no time, of no number and of years: no state that is not finite.
  for (double step : {0.0, -1.0, 1e-300, 1e300, std::nan(""), std::numeric_limits<double>::infinity()})
    uav.Step(1.0, step, uav.state().position, uav.state().yaw, Eigen::Vector3d::Zero());
  EXPECT_TRUE(uav.state().position.allFinite());
  EXPECT_TRUE(uav.state().velocity.allFinite());
  // A valid reference still flies after all that.
  TrajectoryReference ref;
  ref.dt = 0.2;
  ref.Push({0, 0, 1, 0});
  ref.Push({0.1, 0, 1, 0});
  uav.SetReference(ref, 2.0);
  Eigen::Vector3d p, v;
  double h = 0;
  uav.Desired(2.1, &p, &v, &h);
  EXPECT_NEAR(p.x(), 0.05, 1e-9);
}

}  // namespace
}  // namespace uavm::sim
