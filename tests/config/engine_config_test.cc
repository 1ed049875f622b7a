// engine_config_test.cc — The engine configuration file: strict reading with the key path in
// every error, the default file, the round trip of the effective configuration, and every
// described field reaching the runtime's structs.
#include <gtest/gtest.h>

#include <lua5.4/lua.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include "bindings/engine_config.h"
#include "bindings/mission_host.h"
#include "programs/engine_config_apply.h"
#include "runtime/engine_loop.h"
#include "runtime/engine_runner.h"
#include "tests/support/read_file.h"

namespace uavm {
namespace {

using lua::ConfigGroup;
using lua::EngineConfig;

std::string LoadError(const std::string& source) {
  EngineConfig c;
  std::string error;
  EXPECT_FALSE(lua::LoadEngineConfigString(source, "cfg.lua", &c, &error)) << source;
  return error;
}

EngineConfig Load(const std::string& source) {
  EngineConfig c;
  std::string error;
  EXPECT_TRUE(lua::LoadEngineConfigString(source, "cfg.lua", &c, &error)) << error;
  return c;
}

TEST(EngineConfig, ErrorsNameTheFileAndTheKeyPath) {
  EXPECT_EQ(LoadError("return { pipeline = { lidar = { d_thr_sef = -1 } } }"),
            "cfg.lua: pipeline.lidar.d_thr_sef: expected a number in (0, 5] m, got -1");
  EXPECT_EQ(LoadError("return { pipeline = { lidr = {} } }"),
            "cfg.lua: pipeline.lidr: unknown key (known here: lidar, depth, estimator, dark_gaps, altitude, opening)");
  EXPECT_EQ(LoadError("return { pipline = {} }"),
            "cfg.lua: pipline: unknown key (known here: mode, apriori, pipeline, bumper, limits, wall_follow, runner)");
  EXPECT_EQ(LoadError("return { pipeline = { lidar = { d_thr_sf = 0.2 } } }").rfind(
                "cfg.lua: pipeline.lidar.d_thr_sf: unknown key (known here: d_thr_sef, sub_beam_edges, ", 0),
            0u);
  EXPECT_EQ(LoadError("return { bumper = { radius = 'big' } }"),
            "cfg.lua: bumper.radius: expected a number in [0, 10] m, got 'big'");
  EXPECT_EQ(LoadError("return { bumper = { enabled = 1 } }"), "cfg.lua: bumper.enabled: expected a boolean, got 1");
  EXPECT_EQ(LoadError("return { pipeline = { estimator = { q = {1, 2} } } }"),
            "cfg.lua: pipeline.estimator.q: expected a list of 6 numbers in (0, 100] m², rad², got a list of 2");
  EXPECT_EQ(LoadError("return { pipeline = { estimator = { q = {1, 1, 1, -1, 1, 1} } } }"),
            "cfg.lua: pipeline.estimator.q[4]: expected a number in (0, 100] m², rad², got -1");
  EXPECT_EQ(LoadError("return { pipeline = { estimator = { k_safe = 2.5 } } }"),
            "cfg.lua: pipeline.estimator.k_safe: expected an integer in [1, 100000] steps, got 2.5");
  EXPECT_EQ(LoadError("return { pipeline = { lidar = { w_w_min = 4, w_w_max = 3 } } }"),
            "cfg.lua: pipeline.lidar: expected w_w_min <= w_w_max");
  EXPECT_EQ(LoadError("return { pipeline = { depth = { apriori_sizes = { {width = 2, heigth = 1} } } } }"),
            "cfg.lua: pipeline.depth.apriori_sizes[1].height: expected a number in (0, 50] m, got nil");
  EXPECT_EQ(LoadError("return { limits = { fence_min = {0, 0, 'x'} } }"),
            "cfg.lua: limits.fence_min[3]: expected a finite number (m), got 'x'");
  EXPECT_EQ(LoadError("return { apriori = { {width = 2, height = 2} } }"),
            "cfg.lua: apriori[1].altitude: missing (expected a number in [-1000, 10000] m)");
  EXPECT_EQ(LoadError("return { apriori = { {width = 2, height = 2, altitude = 1, name = 'x'} } }"),
            "cfg.lua: apriori[1].name: unknown key (known here: width, height, altitude)");
  EXPECT_EQ(LoadError("return { apriori = { w = {} } }"),
            "cfg.lua: apriori: expected a list of {width =, height =, altitude =}, got a table");
  EXPECT_EQ(LoadError("return { mode = 'sonar' }"),
            "cfg.lua: mode: expected 'realsense+lidar', 'realsense+lidar+apriori' or 'lidar+apriori', got 'sonar'");
  EXPECT_EQ(LoadError("return { wall_follow = 3 }"), "cfg.lua: wall_follow: expected a table (WallFollowParams), got 3");
  EXPECT_EQ(LoadError("return { 1 }").substr(0, 28), "cfg.lua: [1]: unknown key (k");
  EXPECT_EQ(LoadError("return 3"), "cfg.lua: must return a table (the engine configuration), got 3");
  // Lua's own errors come with file:line.
  EXPECT_EQ(LoadError("return {\n  mode = ,\n}").substr(0, 10), "cfg.lua:2:");
  EXPECT_EQ(LoadError("local x = 1\nerror('no')"), "cfg.lua:2: no");
  EXPECT_EQ(LoadError("return { mode = io.read() }").substr(0, 10), "cfg.lua:1:");  // no io
  EXPECT_EQ(LoadError("return dofile('/etc/passwd')").substr(0, 10), "cfg.lua:1:");  // no files
  // A stuck or greedy file is stopped.
  EXPECT_EQ(LoadError("while true do end"), "cfg.lua:1: instruction budget exhausted (an endless loop?)");
  EXPECT_NE(LoadError("local t = {}\nfor i = 1, 1e9 do t[i] = i end").find("not enough memory"), std::string::npos);
  std::string error;
  EngineConfig c;
  c.bumper.radius = 0.7;
  EXPECT_FALSE(lua::LoadEngineConfigFile("/no/such/cfg.lua", &c, &error));
  EXPECT_EQ(error, "/no/such/cfg.lua: cannot read the configuration file");
  // A refused file changes nothing.
  EXPECT_FALSE(lua::LoadEngineConfigString("return { bumper = { radius = 0.9, vertical_band = -1 } }", "x", &c, &error));
  EXPECT_EQ(c.bumper.radius, 0.7);
}

TEST(EngineConfig, KeysLeftOutKeepTheirDefaultsAndValuesMayBeComputed) {
  const EngineConfig c = Load(
      "local d = 1.2\n"
      "return { mode = 'realsense+lidar', wall_follow = { d_des = d, phi_des = -math.pi / 2 },\n"
      "         apriori = { {width = 2, height = 1.5, altitude = 2.2} }, bumper = { enabled = false } }");
  EXPECT_EQ(c.mode, EstimationMode::kRealsenseLidar);
  EXPECT_EQ(c.wall_follow.d_des, 1.2);
  EXPECT_EQ(c.wall_follow.phi_des, -M_PI / 2);
  EXPECT_EQ(c.wall_follow.v_des, WallFollowParams{}.v_des);
  ASSERT_EQ(c.apriori.size(), 1u);
  EXPECT_EQ(c.apriori[0].height, 1.5);
  EXPECT_FALSE(c.bumper_enabled);
  EXPECT_EQ(c.bumper.radius, BumperParams{}.radius);
}

// Every field of two configurations, compared.
void ExpectSame(EngineConfig a, EngineConfig b, const std::string& what) {
  EXPECT_EQ(a.mode, b.mode) << what;
  ASSERT_EQ(a.apriori.size(), b.apriori.size()) << what;
  for (std::size_t i = 0; i < a.apriori.size(); ++i) {
    EXPECT_EQ(a.apriori[i].width, b.apriori[i].width) << what;
    EXPECT_EQ(a.apriori[i].height, b.apriori[i].height) << what;
    EXPECT_EQ(a.apriori[i].altitude, b.apriori[i].altitude) << what;
  }
  const std::vector<ConfigGroup> ga = lua::ConfigGroups(&a), gb = lua::ConfigGroups(&b);
  ASSERT_EQ(ga.size(), gb.size());
  for (std::size_t g = 0; g < ga.size(); ++g)
    for (std::size_t f = 0; f < ga[g].fields.size(); ++f)
      EXPECT_TRUE(SameParam(ga[g].fields[f], gb[g].fields[f]))
          << what << ": " << ga[g].path << "." << ga[g].fields[f].spec->name << " is "
          << ParamValueLua(ga[g].fields[f]) << ", expected " << ParamValueLua(gb[g].fields[f]);
}

TEST(EngineConfig, TheDefaultFileIsTheCompiledDefaults) {
  EngineConfig loaded;
  loaded.bumper.radius = 3;  // every key is in the file: this is overwritten
  loaded.apriori = {{1, 1, 1}};
  std::string error;
  ASSERT_TRUE(lua::LoadEngineConfigFile(std::string(UAVM_SOURCE_DIR) + "/examples/configs/default.lua", &loaded, &error))
      << error;
  ExpectSame(loaded, EngineConfig{}, "examples/configs/default.lua");
  // The runner's and the mission state's own defaults are the described ones.
  const runtime::EngineRunnerConfig rc;
  EXPECT_EQ(rc.stale_odometry_s, InputCheckParams{}.stale_odometry_s);
  EXPECT_EQ(rc.silent_sensor_s, InputCheckParams{}.silent_sensor_s);
  const runtime::EngineLoopConfig lc;
  EXPECT_EQ(lc.mode, EngineConfig{}.mode);
  EXPECT_EQ(lc.bumper_enabled, EngineConfig{}.bumper_enabled);
}

// Sets the field to another valid value (the group's cross-field checks still holding);
// false when there is none.
bool Perturb(const ParamRef& r, const ConfigGroup& g) {
  const ParamSpec& s = *r.spec;
  auto real = [&](double* v) {
    const double old = *v;
    const double mid = std::isfinite(s.range.min) && std::isfinite(s.range.max) ? 0.5 * (s.range.min + s.range.max) : old + 1;
    for (double c : {old * 1.5 + 0.01, old * 0.5, old + 0.1, old - 0.1, mid, s.range.min, s.range.max}) {
      *v = c;
      if (c != old && CheckParam(r).empty() && g.validate().empty()) return true;
    }
    *v = old;
    return false;
  };
  switch (s.type) {
    case ParamType::kReal: return real(static_cast<double*>(r.value));
    case ParamType::kRealArray: return real(static_cast<double*>(r.value));  // the first element
    case ParamType::kInteger: {
      int* v = static_cast<int*>(r.value);
      const int old = *v;
      for (int c : {old + 1, old - 1}) {
        *v = c;
        if (CheckParam(r).empty() && g.validate().empty()) return true;
      }
      *v = old;
      return false;
    }
    case ParamType::kBoolean: *static_cast<bool*>(r.value) = !*static_cast<bool*>(r.value); return true;
    case ParamType::kSizes: *static_cast<std::vector<Eigen::Vector2d>*>(r.value) = {{1.5, 1.25}, {2, 2}}; return true;
    case ParamType::kOptionalReal: *static_cast<std::optional<double>*>(r.value) = 1.0; return true;
  }
  return false;
}

// `return { pipeline = { lidar = { d_thr_sef = 0.46 } } }` for one field of a group.
std::string OneKey(const ConfigGroup& g, const ParamRef& r) {
  const bool pipeline = g.path.rfind("pipeline.", 0) == 0;
  const std::string inner = r.spec->name + " = " + ParamValueLua(r);
  if (pipeline) return "return { pipeline = { " + g.path.substr(9) + " = { " + inner + " } } }";
  return "return { " + g.path + " = { " + inner + " } }";
}

TEST(EngineConfig, TheEffectiveConfigurationReadsBackTheSame) {
  // Every field away from its default, then written and read again.
  EngineConfig c;
  c.mode = EstimationMode::kRealsenseLidarApriori;
  c.apriori = {{2.0, 1.5, 2.2}, {1.0 / 3.0, 0.9, -4.25}};
  for (const ConfigGroup& g : lua::ConfigGroups(&c))
    for (const ParamRef& r : g.fields) EXPECT_TRUE(Perturb(r, g)) << g.path << "." << r.spec->name;
  const std::string text = lua::EffectiveConfigLua(c);
  const EngineConfig back = Load(text);
  ExpectSame(back, c, "round trip");
  EXPECT_EQ(lua::EffectiveConfigLua(back), text);
}

TEST(EngineConfig, EveryDescribedFieldSetInAFileReachesTheRuntime) {
  const std::string dir = ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_uavm_cfg_" + std::to_string(getpid());
  ::mkdir(dir.c_str(), 0755);
  const std::string mission = dir + "/hover.lua";
  std::ofstream(mission) << "return { tick = function(ctx, cmd) cmd:hover() end }\n";
  EngineConfig defaults;
  const std::vector<ConfigGroup> dg = lua::ConfigGroups(&defaults);
  int fields = 0;
  for (std::size_t gi = 0; gi < dg.size(); ++gi) {
    const ConfigGroup& g = dg[gi];
    for (std::size_t f = 0; f < g.fields.size(); ++f) {
      // The value: the default moved, in a file of that one key.
      EngineConfig wanted;
      const std::vector<ConfigGroup> groups = lua::ConfigGroups(&wanted);
      const ParamRef& r = groups[gi].fields[f];
      ASSERT_TRUE(Perturb(r, groups[gi])) << g.path << "." << r.spec->name;
      const std::string source = OneKey(groups[gi], r);
      const EngineConfig loaded = Load(source);
      // Through the programs' hooks into the runtime's own structs.
      runtime::EngineLoopConfig lc;
      programs::ApplyEngineConfig(loaded, &lc);
      lc.mission = mission;
      runtime::EngineRunnerConfig rc;
      programs::ApplyEngineConfig(loaded, &rc);
      runtime::EngineLoop loop(lc);
      programs::ApplyEngineConfig(loaded, &loop);
      // What the runtime holds, read back through the descriptions.
      EngineConfig held;
      held.mode = loop.config().mode;
      held.apriori = loop.config().apriori;
      held.pipeline = loop.config().pipeline;
      held.bumper_enabled = loop.config().bumper_enabled;
      held.bumper = loop.config().bumper;
      held.limits = loop.config().limits;
      held.runner.stale_odometry_s = rc.stale_odometry_s;
      held.runner.silent_sensor_s = rc.silent_sensor_s;
      held.wall_follow = lua::WallFollowDefaults(loop.host().sandbox().L());
      const std::vector<ConfigGroup> held_groups = lua::ConfigGroups(&held);
      const ParamRef& got = held_groups[gi].fields[f];
      EXPECT_TRUE(SameParam(got, r)) << source << ": the runtime holds " << ParamValueLua(got);
      EXPECT_FALSE(SameParam(got, g.fields[f])) << source << " left the default";
      ++fields;
    }
  }
  EXPECT_GT(fields, 85);
  // The mode and the a-priori windows too.
  runtime::EngineLoopConfig lc;
  programs::ApplyEngineConfig(Load("return { mode = 'realsense+lidar', apriori = { {width = 1.5, height = 1, altitude = 3} } }"), &lc);
  EXPECT_EQ(lc.mode, EstimationMode::kRealsenseLidar);
  ASSERT_EQ(lc.apriori.size(), 1u);
  EXPECT_EQ(lc.apriori[0].altitude, 3);
  std::remove(mission.c_str());
  ::rmdir(dir.c_str());
}

TEST(EngineConfig, TheEffectiveConfigurationIsWhatFlew) {
  EngineConfig loaded = Load("return { wall_follow = { d_des = 2 }, pipeline = { lidar = { h_tol = 0.7 } } }");
  runtime::EngineLoopConfig flew;
  programs::ApplyEngineConfig(loaded, &flew);
  flew.apriori = {{2, 2, 5}};           // from the world
  flew.limits.fence_max = {10, 20, 30};  // the world's bounds
  flew.bumper_enabled = false;           // --no-bumper
  const EngineConfig e = programs::EffectiveEngineConfig(loaded, flew);
  const std::string text = lua::EffectiveConfigLua(e);
  EXPECT_NE(text.find("fence_max = {10, 20, 30},"), std::string::npos) << text;
  EXPECT_NE(text.find("{ width = 2, height = 2, altitude = 5 }"), std::string::npos) << text;
  EXPECT_NE(text.find("enabled = false,"), std::string::npos);
  EXPECT_NE(text.find("h_tol = 0.7,"), std::string::npos);
  EXPECT_NE(text.find("d_des = 2,"), std::string::npos);
  ExpectSame(Load(text), e, "effective");
}

// --- the Lua option readers -------------------------------------------------------------

struct LuaState {
  LuaState() : L(luaL_newstate()) {
    luaL_openlibs(L);
    lua::OpenUavmLibrary(L);
  }
  ~LuaState() { lua_close(L); }
  // "" when the chunk runs, else its error.
  std::string Run(const std::string& chunk) {
    if (luaL_dostring(L, chunk.c_str()) == LUA_OK) return "";
    std::string e = lua_tostring(L, -1);
    lua_pop(L, 1);
    return e;
  }
  lua_State* L;
};

TEST(LuaOptions, ReadThroughTheDescriptions) {
  LuaState s;
  EXPECT_NE(s.Run("uavm.LidarDetector{ d_thr_sef = -1 }")
                .find("bad argument #1 to 'LidarDetector' (d_thr_sef: expected a number in (0, 5] m, got -1)"),
            std::string::npos)
      << s.Run("uavm.LidarDetector{ d_thr_sef = -1 }");
  const std::string unknown = s.Run("uavm.LidarDetector{ w_toll = 0.2 }");
  EXPECT_NE(unknown.find("unknown option 'w_toll' (known: d_thr_sef, sub_beam_edges,"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("max_beams, apriori)"), std::string::npos) << unknown;
  EXPECT_NE(s.Run("uavm.WindowEstimator{ q = {1, 1, 1, 1, 1} }")
                .find("(q: expected a list of 6 numbers in (0, 100] m², rad², got a list of 5)"),
            std::string::npos);
  EXPECT_NE(s.Run("uavm.AltitudeFilter{ k_edge = 0 }").find("k_edge: expected an integer in [1, 101] samples, got 0"),
            std::string::npos);
  EXPECT_NE(s.Run("uavm.DepthDetector{ min_depth = 5, max_depth = 4 }").find("expected min_depth < max_depth"),
            std::string::npos);
  EXPECT_NE(s.Run("uavm.WallFollower{ d_des = 0 }").find("d_des: expected a number in (0, 20] m, got 0"), std::string::npos);
  EXPECT_NE(s.Run("uavm.LidarDetector{ apriori = { {width = 2, height = 2} } }")
                .find("apriori[1].altitude: missing (expected a number in [-1000, 10000] m)"),
            std::string::npos);
  // What was settable nowhere before: d_verified, q, r_depth, r_lidar, p0, the wall
  // follower's sectors, hysteresis and sampling, the depth detector's a-priori sizes.
  EXPECT_EQ(s.Run("uavm.LidarDetector{ d_verified = 0.4, max_beams = 4096 }"), "");
  EXPECT_EQ(s.Run("uavm.WindowEstimator{ mode = 'lidar+apriori', q = {1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4},"
                  " r_depth = {0.1, 0.1, 0.1, 0.1, 0.1, 0.1}, r_lidar = {0.01, 0.01, 0.01, 0.01}, p0 = {2, 2, 2, 2, 2, 2} }"),
            "");
  EXPECT_EQ(s.Run("uavm.WallFollower{ alpha_1_back = 0.3, alpha_1 = 2, alpha_2_max = 2.5, beta_default = 0.4,"
                  " goal_jump_max = 2, goal_yaw_jump_max = 1, goal_hold_max = 5, dt = 0.1 }"),
            "");
  EXPECT_EQ(s.Run("uavm.DepthDetector{ apriori_sizes = { {width = 2, height = 1.5} } }"), "");
}

TEST(LuaOptions, WallFollowersStartFromTheConfiguredDefaults) {
  LuaState s;
  EXPECT_EQ(s.Run("wf = tostring(uavm.WallFollower())"), "");
  lua_getglobal(s.L, "wf");
  EXPECT_NE(std::string(lua_tostring(s.L, -1)).find("d_des=1.5"), std::string::npos) << lua_tostring(s.L, -1);
  lua_pop(s.L, 1);
  WallFollowParams p;
  p.d_des = 2.25;
  p.counter_clockwise = false;
  lua::SetWallFollowDefaults(s.L, p);
  EXPECT_EQ(lua::WallFollowDefaults(s.L).d_des, 2.25);
  EXPECT_EQ(s.Run("wf = tostring(uavm.WallFollower()) .. ' ' .. tostring(uavm.WallFollower{ d_des = 1 })"), "");
  lua_getglobal(s.L, "wf");
  EXPECT_NE(std::string(lua_tostring(s.L, -1)).find("d_des=2.25, clockwise) uavm.WallFollower(d_des=1.0, clockwise)"),
            std::string::npos)
      << lua_tostring(s.L, -1);
  lua_pop(s.L, 1);
}

}  // namespace
}  // namespace uavm
