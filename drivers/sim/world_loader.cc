// world_loader.cc — Lua world files into World, with every key accounted for.
#include "drivers/sim/world_loader.h"

#include <lua5.4/lua.hpp>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <vector>

namespace uavm::sim {

namespace {

constexpr int kInstructionBudget = 50'000'000;  // a world file that runs longer is stuck
// Every read of the world's tables is raw: a table with a raising or endless __index,
// __len or __pairs runs nothing here (the file ran under its budget; its tables are data).
void RawField(lua_State* L, int idx, const char* key) {
  idx = lua_absindex(L, idx);
  lua_pushstring(L, key);
  lua_rawget(L, idx);
}

std::string Describe(lua_State* L, int idx) {
  switch (lua_type(L, idx)) {
    case LUA_TNUMBER: {
      std::ostringstream s;
      s << lua_tonumber(L, idx);
      return s.str();
    }
    case LUA_TSTRING: return std::string("'") + lua_tostring(L, idx) + "'";
    case LUA_TBOOLEAN: return lua_toboolean(L, idx) ? "true" : "false";
    default: return luaL_typename(L, idx);
  }
}

// Reads one Lua table, remembering which keys were used; Finish() refuses the rest.
class Reader {
 public:
  Reader(lua_State* L, int idx, std::string path, std::string file)
      : L_(L), idx_(lua_absindex(L, idx)), path_(std::move(path)), file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw WorldError(file_ + ": " + Path(key) + ": " + what);
  }
  std::string Path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  bool Has(const char* key) {
    used_.insert(key);
    RawField(L_, idx_, key);
    const bool has = !lua_isnil(L_, -1);
    lua_pop(L_, 1);
    return has;
  }

  double Number(const char* key, std::optional<double> def, const char* constraint = nullptr,
                const std::function<bool(double)>& ok = nullptr) {
    used_.insert(key);
    RawField(L_, idx_, key);
    if (lua_isnil(L_, -1)) {
      lua_pop(L_, 1);
      if (!def) Fail(key, std::string("missing (a number") + (constraint ? std::string(" ") + constraint : "") + ")");
      return *def;
    }
    if (!lua_isnumber(L_, -1) || lua_type(L_, -1) != LUA_TNUMBER) {
      const std::string got = Describe(L_, -1);
      lua_pop(L_, 1);
      Fail(key, "expected a number, got " + got);
    }
    const double v = lua_tonumber(L_, -1);
    lua_pop(L_, 1);
    if (!std::isfinite(v) || (ok && !ok(v))) {
      std::ostringstream s;
      s << "expected a number " << (constraint ? constraint : "that is finite") << ", got " << v;
      Fail(key, s.str());
    }
    return v;
  }

  bool Bool(const char* key, bool def) {
    used_.insert(key);
    RawField(L_, idx_, key);
    if (lua_isnil(L_, -1)) {
      lua_pop(L_, 1);
      return def;
    }
    if (!lua_isboolean(L_, -1)) {
      const std::string got = Describe(L_, -1);
      lua_pop(L_, 1);
      Fail(key, "expected true or false, got " + got);
    }
    const bool v = lua_toboolean(L_, -1);
    lua_pop(L_, 1);
    return v;
  }

  std::string String(const char* key, std::optional<std::string> def, const std::vector<std::string>& allowed = {}) {
    used_.insert(key);
    RawField(L_, idx_, key);
    if (lua_isnil(L_, -1)) {
      lua_pop(L_, 1);
      if (!def) Fail(key, "missing (a string)");
      return *def;
    }
    if (lua_type(L_, -1) != LUA_TSTRING) {
      const std::string got = Describe(L_, -1);
      lua_pop(L_, 1);
      Fail(key, "expected a string, got " + got);
    }
    std::string v = lua_tostring(L_, -1);
    lua_pop(L_, 1);
    if (!allowed.empty()) {
      bool found = false;
      std::string list;
      for (const auto& a : allowed) {
        found = found || a == v;
        list += (list.empty() ? "'" : ", '") + a + "'";
      }
      if (!found) Fail(key, "expected one of " + list + ", got '" + v + "'");
    }
    return v;
  }

