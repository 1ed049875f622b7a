// lua_engine_objects.cc — Scan, detectors, estimator, altitude filter and lines in Lua.
#include "bindings/lua_engine_objects.h"

#include "bindings/engine_config.h"
#include "bindings/lua_sandbox.h"

#include <lua5.4/lua.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "engine/engine_pipeline.h"
#include "engine/estimation/altitude_filter.h"
#include "engine/estimation/window_estimator.h"
#include "engine/perception/depth_window_detector.h"
#include "engine/perception/lidar_window_detector.h"
#include "engine/planning/trajectory.h"

namespace uavm::lua {

namespace {

// --- options tables -------------------------------------------------------------------

struct Opt {
  const char* name;
  enum Type { kNumber, kInteger, kBoolean } type;
  void* target;
};
Opt Num(const char* n, double* p) { return {n, Opt::kNumber, p}; }
Opt Bool(const char* n, bool* p) { return {n, Opt::kBoolean, p}; }

// Reads the options table at `arg` (absent = defaults) into `opts`; `extra` names keys the
// caller reads itself. Any other key is refused, listing the known ones. The errors are
// Lua errors (a longjmp past C++ frames), so nothing here or in the caller's arguments
// owns heap memory: initializer lists, and the list of names built in a Lua buffer (a
// std::vector / std::string leaked on every refused option: found by uavm_fuzz_mission_host).
void ReadOptions(lua_State* L, int arg, std::initializer_list<Opt> opts, std::initializer_list<const char*> extra = {}) {
  if (lua_isnoneornil(L, arg)) return;
  luaL_checktype(L, arg, LUA_TTABLE);
  lua_pushnil(L);
  while (lua_next(L, arg)) {
    if (lua_type(L, -2) != LUA_TSTRING) luaL_argerror(L, arg, "option names must be strings");
    const char* key = lua_tostring(L, -2);
    bool known = false;
    for (const char* e : extra) known = known || std::strcmp(e, key) == 0;
    for (const Opt& o : opts) {
      if (std::strcmp(o.name, key) != 0) continue;
      known = true;
      if (o.type == Opt::kBoolean) {
        if (!lua_isboolean(L, -1)) luaL_argerror(L, arg, lua_pushfstring(L, "option '%s' must be a boolean, got %s", key, luaL_typename(L, -1)));
        *static_cast<bool*>(o.target) = lua_toboolean(L, -1);
      } else if (o.type == Opt::kInteger) {
        if (!lua_isinteger(L, -1)) luaL_argerror(L, arg, lua_pushfstring(L, "option '%s' must be an integer, got %s", key, luaL_typename(L, -1)));
        *static_cast<int*>(o.target) = static_cast<int>(lua_tointeger(L, -1));
      } else {
        if (lua_type(L, -1) != LUA_TNUMBER || !std::isfinite(lua_tonumber(L, -1)))
          luaL_argerror(L, arg, lua_pushfstring(L, "option '%s' must be a finite number, got %s", key, luaL_typename(L, -1)));
        *static_cast<double*>(o.target) = lua_tonumber(L, -1);
      }
    }
    if (!known) {
      luaL_Buffer names;
      luaL_buffinit(L, &names);
      bool first = true;
      for (const Opt& o : opts) {
        if (!first) luaL_addstring(&names, ", ");
        luaL_addstring(&names, o.name);
        first = false;
      }
      for (const char* e : extra) {
        if (!first) luaL_addstring(&names, ", ");
        luaL_addstring(&names, e);
        first = false;
      }
      luaL_pushresult(&names);
      luaL_argerror(L, arg, lua_pushfstring(L, "unknown option '%s' (%s)", key, lua_tostring(L, -1)));
    }
    lua_pop(L, 1);
  }
}

double NumberField(lua_State* L, int idx, const char* key, int arg, std::optional<double> def = std::nullopt) {
  lua_getfield(L, idx, key);
  double v = 0;
  if (lua_isnil(L, -1) && def) {
    v = *def;
  } else if (lua_type(L, -1) != LUA_TNUMBER) {
    luaL_argerror(L, arg, lua_pushfstring(L, "field '%s' must be a number, got %s", key, luaL_typename(L, -1)));
  } else {
    v = lua_tonumber(L, -1);
  }
  lua_pop(L, 1);
  return v;
}

Pose PoseArg(lua_State* L, int arg) {
  luaL_checktype(L, arg, LUA_TTABLE);
  Pose p;
  p.position = {NumberField(L, arg, "x", arg), NumberField(L, arg, "y", arg), NumberField(L, arg, "z", arg)};
  p.yaw = NumberField(L, arg, "yaw", arg, 0.0);
  p.roll = NumberField(L, arg, "roll", arg, 0.0);
  p.pitch = NumberField(L, arg, "pitch", arg, 0.0);
  return p;
}

// {{width =, height =, altitude =}, ...} in the options table at `arg` (each key required).
std::vector<AprioriWindow> AprioriField(lua_State* L, int arg) {
  std::vector<AprioriWindow> out;
  if (lua_isnoneornil(L, arg)) return out;
  if (lua_getfield(L, arg, "apriori") != LUA_TNIL) {
    std::string e = ReadAprioriList(L, -1, &out);
    if (!e.empty()) {
      e = "apriori" + e;
      lua_pushlstring(L, e.data(), e.size());
      e.clear();
      e.shrink_to_fit();
      out = {};
      luaL_argerror(L, arg, lua_tostring(L, -1));
    }
  }
  lua_pop(L, 1);
  return out;
}

// [bytes] what an engine object is charged to the mission's memory beyond its userdata
// block: its buffers, which grow with use (a scan's beams and a depth image are charged
// as they are).
constexpr std::size_t kObjectBytes = 16 << 10;

// Memory an object holds that grows with its input, charged as it grows.
std::size_t GrownBytes(const LaserScan& s) { return s.ranges.capacity() * sizeof(double); }
struct DepthDetectorUd;
std::size_t GrownBytes(const DepthDetectorUd& d);
struct EstimatorUd;
std::size_t GrownBytes(const EstimatorUd& e);
template <typename T>
std::size_t GrownBytes(const T&) { return 0; }

// What a T is charged when made (a scan: its block; its beams as they grow).
template <typename T>
constexpr std::size_t BaseBytes() { return kObjectBytes; }
template <>
constexpr std::size_t BaseBytes<LaserScan>() { return sizeof(LaserScan); }

// A userdata T charged BaseBytes (given back by its __gc with what it grew by); the charge
// is made first, so that a refused one leaves nothing behind. No user values: they would
// misalign the block for Eigen's fixed-size members.
template <typename T>
T* NewObject(lua_State* L, const char* meta) {
  Sandbox::ChargeOrRaise(L, BaseBytes<T>(), meta);
  void* mem = lua_newuserdatauv(L, sizeof(T), 0);
  T* obj = new (mem) T();
  luaL_setmetatable(L, meta);
  return obj;
}

// __gc: unreachable from scripts (the metatables are locked), and safe anyway: only on a
// live T of this class, once (the metatable goes with the object).
template <typename T>
int Gc(lua_State* L) {
  void* mem = lua_touserdata(L, 1);
  if (!mem || !lua_getmetatable(L, 1)) return 0;
  lua_pop(L, 1);
  T* obj = static_cast<T*>(mem);
  const std::size_t charged = BaseBytes<T>() + GrownBytes(*obj);
  if (Sandbox* sb = Sandbox::Of(L)) sb->Release(charged);
  obj->~T();
  lua_pushnil(L);
  lua_setmetatable(L, 1);
  return 0;
}


void SetNumber(lua_State* L, int t, const char* key, double v) {
  t = lua_absindex(L, t);
  lua_pushstring(L, key);
  lua_pushnumber(L, v);
  lua_rawset(L, t);  // raw: ctx.windows entries are the script's tables
}

// --- Scan -----------------------------------------------------------------------------

constexpr const char* kScanMeta = "uavm.Scan";

int NewScanL(lua_State* L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  // Every check comes before the beams are allocated, and they are allocated inside the
  // userdata: a Lua error (a longjmp) must never skip a C++ destructor (found by
  // uavm_fuzz_mission_host: a refused beam leaked the vector of beams read so far).
  LaserScan s;
  ReadOptions(L, 1, {Num("angle_min", &s.angle_min), Num("angle_increment", &s.angle_increment),
                     Num("range_min", &s.range_min), Num("range_max", &s.range_max)},
              {"ranges"});
  if (!(s.angle_increment > 0)) return luaL_argerror(L, 1, "field 'angle_increment' must be > 0");
  if (lua_getfield(L, 1, "ranges") != LUA_TTABLE) return luaL_argerror(L, 1, "field 'ranges' must be a list of numbers");
  const lua_Integer n = static_cast<lua_Integer>(lua_rawlen(L, -1));
  if (n < 1) return luaL_argerror(L, 1, "field 'ranges' is empty");
  for (lua_Integer i = 1; i <= n; ++i) {
    if (lua_rawgeti(L, -1, i) != LUA_TNUMBER)
      return luaL_argerror(L, 1, lua_pushfstring(L, "ranges[%d] must be a number (math.huge for no return)", static_cast<int>(i)));
    lua_pop(L, 1);
  }
  Sandbox::ChargeOrRaise(L, static_cast<std::size_t>(n) * sizeof(double), "a uavm.Scan's beams");
  LaserScan* scan = NewObject<LaserScan>(L, kScanMeta);  // the ranges table is now at -2
  *scan = s;                                             // no beams yet: nothing to leak
  scan->ranges.reserve(static_cast<std::size_t>(n));
  for (lua_Integer i = 1; i <= n; ++i) {
    lua_rawgeti(L, -2, i);
    scan->ranges.push_back(lua_tonumber(L, -1));
    lua_pop(L, 1);
  }
  return 1;  // the userdata (charged above)
}

const LaserScan& CheckScan(lua_State* L, int arg) { return *static_cast<LaserScan*>(luaL_checkudata(L, arg, kScanMeta)); }

int BeamArg(lua_State* L, const LaserScan& s) {
  const lua_Integer i = luaL_checkinteger(L, 2);
  luaL_argcheck(L, i >= 1 && i <= static_cast<lua_Integer>(s.ranges.size()), 2, "beam index out of range");
  return static_cast<int>(i - 1);
}

int ScanSizeL(lua_State* L) {
  lua_pushinteger(L, static_cast<lua_Integer>(CheckScan(L, 1).ranges.size()));
  return 1;
}
int ScanRangeL(lua_State* L) {
  const LaserScan& s = CheckScan(L, 1);
  lua_pushnumber(L, s.ranges[BeamArg(L, s)]);
  return 1;
}
int ScanBearingL(lua_State* L) {
  const LaserScan& s = CheckScan(L, 1);
  lua_pushnumber(L, s.angle_min + s.angle_increment * BeamArg(L, s));
  return 1;
}
// scan:nearest() -> range, bearing of the closest return (nil when none)
int ScanNearestL(lua_State* L) {
  const LaserScan& s = CheckScan(L, 1);
  int best = -1;
  for (int i = 0; i < static_cast<int>(s.ranges.size()); ++i) {
    const double r = s.ranges[i];
    if (std::isfinite(r) && r >= s.range_min && r <= s.range_max && (best < 0 || r < s.ranges[best])) best = i;
  }
  if (best < 0) return 0;
  lua_pushnumber(L, s.ranges[best]);
  lua_pushnumber(L, s.angle_min + s.angle_increment * best);
  return 2;
}
int ScanToStringL(lua_State* L) {
  const LaserScan& s = CheckScan(L, 1);
  lua_pushfstring(L, "uavm.Scan(%d beams, %f rad apart)", static_cast<int>(s.ranges.size()), s.angle_increment);
  return 1;
}

// --- LidarDetector --------------------------------------------------------------------

constexpr const char* kLidarMeta = "uavm.LidarDetector";

struct LidarDetectorUd {
  LidarWindowDetector detector;
  // The facade lines of the outdoor (stability) mode's scans outside, as the pipeline
  // keeps them: a sensitivity-mode scan outside looks for openings in them (sunlit facades).
  FacadeLines facade;
  std::vector<AprioriWindow> apriori;
  std::vector<LidarWindowDetection> out;
  std::vector<EstimateForLinking> estimates;
  // As EnginePipeline runs the detector: its opening check (engine defaults), the
  // verified-open centres given to :detect, scratch and the last scan's dark gaps.
  OpeningCheckParams opening;
  OpeningCheckStats opening_stats;
  std::uint64_t seen_through = 0;
  std::vector<Eigen::Vector3d> verified_open;
  std::vector<LidarWindowDetection> run, gaps, scratch, link_gaps;
};

// [entries] most verified-open centres one :detect takes (a flight has a few).
constexpr lua_Integer kMaxVerifiedOpen = 1024;

int NewLidarDetectorL(lua_State* L) {
  LidarDetectorParams p;
  ReadDescribedOptions(L, 1, &p, {"apriori"});
  std::vector<AprioriWindow> apriori = AprioriField(L, 1);
  LidarDetectorUd* d = NewObject<LidarDetectorUd>(L, kLidarMeta);
  d->detector = LidarWindowDetector(p);
  d->facade = FacadeLines(p.facade);
  d->apriori = std::move(apriori);
  return 1;
}

LidarDetectorUd* CheckLidar(lua_State* L) { return static_cast<LidarDetectorUd*>(luaL_checkudata(L, 1, kLidarMeta)); }

void PushLidarDetection(lua_State* L, const LidarWindowDetection& d) {
  lua_createtable(L, 0, 12);
  const int t = lua_gettop(L);
  const LidarMeasurement m = d.Measurement();
  SetNumber(L, t, "x1", d.e1.x());
  SetNumber(L, t, "y1", d.e1.y());
  SetNumber(L, t, "x2", d.e2.x());
  SetNumber(L, t, "y2", d.e2.y());
  SetNumber(L, t, "x", m.cx);
  SetNumber(L, t, "y", m.cy);
  SetNumber(L, t, "z", d.z);
  SetNumber(L, t, "yaw", m.phi);
  SetNumber(L, t, "width", m.w);
  SetNumber(L, t, "scan_z", d.scan_z);
  lua_pushinteger(L, d.estimate_id);
  lua_setfield(L, t, "estimate_id");
  lua_pushinteger(L, d.apriori_index + 1);  // Lua index into apriori, 0 = none
  lua_setfield(L, t, "apriori");
  SetNumber(L, t, "edge_var1", d.edge_var1);
  SetNumber(L, t, "edge_var2", d.edge_var2);
}

// How the flight ran the detector, from :detect's options (checked; errors name the field).
struct FlightArgs {
  bool inside = false;
  bool sees_black = false;  // mode = "sensitivity"
  std::optional<double> building_direction;
};

// opts.mode, opts.building_direction and opts.verified_open of the options table at `arg`.
FlightArgs ReadFlightArgs(lua_State* L, int arg, LidarDetectorUd* d, bool inside) {
  FlightArgs f;
  f.inside = inside;
  d->verified_open.clear();
  if (lua_isnoneornil(L, arg)) return f;
  if (lua_getfield(L, arg, "mode") != LUA_TNIL) {
    const char* m = lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : nullptr;
    if (m && std::strcmp(m, "sensitivity") == 0) {
      f.sees_black = true;
    } else if (!m || std::strcmp(m, "stability") != 0) {
      luaL_argerror(L, arg, lua_pushfstring(L, "opts.mode: expected \"sensitivity\" or \"stability\", got %s",
                                            m ? m : luaL_typename(L, -1)));
    }
  }
  lua_pop(L, 1);
  if (lua_getfield(L, arg, "building_direction") != LUA_TNIL) {
    if (lua_type(L, -1) != LUA_TNUMBER || !std::isfinite(lua_tonumber(L, -1)))
      luaL_argerror(L, arg, lua_pushfstring(L, "opts.building_direction: expected a finite number [rad], got %s",
                                            luaL_typename(L, -1)));
    f.building_direction = lua_tonumber(L, -1);
  }
  lua_pop(L, 1);
  if (lua_getfield(L, arg, "verified_open") != LUA_TNIL) {
    if (!lua_istable(L, -1))
      luaL_argerror(L, arg, lua_pushfstring(L, "opts.verified_open: expected a list of {x, y, z}, got %s",
                                            luaL_typename(L, -1)));
    const int t = lua_gettop(L);
    const lua_Integer n = static_cast<lua_Integer>(lua_rawlen(L, t));
    if (n > kMaxVerifiedOpen)
      luaL_argerror(L, arg, lua_pushfstring(L, "opts.verified_open: at most %d centres, got %d",
                                            static_cast<int>(kMaxVerifiedOpen), static_cast<int>(n)));
    for (lua_Integer i = 1; i <= n; ++i) {
      if (lua_rawgeti(L, t, i) != LUA_TTABLE)
        luaL_argerror(L, arg, lua_pushfstring(L, "opts.verified_open[%d]: expected {x, y, z}, got %s",
                                              static_cast<int>(i), luaL_typename(L, -1)));
      double v[3];
      const char* keys[3] = {"x", "y", "z"};
      for (int k = 0; k < 3; ++k) {
        lua_getfield(L, -1, keys[k]);
        if (lua_type(L, -1) != LUA_TNUMBER || !std::isfinite(lua_tonumber(L, -1)))
          luaL_argerror(L, arg, lua_pushfstring(L, "opts.verified_open[%d].%s: expected a finite number [m], got %s",
                                                static_cast<int>(i), keys[k], luaL_typename(L, -1)));
        v[k] = lua_tonumber(L, -1);
        lua_pop(L, 1);
      }
      d->verified_open.emplace_back(v[0], v[1], v[2]);
      lua_pop(L, 1);
    }
  }
  lua_pop(L, 1);
  return f;
}

// detector:detect(scan, pose [, {inside = false, mode = "stability", building_direction,
//                                 verified_open = {{x, y, z}, ...}, estimates = ctx.windows}]) -> list
// With estimates, pairs are linked to them (Alg. 3); with a-priori windows, found
// standalone (Alg. 4) and, in a sensitivity-mode scan outside, in the facade lines of the
// detector's earlier stability-mode scans outside (DetectInSunlitFacade); both when both
// are given. The context, the facade lines and the filter of each run are
// EnginePipeline::OnScan's (FlightScanContext, FacadeLines, FilterFlightDetections).
int LidarDetectL(lua_State* L) {
  LidarDetectorUd* d = CheckLidar(L);
  const LaserScan& scan = CheckScan(L, 2);
  const Pose pose = PoseArg(L, 3);
  bool inside = false;
  ReadOptions(L, 4, {Bool("inside", &inside)}, {"estimates", "mode", "building_direction", "verified_open"});
  const FlightArgs f = ReadFlightArgs(L, 4, d, inside);
  const LidarScanContext ctx = FlightScanContext(pose, f.inside, f.building_direction, f.sees_black, &d->verified_open);
  d->estimates.clear();
  if (!lua_isnoneornil(L, 4) && lua_getfield(L, 4, "estimates") == LUA_TTABLE) {
    const int t = lua_gettop(L);
    for (lua_Integer i = 1; lua_rawgeti(L, t, i) == LUA_TTABLE; ++i) {
      const int w = lua_gettop(L);
      EstimateForLinking e;
      e.id = static_cast<int>(NumberField(L, w, "id", 4));
      e.geometry.center = {NumberField(L, w, "x", 4), NumberField(L, w, "y", 4), NumberField(L, w, "z", 4)};
      e.geometry.yaw = NumberField(L, w, "yaw", 4);
      e.geometry.width = NumberField(L, w, "width", 4);
      e.geometry.height = NumberField(L, w, "height", 4);
      d->estimates.push_back(e);
      lua_pop(L, 1);
    }
    lua_pop(L, 2);
  }
  d->out.clear();
  d->gaps.clear();
  const bool outdoor_outside = !f.inside && !f.sees_black;
  if (outdoor_outside) d->facade.NextScan();
  if (!d->detector.ProcessScan(scan)) {
    lua_pushnil(L);
    lua_pushstring(L, ToString(d->detector.stats().last_rejection));
    return 2;
  }
  if (outdoor_outside) d->facade.AddScan(d->detector.scan(), d->detector.segments(), pose);
  auto run = [&](bool standalone) {
    FilterFlightDetections(d->detector, pose, f.inside, f.sees_black, standalone, d->verified_open, d->opening,
                           &d->run, standalone ? &d->gaps : &d->link_gaps, &d->scratch, &d->opening_stats,
                           &d->seen_through);
    d->out.insert(d->out.end(), d->run.begin(), d->run.end());
  };
  if (!d->estimates.empty()) {
    d->run.clear();
    d->detector.LinkToEstimates(d->estimates, ctx, &d->run);
    run(false);
  }
  if (!d->apriori.empty()) {
    d->run.clear();
    d->detector.DetectStandalone(d->apriori, ctx, &d->run);
    if (!f.inside && f.sees_black) d->detector.DetectInSunlitFacade(d->apriori, ctx, d->facade.lines(), &d->run);
    run(true);
  }
  lua_createtable(L, static_cast<int>(d->out.size()), 0);
  for (std::size_t i = 0; i < d->out.size(); ++i) {
    PushLidarDetection(L, d->out[i]);
    lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
  }
  return 1;
}

// detector:dark_gaps() -> the last scan's dark gaps (as detections): pairs Alg. 4 refused
// only for their missing returns (a black cover, or a window the scan could not see
// through), as the pipeline hands them to its dark-gap verifier.
int LidarDarkGapsL(lua_State* L) {
  LidarDetectorUd* d = CheckLidar(L);
  lua_createtable(L, static_cast<int>(d->gaps.size()), 0);
  for (std::size_t i = 0; i < d->gaps.size(); ++i) {
    PushLidarDetection(L, d->gaps[i]);
    lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
  }
  return 1;
}

// detector:candidates() -> number of edge candidates in the last scan
int LidarCandidatesL(lua_State* L) {
  lua_pushinteger(L, static_cast<lua_Integer>(CheckLidar(L)->detector.candidates().size()));
  return 1;
}

int LidarToStringL(lua_State* L) {
  LidarDetectorUd* d = CheckLidar(L);
  lua_pushfstring(L, "uavm.LidarDetector(%d a-priori windows, %d scans)", static_cast<int>(d->apriori.size()),
                  static_cast<int>(d->detector.stats().scans));
  return 1;
}

// --- DepthDetector --------------------------------------------------------------------

constexpr const char* kDepthMeta = "uavm.DepthDetector";

struct DepthDetectorUd {
  DepthWindowDetector detector;
  DepthImage image;
  std::vector<DepthWindowDetection> out;
};

std::size_t GrownBytes(const DepthDetectorUd& d) { return d.image.depth.capacity() * sizeof(float); }

int NewDepthDetectorL(lua_State* L) {
  DepthDetectorParams p;
  ReadDescribedOptions(L, 1, &p);
  NewObject<DepthDetectorUd>(L, kDepthMeta)->detector = DepthWindowDetector(p);
  return 1;
}

DepthDetectorUd* CheckDepth(lua_State* L) { return static_cast<DepthDetectorUd*>(luaL_checkudata(L, 1, kDepthMeta)); }

// detector:detect({width, height, depth = {row-major metres, 0 = no data}},
//                 {fx, fy, cx, cy}, pose) -> list of {x, y, z, nx, ny, nz, width, height, distance, valid = {...}}
int DepthDetectL(lua_State* L) {
  DepthDetectorUd* d = CheckDepth(L);
  luaL_checktype(L, 2, LUA_TTABLE);
  const double w = NumberField(L, 2, "width", 2), h = NumberField(L, 2, "height", 2);
  luaL_argcheck(L, w >= 1 && h >= 1 && w == std::floor(w) && h == std::floor(h), 2, "width and height must be whole numbers >= 1");
  luaL_argcheck(L, w <= 10000 && h <= 10000 && w * h <= 1e7, 2, "width and height must be at most 10000 and width * height at most 10^7");
  d->image.width = static_cast<int>(w);
  d->image.height = static_cast<int>(h);
  if (lua_getfield(L, 2, "depth") != LUA_TTABLE) return luaL_argerror(L, 2, "field 'depth' must be a list of numbers");
  const lua_Integer n = static_cast<lua_Integer>(lua_rawlen(L, -1));
  if (n != static_cast<lua_Integer>(w * h))
    return luaL_argerror(L, 2, lua_pushfstring(L, "depth has %d values, width * height is %d", static_cast<int>(n), static_cast<int>(w * h)));
  if (static_cast<std::size_t>(n) > d->image.depth.capacity())
    Sandbox::ChargeOrRaise(L, (static_cast<std::size_t>(n) - d->image.depth.capacity()) * sizeof(float), "a depth image");
  d->image.depth.reserve(static_cast<std::size_t>(n));  // exactly what was charged
  d->image.depth.resize(static_cast<std::size_t>(n));
  for (lua_Integer i = 1; i <= n; ++i) {
    lua_rawgeti(L, -1, i);
    d->image.depth[static_cast<std::size_t>(i - 1)] = static_cast<float>(lua_tonumber(L, -1));
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  luaL_checktype(L, 3, LUA_TTABLE);
  CameraIntrinsics k;
  k.fx = NumberField(L, 3, "fx", 3);
  k.fy = NumberField(L, 3, "fy", 3);
  k.cx = NumberField(L, 3, "cx", 3);
  k.cy = NumberField(L, 3, "cy", 3);
  const CameraPose camera = CameraPose::FromUav(PoseArg(L, 4));
  if (!d->detector.Detect(d->image, k, camera, &d->out)) {
    lua_pushnil(L);
    lua_pushstring(L, "frame refused");
    return 2;
  }
  lua_createtable(L, static_cast<int>(d->out.size()), 0);
  for (std::size_t i = 0; i < d->out.size(); ++i) {
    const DepthWindowDetection& det = d->out[i];
    lua_createtable(L, 0, 10);
    const int t = lua_gettop(L);
    SetNumber(L, t, "x", det.center.x());
    SetNumber(L, t, "y", det.center.y());
    SetNumber(L, t, "z", det.center.z());
    SetNumber(L, t, "nx", det.normal.x());
    SetNumber(L, t, "ny", det.normal.y());
    SetNumber(L, t, "nz", det.normal.z());
    SetNumber(L, t, "width", det.width);
    SetNumber(L, t, "height", det.height);
    SetNumber(L, t, "distance", det.distance);
    lua_createtable(L, 0, 4);
    for (const auto& [name, v] : {std::pair<const char*, bool>{"top", det.valid.top}, {"left", det.valid.left},
                                  {"right", det.valid.right}, {"bottom", det.valid.bottom}}) {
      lua_pushboolean(L, v);
      lua_setfield(L, -2, name);
    }
    lua_setfield(L, t, "valid");
    lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
  }
  return 1;
}

int DepthToStringL(lua_State* L) {
  CheckDepth(L);
  lua_pushliteral(L, "uavm.DepthDetector");
  return 1;
}

// --- WindowEstimator ------------------------------------------------------------------

constexpr const char* kEstimatorMeta = "uavm.WindowEstimator";

struct EstimatorUd {
  std::optional<WindowEstimator> estimator;
};

// Its queues are reserved at max_queued (bounded by the parameter's description).
std::size_t QueueBytes(const WindowEstimatorParams& p) {
  return 4 * static_cast<std::size_t>(std::max(1, p.max_queued)) * sizeof(LidarWindowDetection);
}
std::size_t GrownBytes(const EstimatorUd& e) { return e.estimator ? QueueBytes(e.estimator->params()) : 0; }

int NewWindowEstimatorL(lua_State* L) {
  WindowEstimatorParams p;
  ReadDescribedOptions(L, 1, &p, {"mode", "apriori"});
  EstimationMode mode = EstimationMode::kLidarApriori;
  if (!lua_isnoneornil(L, 1) && lua_getfield(L, 1, "mode") != LUA_TNIL) {
    const char* name = lua_tostring(L, -1);
    const auto m = name ? ParseEstimationMode(name) : std::nullopt;
    if (!m) return luaL_argerror(L, 1, "option 'mode' must be \"realsense+lidar\", \"realsense+lidar+apriori\" or \"lidar+apriori\"");
    mode = *m;
    lua_pop(L, 1);
  }
  std::vector<AprioriWindow> apriori = AprioriField(L, 1);
  EstimatorUd* e = NewObject<EstimatorUd>(L, kEstimatorMeta);
  Sandbox::ChargeOrRaise(L, QueueBytes(p), "a uavm.WindowEstimator's queues");
  e->estimator.emplace(mode, p, std::move(apriori));
  return 1;
}

WindowEstimator& CheckEstimator(lua_State* L) {
  return *static_cast<EstimatorUd*>(luaL_checkudata(L, 1, kEstimatorMeta))->estimator;
}

// estimator:add(detections): LiDAR detections from LidarDetector:detect (x1, y1, x2, y2,
// z, scan_z, ...) or depth detections from DepthDetector:detect (nx, ny, nz, valid, ...).
int EstimatorAddL(lua_State* L) {
  WindowEstimator& e = CheckEstimator(L);
  luaL_checktype(L, 2, LUA_TTABLE);
  for (lua_Integer i = 1; lua_rawgeti(L, 2, i) == LUA_TTABLE; ++i) {
    const int t = lua_gettop(L);
    if (lua_getfield(L, t, "x1") != LUA_TNIL) {
      lua_pop(L, 1);
      LidarWindowDetection d;
      d.e1 = {NumberField(L, t, "x1", 2), NumberField(L, t, "y1", 2)};
      d.e2 = {NumberField(L, t, "x2", 2), NumberField(L, t, "y2", 2)};
      d.z = NumberField(L, t, "z", 2);
      d.scan_z = NumberField(L, t, "scan_z", 2, d.z);
      d.estimate_id = static_cast<int>(NumberField(L, t, "estimate_id", 2, -1.0));
      d.apriori_index = static_cast<int>(NumberField(L, t, "apriori", 2, 0.0)) - 1;
      d.edge_var1 = NumberField(L, t, "edge_var1", 2, 0.0);
      d.edge_var2 = NumberField(L, t, "edge_var2", 2, 0.0);
      e.AddLidarDetection(d);
    } else {
      lua_pop(L, 1);
      DepthWindowDetection d;
      d.center = {NumberField(L, t, "x", 2), NumberField(L, t, "y", 2), NumberField(L, t, "z", 2)};
      d.normal = Eigen::Vector3d(NumberField(L, t, "nx", 2), NumberField(L, t, "ny", 2), NumberField(L, t, "nz", 2)).normalized();
      d.width = NumberField(L, t, "width", 2);
      d.height = NumberField(L, t, "height", 2);
      d.distance = NumberField(L, t, "distance", 2, 0.0);
      if (lua_getfield(L, t, "valid") == LUA_TTABLE) {
        const int v = lua_gettop(L);
        auto flag = [&](const char* k) {
          lua_getfield(L, v, k);
          const bool b = lua_toboolean(L, -1);
          lua_pop(L, 1);
          return b;
        };
        d.valid = {flag("top"), flag("left"), flag("right"), flag("bottom")};
      } else {
        d.valid = {true, true, true, true};
      }
      lua_pop(L, 1);
      // Corners from the centre, normal and size (the estimator initialises from them).
      const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d right = d.normal.cross(up).normalized();
      const Eigen::Vector3d hw = 0.5 * d.width * right, hh = 0.5 * d.height * up;
      d.corners = {d.center - hw + hh, d.center + hw + hh, d.center + hw - hh, d.center - hw - hh};
      e.AddDepthDetection(d);
    }
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  return 0;
}

// estimator:step(uav_point, t)
int EstimatorStepL(lua_State* L) {
  WindowEstimator& e = CheckEstimator(L);
  luaL_checktype(L, 2, LUA_TTABLE);
  const Eigen::Vector3d uav(NumberField(L, 2, "x", 2), NumberField(L, 2, "y", 2), NumberField(L, 2, "z", 2));
  e.Step(uav, luaL_checknumber(L, 3));
  return 0;
}

int EstimatorEstimatesL(lua_State* L) {
  const WindowEstimator& e = CheckEstimator(L);
  lua_createtable(L, static_cast<int>(e.estimates().size()), 0);
  for (std::size_t i = 0; i < e.estimates().size(); ++i) {
    lua_newtable(L);
    SetEstimateFields(L, lua_gettop(L), e.estimates()[i]);
    lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
  }
  return 1;
}

int EstimatorBestL(lua_State* L) {
  const WindowEstimate* b = CheckEstimator(L).Best();
  if (!b) return 0;
  lua_newtable(L);
  SetEstimateFields(L, lua_gettop(L), *b);
  return 1;
}

int EstimatorToStringL(lua_State* L) {
  const WindowEstimator& e = CheckEstimator(L);
  lua_pushfstring(L, "uavm.WindowEstimator(%s, %d estimates)", ToString(e.mode()), static_cast<int>(e.estimates().size()));
  return 1;
}

// --- AltitudeFilter -------------------------------------------------------------------

constexpr const char* kAltitudeMeta = "uavm.AltitudeFilter";

int NewAltitudeFilterL(lua_State* L) {
  AltitudeFilterParams p;
  ReadDescribedOptions(L, 1, &p);
  *NewObject<AltitudeFilter>(L, kAltitudeMeta) = AltitudeFilter(p);
  return 1;
}

AltitudeFilter& CheckAltitude(lua_State* L) { return *static_cast<AltitudeFilter*>(luaL_checkudata(L, 1, kAltitudeMeta)); }

// filter:update(lower, upper [, roll, pitch]) -> altitude (nil before the first reading)
int AltitudeUpdateL(lua_State* L) {
  AltitudeFilter& f = CheckAltitude(L);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double lower = lua_isnil(L, 2) ? nan : luaL_checknumber(L, 2);
  const double upper = lua_isnoneornil(L, 3) ? nan : luaL_checknumber(L, 3);
  const double out = f.Update(lower, upper, luaL_optnumber(L, 4, 0.0), luaL_optnumber(L, 5, 0.0));
  if (std::isnan(out)) return 0;
  lua_pushnumber(L, out);
  return 1;
}

int AltitudeSetInsideL(lua_State* L) {
  AltitudeFilter& f = CheckAltitude(L);
  luaL_checktype(L, 2, LUA_TBOOLEAN);
  f.SetInside(lua_toboolean(L, 2));
  return 0;
}

int AltitudeOutputL(lua_State* L) {
  const double out = CheckAltitude(L).output();
  if (std::isnan(out)) return 0;
  lua_pushnumber(L, out);
  return 1;
}

int AltitudeToStringL(lua_State* L) {
  const AltitudeFilter& f = CheckAltitude(L);
  lua_pushfstring(L, "uavm.AltitudeFilter(%s, output %f m)", f.inside() ? "inside" : "outside", f.output());
  return 1;
}

// --- line -----------------------------------------------------------------------------

// uavm.line(from, to [, {speed, dt, heading, face, altitude}]) -> {dt = , {x, y, z, heading}, ...}
int LineL(lua_State* L) {
  const Pose from = PoseArg(L, 1);
  luaL_checktype(L, 2, LUA_TTABLE);
  const Eigen::Vector3d to(NumberField(L, 2, "x", 2), NumberField(L, 2, "y", 2), NumberField(L, 2, "z", 2));
  LineTrajectoryParams p;
  double heading = from.yaw, altitude = 0;
  bool has_altitude = false;
  ReadOptions(L, 3, {Num("speed", &p.v_des), Num("dt", &p.dt), Num("heading", &heading), Num("altitude", &altitude)},
              {"face"});
  HeadingRule rule = HeadingRule::Fixed(heading);
  if (!lua_isnoneornil(L, 3)) {
    lua_getfield(L, 3, "altitude");
    has_altitude = !lua_isnil(L, -1);
    lua_pop(L, 1);
    if (lua_getfield(L, 3, "face") == LUA_TTABLE) {
      const int f = lua_gettop(L);
      rule = HeadingRule::Facing({NumberField(L, f, "x", 3), NumberField(L, f, "y", 3)});
    }
    lua_pop(L, 1);
  }
  if (has_altitude) p.constant_altitude = altitude;
  TrajectoryReference ref;
  if (!SampleLineTrajectory(from.position, to, rule, p, &ref))
    return luaL_error(L, "uavm.line: points, speed and dt must be finite, speed and dt > 0");
  lua_createtable(L, ref.size, 1);
  SetNumber(L, lua_gettop(L), "dt", ref.dt);
  for (int i = 0; i < ref.size; ++i) {
    lua_createtable(L, 0, 4);
    const int t = lua_gettop(L);
    SetNumber(L, t, "x", ref.points[i].x);
    SetNumber(L, t, "y", ref.points[i].y);
    SetNumber(L, t, "z", ref.points[i].z);
    SetNumber(L, t, "heading", ref.points[i].heading);
    lua_rawseti(L, -2, i + 1);
  }
  return 1;
}

}  // namespace

void SetEstimateFields(lua_State* L, int w, const WindowEstimate& e) {
  w = lua_absindex(L, w);
  lua_pushstring(L, "id");
  lua_pushinteger(L, e.id);
  lua_rawset(L, w);
  SetNumber(L, w, "x", e.x[kCx]);
  SetNumber(L, w, "y", e.x[kCy]);
  SetNumber(L, w, "z", e.x[kCz]);
  SetNumber(L, w, "yaw", e.x[kPhi]);
  SetNumber(L, w, "width", e.x[kWidth]);
  SetNumber(L, w, "height", e.x[kHeight]);
  SetNumber(L, w, "var_x", e.P(kCx, kCx));
  SetNumber(L, w, "var_y", e.P(kCy, kCy));
  SetNumber(L, w, "updated", e.last_correction_time);
  lua_pushstring(L, "detections");
  lua_pushinteger(L, e.detections);
  lua_rawset(L, w);
  lua_pushstring(L, "safe");
  lua_pushboolean(L, e.safe);
  lua_rawset(L, w);
  // nil unless several a-priori windows share the estimate (WindowEstimate::probe_lo).
  for (const auto& [key, v] : {std::pair<const char*, double>{"probe_lo", e.probe_lo}, {"probe_hi", e.probe_hi}}) {
    lua_pushstring(L, key);
    if (std::isfinite(v)) lua_pushnumber(L, v); else lua_pushnil(L);
    lua_rawset(L, w);
  }
}

void DefineClass(lua_State* L, const char* meta, const luaL_Reg* methods, lua_CFunction gc, lua_CFunction tostring,
                 lua_CFunction len) {
  if (!luaL_newmetatable(L, meta)) {
    lua_pop(L, 1);
    return;
  }
  lua_newtable(L);  // (luaL_newlib needs an array, not a pointer)
  luaL_setfuncs(L, methods, 0);
  lua_setfield(L, -2, "__index");
  lua_pushcfunction(L, gc);
  lua_setfield(L, -2, "__gc");
  lua_pushcfunction(L, tostring);
  lua_setfield(L, -2, "__tostring");
  lua_pushstring(L, meta);  // getmetatable(object) gives the class name: __gc and the
  lua_setfield(L, -2, "__metatable");  // methods table are the engine's, not the script's
  if (len) {
    lua_pushcfunction(L, len);
    lua_setfield(L, -2, "__len");
  }
  lua_pop(L, 1);
}

void PushPose(lua_State* L, const Pose& p) {
  lua_createtable(L, 0, 4);
  const int t = lua_gettop(L);
  SetNumber(L, t, "x", p.position.x());
  SetNumber(L, t, "y", p.position.y());
  SetNumber(L, t, "z", p.position.z());
  SetNumber(L, t, "yaw", p.yaw);
}

LaserScan* PushNewScan(lua_State* L) {
  return NewObject<LaserScan>(L, kScanMeta);
}

void RegisterEngineObjects(lua_State* L) {
  static const luaL_Reg scan[] = {{"size", ScanSizeL}, {"range", ScanRangeL}, {"bearing", ScanBearingL},
                                  {"nearest", ScanNearestL}, {nullptr, nullptr}};
  DefineClass(L, kScanMeta, scan, Gc<LaserScan>, ScanToStringL, ScanSizeL);
  static const luaL_Reg lidar[] = {{"detect", LidarDetectL},
                                     {"dark_gaps", LidarDarkGapsL},
                                     {"candidates", LidarCandidatesL},
                                     {nullptr, nullptr}};
  DefineClass(L, kLidarMeta, lidar, Gc<LidarDetectorUd>, LidarToStringL);
  static const luaL_Reg depth[] = {{"detect", DepthDetectL}, {nullptr, nullptr}};
  DefineClass(L, kDepthMeta, depth, Gc<DepthDetectorUd>, DepthToStringL);
  static const luaL_Reg est[] = {{"add", EstimatorAddL}, {"step", EstimatorStepL}, {"estimates", EstimatorEstimatesL},
                                 {"best", EstimatorBestL}, {nullptr, nullptr}};
  DefineClass(L, kEstimatorMeta, est, Gc<EstimatorUd>, EstimatorToStringL);
  static const luaL_Reg alt[] = {{"update", AltitudeUpdateL}, {"set_inside", AltitudeSetInsideL},
                                 {"output", AltitudeOutputL}, {nullptr, nullptr}};
  DefineClass(L, kAltitudeMeta, alt, Gc<AltitudeFilter>, AltitudeToStringL);
  static const luaL_Reg fns[] = {{"Scan", NewScanL},
                                 {"LidarDetector", NewLidarDetectorL},
                                 {"DepthDetector", NewDepthDetectorL},
                                 {"WindowEstimator", NewWindowEstimatorL},
                                 {"AltitudeFilter", NewAltitudeFilterL},
                                 {"line", LineL},
                                 {nullptr, nullptr}};
  luaL_setfuncs(L, fns, 0);
}

}  // namespace uavm::lua
