// lua_detector_flight_test.cc — uavm.LidarDetector:detect with the flight's arguments
// (inside, LiDAR mode, verified-open gaps) gives the detections EnginePipeline::OnScan
// gives for the same scan.
//
// The scene: a facade along y = 5 (x in [-6, 6]) seen from the origin at 2 m, with two
// 2 m gaps: A at x in [-4.5, -2.5], without a single return in the stability mode (a
// window onto smoke, or a black cover), and B at x in [1, 3], open onto a room whose back
// wall is at y = 9. In the sensitivity mode A shows the room behind it (smoke does not
// hide it), so the pipeline's dark-gap verifier finds A open.
#include <gtest/gtest.h>
#include <lua5.4/lua.hpp>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "bindings/mission_host.h"
#include "engine/engine_pipeline.h"
#include "tests/support/sunlit_scene.h"

namespace uavm {
namespace {

constexpr int kBeams = 1067;
constexpr double kInc = 2 * M_PI / kBeams;
const double kInf = std::numeric_limits<double>::infinity();

// `a_sees_room`: gap A returns from the room (sensitivity mode) instead of nothing.
LaserScan Facade(bool a_sees_room) {
  LaserScan s;
  s.angle_min = -M_PI;
  s.angle_increment = kInc;
  s.ranges.resize(kBeams, kInf);
  for (int i = 0; i < kBeams; ++i) {
    const double a = s.angle_min + i * kInc, c = std::cos(a), sn = std::sin(a);
    if (sn <= 1e-6) continue;
    const double x = 5 * c / sn;
    if (x < -6 || x > 6) continue;
    const bool in_a = x >= -4.5 && x <= -2.5, in_b = x >= 1 && x <= 3;
    s.ranges[i] = in_b || (in_a && a_sees_room) ? 9 / sn : in_a ? kInf : 5 / sn;
  }
  return s;
}

Pose Origin() {
  Pose p;
  p.position = {0, 0, 2.0};
  return p;
}

const std::vector<AprioriWindow> kApriori = {{2.0, 1.5, 2.0}};

struct Edge {
  double x1, y1, x2, y2, z;
};
std::string Show(const std::vector<Edge>& v) {
  std::ostringstream o;
  for (const Edge& e : v) o << "(" << e.x1 << "," << e.y1 << ")-(" << e.x2 << "," << e.y2 << ") z " << e.z << "; ";
  return o.str();
}
void ExpectSame(const std::vector<Edge>& lua, const std::vector<Edge>& engine, const std::string& what) {
  ASSERT_EQ(lua.size(), engine.size()) << what << ": lua " << Show(lua) << " engine " << Show(engine);
  for (std::size_t i = 0; i < lua.size(); ++i) {
    EXPECT_DOUBLE_EQ(lua[i].x1, engine[i].x1) << what;
    EXPECT_DOUBLE_EQ(lua[i].y1, engine[i].y1) << what;
    EXPECT_DOUBLE_EQ(lua[i].x2, engine[i].x2) << what;
    EXPECT_DOUBLE_EQ(lua[i].y2, engine[i].y2) << what;
    EXPECT_DOUBLE_EQ(lua[i].z, engine[i].z) << what;
  }
}
std::vector<Edge> Edges(const std::vector<LidarWindowDetection>& dets) {
  std::vector<Edge> out;
  for (const auto& d : dets) out.push_back({d.e1.x(), d.e1.y(), d.e2.x(), d.e2.y(), d.z});
  return out;
}
bool HasCentreNear(const std::vector<Edge>& v, double x, double y) {
  for (const Edge& e : v)
    if (std::hypot(0.5 * (e.x1 + e.x2) - x, 0.5 * (e.y1 + e.y2) - y) < 0.15) return true;
  return false;
}

// A Lua state with the uavm library, the scan S (stability) as a global and a detector.
struct Lua {
  Lua() : L(luaL_newstate()) {
    luaL_openlibs(L);
    lua::OpenUavmLibrary(L);
    const LaserScan s = Facade(false);
    lua_createtable(L, kBeams, 0);
    for (int i = 0; i < kBeams; ++i) {
      lua_pushnumber(L, s.ranges[i] == kInf ? HUGE_VAL : s.ranges[i]);
      lua_rawseti(L, -2, i + 1);
    }
    lua_setglobal(L, "R");
    EXPECT_EQ(Run("scan = uavm.Scan { ranges = R, angle_min = -math.pi, angle_increment = 2 * math.pi / #R }\n"
                  "det = uavm.LidarDetector { apriori = { { width = 2.0, height = 1.5, altitude = 2.0 } } }\n"
                  "pose = { x = 0, y = 0, z = 2.0, yaw = 0 }"),
              "");
  }
  ~Lua() { lua_close(L); }
  std::string Run(const std::string& chunk) {
    if (luaL_loadbuffer(L, chunk.data(), chunk.size(), "=flight.lua") == LUA_OK && lua_pcall(L, 0, 0, 0) == LUA_OK)
      return "";
    std::string e = lua_tostring(L, -1);
    lua_pop(L, 1);
    return e;
  }
  // The edges of the list in global `name`.
  std::vector<Edge> Read(const char* name) {
    std::vector<Edge> out;
    lua_getglobal(L, name);
    EXPECT_TRUE(lua_istable(L, -1)) << name;
    for (lua_Integer i = 1; lua_istable(L, -1) && lua_rawgeti(L, -1, i) == LUA_TTABLE; ++i) {
      Edge e{};
      double* f[5] = {&e.x1, &e.y1, &e.x2, &e.y2, &e.z};
      const char* k[5] = {"x1", "y1", "x2", "y2", "z"};
      for (int j = 0; j < 5; ++j) {
        lua_getfield(L, -1, k[j]);
        *f[j] = lua_tonumber(L, -1);
        lua_pop(L, 1);
      }
      out.push_back(e);
      lua_pop(L, 1);
    }
    lua_pop(L, 2);
    return out;
  }
  lua_State* L;
};

// `scan` as a Lua expression: uavm.Scan { ranges = {...}, ... } (no return: math.huge).
std::string LuaScan(const LaserScan& scan) {
  std::ostringstream o;
  o.precision(17);
  o << "uavm.Scan { ranges = {";
  for (double r : scan.ranges) {
    if (std::isfinite(r)) o << r << ",";
    else o << "math.huge,";
  }
  o << "}, angle_min = " << scan.angle_min << ", angle_increment = " << scan.angle_increment
    << ", range_min = " << scan.range_min << ", range_max = " << scan.range_max << " }";
  return o.str();
}

std::string Opts(bool inside, bool sees_black) {
  return std::string("{ inside = ") + (inside ? "true" : "false") + ", mode = \"" +
         (sees_black ? "sensitivity" : "stability") + "\" }";
}

// Every inside x mode combination: the Lua detector and the pipeline agree.
TEST(LuaDetectorFlight, SameDetectionsAsThePipelineInsideOutsideAndInBothModes) {
  std::vector<std::vector<Edge>> seen;
  for (bool inside : {false, true})
    for (bool sees_black : {false, true}) {
      EnginePipeline pipeline(EstimationMode::kLidarApriori, kApriori);
      pipeline.OnScan(Facade(false), Origin(), inside, std::nullopt, sees_black);
      Lua lua;
      ASSERT_EQ(lua.Run("out = assert(det:detect(scan, pose, " + Opts(inside, sees_black) + "))"), "");
      const std::string what = Opts(inside, sees_black);
      ExpectSame(lua.Read("out"), Edges(pipeline.last_lidar_detections()), what);
      seen.push_back(lua.Read("out"));
    }
  // Outside, either mode: A (no returns) is a dark gap, not a window; B is found.
  for (int k : {0, 1}) {
    EXPECT_TRUE(HasCentreNear(seen[k], 2, 5)) << Show(seen[k]);
    EXPECT_FALSE(HasCentreNear(seen[k], -3.5, 5)) << Show(seen[k]);
  }
  // Inside, in the sensitivity mode, a gap without returns within black_range is empty
  // space: A is a window too (the pipeline's own rule, so the two differ from outside).
  EXPECT_TRUE(HasCentreNear(seen[3], -3.5, 5)) << Show(seen[3]);
  EXPECT_TRUE(HasCentreNear(seen[3], 2, 5)) << Show(seen[3]);
}

// The no-return gap, verified open by a sensitivity-mode look in flight, is a window for
// the stability scans that follow; given the same centre, the Lua detector says so too.
TEST(LuaDetectorFlight, VerifiedOpenGapBecomesADetectionAsInFlight) {
  EnginePipeline pipeline(EstimationMode::kLidarApriori, kApriori);
  pipeline.OnScan(Facade(false), Origin(), false, std::nullopt, false);  // A: a dark gap
  pipeline.OnScan(Facade(true), Origin(), false, std::nullopt, true);    // the look: A is open
  ASSERT_EQ(pipeline.dark_gaps().verified_open().size(), 1u);
  const Eigen::Vector3d v = pipeline.dark_gaps().verified_open()[0];
  EXPECT_NEAR(v.x(), -3.5, 0.1);
  pipeline.OnScan(Facade(false), Origin(), false, std::nullopt, false);
  const std::vector<Edge> engine = Edges(pipeline.last_lidar_detections());
  EXPECT_TRUE(HasCentreNear(engine, -3.5, 5)) << Show(engine);
  EXPECT_TRUE(HasCentreNear(engine, 2, 5)) << Show(engine);

  Lua lua;
  std::ostringstream chunk;
  chunk.precision(17);
  chunk << "gaps_before = det:dark_gaps()\n"
        << "plain = assert(det:detect(scan, pose, { mode = \"stability\" }))\n"
        << "gaps = det:dark_gaps()\n"
        << "out = assert(det:detect(scan, pose, { mode = \"stability\", inside = false, verified_open = { { x = "
        << v.x() << ", y = " << v.y() << ", z = " << v.z() << " } } }))\n";
  ASSERT_EQ(lua.Run(chunk.str()), "");
  ExpectSame(lua.Read("out"), engine, "verified open");
  EXPECT_TRUE(lua.Read("gaps_before").empty());
  const std::vector<Edge> plain = lua.Read("plain"), gaps = lua.Read("gaps");
  EXPECT_FALSE(HasCentreNear(plain, -3.5, 5)) << Show(plain);
  ASSERT_EQ(gaps.size(), 1u) << Show(gaps);
  EXPECT_TRUE(HasCentreNear(gaps, -3.5, 5)) << Show(gaps);
}

// A window behind a smoke plume on a sunlit facade (tests/support/sunlit_scene.h): the
// outdoor mode's scans along the search line make the facade lines, and a scan of the
// indoor mode then finds the opening in them — in the pipeline and, given the same scans
// in the same order, in the Lua detector (which keeps its own facade lines).
TEST(LuaDetectorFlight, SunlitFacadeOpeningsAsInFlight) {
  namespace sun = test::sunlit;
  const std::vector<sun::Segment> scene = sun::Scene(sun::Fill::kOpen);
  const std::vector<AprioriWindow> apriori = {{2.0, 2.0, 2.0}};
  struct Look {
    LaserScan scan;
    Pose pose;
    bool sees_black;
  };
  std::vector<Look> looks;
  for (double x = -2.5; x <= 2.5; x += 0.5)
    looks.push_back({sun::Render(scene, {x, 1.0}, sun::Mode::kOutdoor, true), sun::At(x, 1.0), false});
  looks.push_back({sun::Render(scene, {0.5, 1.0}, sun::Mode::kIndoor, true), sun::At(0.5, 1.0), true});
  EnginePipeline pipeline(EstimationMode::kLidarApriori, apriori);
  Lua lua;
  ASSERT_EQ(lua.Run("det = uavm.LidarDetector { apriori = { { width = 2.0, height = 2.0, altitude = 2.0 } } }"), "");
  for (std::size_t k = 0; k < looks.size(); ++k) {
    const Look& l = looks[k];
    pipeline.OnScan(l.scan, l.pose, false, std::nullopt, l.sees_black);
    std::ostringstream chunk;
    chunk.precision(17);
    chunk << "local s = " << LuaScan(l.scan) << "\nout = assert(det:detect(s, { x = " << l.pose.position.x() << ", y = " << l.pose.position.y()
          << ", z = " << l.pose.position.z() << ", yaw = 0 }, { mode = \"" << (l.sees_black ? "sensitivity" : "stability")
          << "\" }))";
    ASSERT_EQ(lua.Run(chunk.str()), "") << k;
    ExpectSame(lua.Read("out"), Edges(pipeline.last_lidar_detections()), "look " + std::to_string(k));
  }
  // The indoor look found the window behind the plume (the outdoor ones could not).
  const std::vector<Edge> last = lua.Read("out");
  EXPECT_TRUE(HasCentreNear(last, 0, 5) || HasCentreNear(last, 0, 5.15)) << Show(last);
  // Without the outdoor scans before it, the Lua detector has no facade line: nothing.
  Lua fresh;
  std::ostringstream alone;
  alone.precision(17);
  alone << "det = uavm.LidarDetector { apriori = { { width = 2.0, height = 2.0, altitude = 2.0 } } }\n"
        << "out = assert(det:detect(" << LuaScan(looks.back().scan) << ", { x = 0.5, y = 1, z = 2, yaw = 0 },"
        << " { mode = \"sensitivity\" }))";
  ASSERT_EQ(fresh.Run(alone.str()), "");
  EXPECT_TRUE(fresh.Read("out").empty()) << Show(fresh.Read("out"));
}

// Bad fields: errors at the caller's line, naming the field.
TEST(LuaDetectorFlight, BadOptionsNameTheField) {
  Lua lua;
  auto error = [&](const std::string& opts) { return lua.Run("\n\ndet:detect(scan, pose, " + opts + ")"); };
  EXPECT_NE(error("{ mode = \"indoor\" }").find("flight.lua:3: bad argument #3 to 'detect' (opts.mode: expected "
                                                "\"sensitivity\" or \"stability\", got indoor)"),
            std::string::npos)
      << error("{ mode = \"indoor\" }");
  EXPECT_NE(error("{ mode = 1 }").find("opts.mode: expected \"sensitivity\" or \"stability\", got number"),
            std::string::npos);
  EXPECT_NE(error("{ building_direction = 'north' }").find("opts.building_direction: expected a finite number"),
            std::string::npos);
  EXPECT_NE(error("{ building_direction = 0/0 }").find("opts.building_direction: expected a finite number"),
            std::string::npos);
  EXPECT_NE(error("{ verified_open = 3 }").find("opts.verified_open: expected a list of {x, y, z}, got number"),
            std::string::npos);
  EXPECT_NE(error("{ verified_open = { 1 } }").find("opts.verified_open[1]: expected {x, y, z}, got number"),
            std::string::npos);
  EXPECT_NE(error("{ verified_open = { { x = 1, y = 2 } } }").find("opts.verified_open[1].z: expected a finite number"),
            std::string::npos)
      << error("{ verified_open = { { x = 1, y = 2 } } }");
  EXPECT_NE(error("{ inside = 1 }").find("option 'inside' must be a boolean"), std::string::npos);
  EXPECT_NE(error("{ sees_black = true }").find("unknown option 'sees_black'"), std::string::npos);
  // building_direction as in flight: the window is behind the UAV's back -> not reported.
  ASSERT_EQ(lua.Run("away = assert(det:detect(scan, pose, { building_direction = -math.pi / 2 }))\n"
                    "toward = assert(det:detect(scan, pose, { building_direction = math.pi / 2 }))"),
            "");
  EXPECT_TRUE(lua.Read("away").empty()) << Show(lua.Read("away"));
  EXPECT_TRUE(HasCentreNear(lua.Read("toward"), 2, 5));
}

}  // namespace
}  // namespace uavm