  // A list of exactly three numbers.
  Eigen::Vector3d Vec3(const char* key, std::optional<Eigen::Vector3d> def = std::nullopt,
                       const char* constraint = nullptr, const std::function<bool(double)>& ok = nullptr) {
    return Vec<3>(key, def, constraint, ok);
  }
  // A list of exactly two numbers.
  Eigen::Vector2d Vec2(const char* key, std::optional<Eigen::Vector2d> def = std::nullopt,
                       const char* constraint = nullptr, const std::function<bool(double)>& ok = nullptr) {
    return Vec<2>(key, def, constraint, ok);
  }

  template <int N>
  Eigen::Matrix<double, N, 1> Vec(const char* key, std::optional<Eigen::Matrix<double, N, 1>> def,
                                  const char* constraint, const std::function<bool(double)>& ok) {
    const std::string what = N == 3 ? "a list of three numbers {x, y, z}" : "a list of two numbers {x, y}";
    used_.insert(key);
    RawField(L_, idx_, key);
    if (lua_isnil(L_, -1)) {
      lua_pop(L_, 1);
      if (!def) Fail(key, "missing (" + what + ")");
      return *def;
    }
    if (!lua_istable(L_, -1) || lua_rawlen(L_, -1) != static_cast<lua_Unsigned>(N)) {
      const std::string got = Describe(L_, -1);
      lua_pop(L_, 1);
      Fail(key, "expected " + what + ", got " + got);
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 1; i <= N; ++i) {
      lua_rawgeti(L_, -1, i);
      if (lua_type(L_, -1) != LUA_TNUMBER || !std::isfinite(lua_tonumber(L_, -1)) ||
          (ok && !ok(lua_tonumber(L_, -1)))) {
        const std::string got = Describe(L_, -1);
        lua_pop(L_, 2);
        Fail(std::string(key) + "[" + std::to_string(i) + "]",
             std::string("expected a number") + (constraint ? std::string(" ") + constraint : "") + ", got " + got);
      }
      v[i - 1] = lua_tonumber(L_, -1);
      lua_pop(L_, 1);
    }
    // Extra keys in the vector table (e.g. {1, 2, 3, x = 4}) are mistakes too.
    lua_pushnil(L_);
    while (lua_next(L_, -2)) {
      lua_pop(L_, 1);
      if (!lua_isinteger(L_, -1) || lua_tointeger(L_, -1) < 1 || lua_tointeger(L_, -1) > N) {
        const std::string got = Describe(L_, -1);
        lua_pop(L_, 2);
        Fail(key, "unexpected entry " + got + " in " + what);
      }
    }
    lua_pop(L_, 1);
    return v;
  }

  // A nested table (optional).
  template <typename F>
  bool Table(const char* key, F&& read) {
    used_.insert(key);
    RawField(L_, idx_, key);
    if (lua_isnil(L_, -1)) {
      lua_pop(L_, 1);
      return false;
    }
    if (!lua_istable(L_, -1)) {
      const std::string got = Describe(L_, -1);
      lua_pop(L_, 1);
      Fail(key, "expected a table, got " + got);
    }
    Reader sub(L_, -1, Path(key), file_);
    read(sub);
    sub.Finish();
    lua_pop(L_, 1);
    return true;
  }

  // A list of tables: read(element_reader, index starting at 1).
  template <typename F>
  void List(const char* key, F&& read, int max_count = 1000) {
    used_.insert(key);
    RawField(L_, idx_, key);
    if (lua_isnil(L_, -1)) {
      lua_pop(L_, 1);
      return;
    }
    if (!lua_istable(L_, -1)) {
      const std::string got = Describe(L_, -1);
      lua_pop(L_, 1);
      Fail(key, "expected a list of tables, got " + got);
    }
    // Raw length: a world's table runs no metamethod here.
    const auto n = static_cast<lua_Integer>(lua_rawlen(L_, -1));
    if (n > max_count) {
      lua_pop(L_, 1);
      Fail(key, std::to_string(n) + " entries is more than " + std::to_string(max_count));
    }
    // Keys other than 1..n mean a mistake like walls = { w1 = {...} }.
    lua_pushnil(L_);
    while (lua_next(L_, -2)) {
      lua_pop(L_, 1);
      if (!lua_isinteger(L_, -1) || lua_tointeger(L_, -1) < 1 || lua_tointeger(L_, -1) > n) {
        const std::string got = Describe(L_, -1);
        lua_pop(L_, 2);
        Fail(key, "expected a list; found the key " + got);
      }
    }
    for (lua_Integer i = 1; i <= n; ++i) {
      lua_rawgeti(L_, -1, i);
      const std::string where = std::string(key) + "[" + std::to_string(i) + "]";
      if (!lua_istable(L_, -1)) {
        const std::string got = Describe(L_, -1);
        lua_pop(L_, 2);
        Fail(where, "expected a table, got " + got);
      }
      Reader element(L_, -1, Path(where), file_);
      read(element, static_cast<int>(i));
      element.Finish();
      lua_pop(L_, 1);
    }
    lua_pop(L_, 1);
  }

  void Finish() {
    lua_pushnil(L_);
    while (lua_next(L_, idx_)) {
      lua_pop(L_, 1);
      const bool string_key = lua_type(L_, -1) == LUA_TSTRING;
      const std::string k = string_key ? lua_tostring(L_, -1) : Describe(L_, -1);
      if (!string_key || !used_.count(k)) {
        std::string known;
        for (const auto& u : used_) known += (known.empty() ? "" : ", ") + u;
        lua_pop(L_, 1);
        throw WorldError(file_ + ": " + Path(k) + ": unknown key" + (known.empty() ? "" : " (known here: " + known + ")"));
      }
    }
  }

 private:
  lua_State* L_;
  int idx_;
  std::string path_, file_;
  std::set<std::string> used_;
};

// Ranges of everything a world gives (a world that passes them cannot make the simulator
// exhaust memory or lose precision: docs/fuzzing.md).
constexpr double kMaxCoordinate = 1e4;  // [m] positions, offsets, bounds
constexpr double kMaxSize = 1000.0;     // [m] box sizes, opening widths and heights
constexpr double kMaxYaw = 100.0;       // [rad]
constexpr double kMaxDensity = 1000.0;  // [1/m] smoke
constexpr int kMaxBoxes = 20000;        // walls, floors, ceilings, obstacles (each list)
constexpr int kMaxOpenings = 1000;      // per wall
constexpr int kMaxSmoke = 1000;
constexpr int kMaxApriori = 100;
constexpr std::size_t kMemoryCap = std::size_t{256} << 20;  // [bytes] the world file's Lua heap

const auto kCoordinate = [](double v) { return std::abs(v) <= kMaxCoordinate; };
const auto kSize = [](double v) { return v > 0.0 && v <= kMaxSize; };
const auto kYaw = [](double v) { return std::abs(v) <= kMaxYaw; };
constexpr const char* kCoordinateText = "in [-10000, 10000] m";
constexpr const char* kSizeText = "in (0, 1000] m";
constexpr const char* kYawText = "in [-100, 100] rad";

Surface ReadSurface(Reader& r) {
  const std::string s = r.String("surface", std::string("white"), {"white", "dark", "black"});
  return s == "white" ? Surface::kWhite : s == "dark" ? Surface::kDark : Surface::kBlack;
}

Box ReadBox(Reader& r, bool with_surface = true) {
  Box b;
  b.center = r.Vec3("center", std::nullopt, kCoordinateText, kCoordinate);
  b.size = r.Vec3("size", std::nullopt, kSizeText, kSize);
  b.yaw = r.Number("yaw", 0.0, kYawText, kYaw);
  if (with_surface) {
    b.surface = ReadSurface(r);
    b.sunlit = r.Bool("sunlit", false);
  }
  return b;
}

World ReadWorld(lua_State* L, const std::string& file) {
  World w;
  w.source = file;
  Reader root(L, -1, "", file);
  w.name = root.String("name", std::string("unnamed"));
  w.sun = root.Bool("sun", false);
  int openings = 0;  // over all walls: each one splits its wall into more solids
  root.List("walls", [&](Reader& r, int i) {
    Wall wall;
    wall.box = ReadBox(r);
    r.List("openings", [&](Reader& o, int k) {
      Opening op;
      op.name = o.String("name", "walls[" + std::to_string(i) + "].openings[" + std::to_string(k) + "]");
      op.offset = o.Number("offset", 0.0, kCoordinateText, kCoordinate);
      op.z = o.Number("z", std::nullopt, kCoordinateText, kCoordinate);
      op.width = o.Number("width", std::nullopt, kSizeText, kSize);
      op.height = o.Number("height", std::nullopt, kSizeText, kSize);
      const std::string st = o.String("state", std::string("open"), {"open", "closed", "covered"});
      op.state = st == "open" ? OpeningState::kOpen : st == "closed" ? OpeningState::kClosed : OpeningState::kCovered;
      if (++openings > kMaxBoxes)
        o.Fail("name", "more than " + std::to_string(kMaxBoxes) + " openings in the world");
      wall.openings.push_back(op);
    }, kMaxOpenings);
    w.walls.push_back(wall);
  }, kMaxBoxes);
  root.List("floors", [&](Reader& r, int) { w.floors.push_back(ReadBox(r)); }, kMaxBoxes);
  root.List("ceilings", [&](Reader& r, int) { w.ceilings.push_back(ReadBox(r)); }, kMaxBoxes);
  root.List("obstacles", [&](Reader& r, int) { w.obstacles.push_back(ReadBox(r)); }, kMaxBoxes);
  root.List("smoke", [&](Reader& r, int) {
    SmokeVolume s;
    s.box = ReadBox(r, false);
    s.density = r.Number("density", std::nullopt, "in [0, 1000] (extinction per metre)",
                         [](double v) { return v >= 0 && v <= kMaxDensity; });
    w.smoke.push_back(s);
  }, kMaxSmoke);
  // ground = false removes the ground plane; a table sets its altitude and surface.
  if (root.Has("ground")) {
    RawField(L, -1, "ground");
    const bool is_false = lua_isboolean(L, -1) && !lua_toboolean(L, -1);
    lua_pop(L, 1);
    if (is_false) {
      w.ground = false;
    } else {
      root.Table("ground", [&](Reader& g) {
        w.ground_z = g.Number("z", 0.0, kCoordinateText, kCoordinate);
        w.ground_surface = ReadSurface(g);
      });
    }
  }
  if (!root.Table("start", [&](Reader& s) {
        w.start.position = s.Vec3("position", std::nullopt, kCoordinateText, kCoordinate);
        w.start.yaw = s.Number("yaw", 0.0, kYawText, kYaw);
      }))
    root.Fail("start", "missing (a table {position = {x, y, z}, yaw = ...})");
  root.List("apriori_windows", [&](Reader& r, int) {
    AprioriWindow a;
    a.width = r.Number("width", std::nullopt, "in (0, 50] m", [](double v) { return v > 0 && v <= 50; });
    a.height = r.Number("height", std::nullopt, "in (0, 50] m", [](double v) { return v > 0 && v <= 50; });
    a.altitude = r.Number("altitude", std::nullopt, "in [-1000, 1000] m", [](double v) { return std::abs(v) <= 1000; });
    w.apriori.push_back(a);
  }, kMaxApriori);
  root.Table("bounds", [&](Reader& b) {
    w.bounds_min = b.Vec3("min", std::nullopt, kCoordinateText, kCoordinate);
    w.bounds_max = b.Vec3("max", std::nullopt, kCoordinateText, kCoordinate);
  });
  // Conditions a user would test (simulator.h's WindConfig and LocalisationConfig take
  // them); absent keys keep the defaults of WindSpec and LocalisationSpec.
  root.Table("wind", [&](Reader& r) {
    WindSpec s;
    s.mean = r.Vec2("mean", s.mean);
    if (s.mean.norm() > 5.0) {
      std::ostringstream m;
      m << "expected a disturbance of at most 5 m/s^2, got one of " << s.mean.norm();
      r.Fail("mean", m.str());
    }
    s.gust_sigma = r.Number("gust_sigma", s.gust_sigma, "in [0, 5] (m/s^2)", [](double v) { return v >= 0 && v <= 5; });
    s.correlation_time = r.Number("correlation_time", s.correlation_time, "in (0, 600] (s)",
                                  [](double v) { return v > 0 && v <= 600; });
    w.wind = s;
  });
  root.Table("localisation", [&](Reader& r) {
    LocalisationSpec s;
    const auto metres = [](double v) { return v >= 0 && v <= 10; };
    s.sigma_outside = r.Number("sigma_outside", s.sigma_outside, "in [0, 10] (m)", metres);
    s.sigma_inside = r.Number("sigma_inside", s.sigma_inside, "in [0, 10] (m)", metres);
    s.correlation_time = r.Number("correlation_time", s.correlation_time, "in (0, 3600] (s)",
                                  [](double v) { return v > 0 && v <= 3600; });
    s.sigma_yaw = r.Number("sigma_yaw", s.sigma_yaw, "in [0, 0.5] (rad)", [](double v) { return v >= 0 && v <= 0.5; });
    w.localisation = s;
  });
  root.Finish();
  const std::string geometry = ValidateGeometry(w);
  if (!geometry.empty()) throw WorldError(file + ": " + geometry);
  return w;
}

void Budget(lua_State* L, lua_Debug*) { luaL_error(L, "world file ran too long (more than %d instructions)", kInstructionBudget); }

int Traceback(lua_State* L) {
  luaL_traceback(L, L, lua_tostring(L, 1), 1);
  return 1;
}

// The world file's heap, capped: a file that builds a huge table fails with Lua's own
// "not enough memory", caught by the protected call like any other error.
struct CappedHeap {
  std::size_t used = 0, limit = kMemoryCap;
};

void* CappedAlloc(void* ud, void* ptr, std::size_t osize, std::size_t nsize) {
  auto* heap = static_cast<CappedHeap*>(ud);
  const std::size_t old = ptr ? osize : 0;
  if (nsize == 0) {
    heap->used -= old;
    std::free(ptr);
    return nullptr;
  }
  if (nsize > old && heap->used - old + nsize > heap->limit) return nullptr;
  void* p = std::realloc(ptr, nsize);
  if (p) heap->used = heap->used - old + nsize;
  return p;
}

World Load(const std::string& source, bool is_file, const std::string& name) {
  CappedHeap heap;
  std::unique_ptr<lua_State, void (*)(lua_State*)> state(lua_newstate(CappedAlloc, &heap), lua_close);
  lua_State* L = state.get();
  if (!L) throw WorldError(name + ": cannot create a Lua state");
  for (const auto& lib : std::vector<std::pair<const char*, lua_CFunction>>{
           {LUA_GNAME, luaopen_base}, {LUA_MATHLIBNAME, luaopen_math}, {LUA_STRLIBNAME, luaopen_string},
           {LUA_TABLIBNAME, luaopen_table}}) {
    luaL_requiref(L, lib.first, lib.second, 1);
    lua_pop(L, 1);
  }
  // What a data file has no use for and could escape the instruction budget with: pcall
  // (would swallow the budget's error), metatables (__gc runs unhooked at lua_close), long
  // C calls the hook cannot stop (patterns, string.rep, table.move).
  for (const char* unsafe : {"dofile", "loadfile", "load", "require", "collectgarbage", "pcall", "xpcall",
                             "setmetatable", "getmetatable"}) {
    lua_pushnil(L);
    lua_setglobal(L, unsafe);
  }
  for (const auto& [lib, fn] : std::vector<std::pair<const char*, const char*>>{
           {LUA_STRLIBNAME, "find"}, {LUA_STRLIBNAME, "match"}, {LUA_STRLIBNAME, "gmatch"}, {LUA_STRLIBNAME, "gsub"},
           {LUA_STRLIBNAME, "rep"}, {LUA_TABLIBNAME, "move"}}) {
    lua_getglobal(L, lib);
    lua_pushnil(L);
    lua_setfield(L, -2, fn);
    lua_pop(L, 1);
  }
  lua_sethook(L, Budget, LUA_MASKCOUNT, kInstructionBudget);
  const int status = is_file ? luaL_loadfilex(L, source.c_str(), "t")
                             : luaL_loadbufferx(L, source.data(), source.size(), ("@" + name).c_str(), "t");
  if (status != LUA_OK) {
    std::string msg = lua_tostring(L, -1) ? lua_tostring(L, -1) : "cannot load";
    if (status == LUA_ERRFILE) msg = name + ": cannot read the world file";
    throw WorldError(msg);
  }
  lua_pushcfunction(L, Traceback);
  lua_insert(L, -2);
  if (lua_pcall(L, 0, 1, -2) != LUA_OK) throw WorldError(lua_tostring(L, -1) ? lua_tostring(L, -1) : name + ": error");
  lua_sethook(L, nullptr, 0, 0);
  heap.limit = heap.used + (std::size_t{64} << 20);  // room for reading what it returned
  if (!lua_istable(L, -1)) throw WorldError(name + ": the world file must return a table, it returned " + Describe(L, -1));
  return ReadWorld(L, name);
}

}  // namespace

World LoadWorldFile(const std::string& path) { return Load(path, true, path); }

World LoadWorldString(const std::string& source, const std::string& chunk_name) {
  return Load(source, false, chunk_name);
}

}  // namespace uavm::sim
