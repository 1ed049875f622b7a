// manifest.cc — Campaign manifests: read strictly from Lua, expanded into keyed runs.
#include "programs/campaign/manifest.h"

#include <lua5.4/lua.hpp>

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>

#include "drivers/sim/world_generator.h"

namespace uavm::programs::campaign {

namespace {

namespace fs = std::filesystem;

constexpr int kInstructionBudget = 50'000'000;  // a manifest that runs longer is stuck
const std::vector<std::string> kModes = {"realsense+lidar", "realsense+lidar+apriori", "lidar+apriori"};

std::string Describe(lua_State* L, int idx) {
  switch (lua_type(L, idx)) {
    case LUA_TNUMBER: {
      if (lua_isinteger(L, idx)) return std::to_string(lua_tointeger(L, idx));
      char b[40];
      std::snprintf(b, sizeof b, "%.17g", lua_tonumber(L, idx));
      return b;
    }
    case LUA_TSTRING: return std::string("'") + lua_tostring(L, idx) + "'";
    case LUA_TBOOLEAN: return lua_toboolean(L, idx) ? "true" : "false";
    default: return luaL_typename(L, idx);
  }
}

// Reads the manifest's tables off the Lua stack; every message names the file and the key path.
class Reader {
 public:
  Reader(lua_State* L, std::string file) : L_(L), file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& what) const {
    throw ManifestError(file_ + ": " + path + ": " + what);
  }

  // The table at `idx` may hold only `known` string keys.
  void OnlyKeys(int idx, const std::string& path, const std::set<std::string>& known) const {
    idx = lua_absindex(L_, idx);
    lua_pushnil(L_);
    while (lua_next(L_, idx)) {
      lua_pop(L_, 1);
      const bool ok = lua_type(L_, -1) == LUA_TSTRING && known.count(lua_tostring(L_, -1));
      if (!ok) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        const std::string k = lua_type(L_, -1) == LUA_TSTRING ? lua_tostring(L_, -1) : "[" + Describe(L_, -1) + "]";
        lua_pop(L_, 1);
        Fail(Join(path, k), "unknown key (known here: " + list + ")");
      }
    }
  }

  // The table at `idx` must be a non-empty list 1..n: returns n.
  lua_Integer ListLength(int idx, const std::string& path, const std::string& what) const {
    idx = lua_absindex(L_, idx);
    if (!lua_istable(L_, idx)) Fail(path, "expected " + what + ", got " + Describe(L_, idx));
    const lua_Integer n = luaL_len(L_, idx);
    lua_pushnil(L_);
    while (lua_next(L_, idx)) {
      lua_pop(L_, 1);
      if (!lua_isinteger(L_, -1) || lua_tointeger(L_, -1) < 1 || lua_tointeger(L_, -1) > n) {
        const std::string got = Describe(L_, -1);
        lua_pop(L_, 1);
        Fail(path, "expected " + what + "; found the key " + got);
      }
    }
    if (n == 0) Fail(path, "expected " + what + ", got an empty list");
    return n;
  }

  std::string StringAt(int idx, const std::string& path) const {
    if (lua_type(L_, idx) != LUA_TSTRING) Fail(path, "expected a string, got " + Describe(L_, idx));
    std::string s = lua_tostring(L_, idx);
    if (s.empty()) Fail(path, "expected a non-empty string");
    return s;
  }

  std::uint64_t IntegerAt(int idx, const std::string& path, std::uint64_t max) const {
    if (!lua_isinteger(L_, idx) || lua_tointeger(L_, idx) < 0 || static_cast<std::uint64_t>(lua_tointeger(L_, idx)) > max)
      Fail(path, "expected an integer in [0, " + std::to_string(max) + "], got " + Describe(L_, idx));
    return static_cast<std::uint64_t>(lua_tointeger(L_, idx));
  }

  // A list field of the table at the top: read(element path) with the element on top.
  template <typename F>
  void EachOf(const std::string& path, const std::string& what, F&& read) const {
    const lua_Integer n = ListLength(-1, path, what);
    for (lua_Integer i = 1; i <= n; ++i) {
      lua_geti(L_, -1, i);
      read(path + "[" + std::to_string(i) + "]");
      lua_pop(L_, 1);
    }
  }

  static std::string Join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

 private:
  lua_State* L_;
  std::string file_;
};

std::string ParamValue(lua_State* L, const Reader& r, const std::string& path) {
  switch (lua_type(L, -1)) {
    case LUA_TNUMBER: {
      if (!std::isfinite(lua_tonumber(L, -1))) r.Fail(path, "expected a finite number");
      return Describe(L, -1);
    }
    case LUA_TBOOLEAN: return lua_toboolean(L, -1) ? "true" : "false";
    case LUA_TSTRING: return lua_tostring(L, -1);
    default: r.Fail(path, "expected a number, a boolean or a string, got " + Describe(L, -1));
  }
}

WorldSpec ReadWorld(lua_State* L, const Reader& r, const std::string& path) {
  WorldSpec w;
  if (lua_type(L, -1) == LUA_TSTRING) {
    w.file = r.StringAt(-1, path);
    return w;
  }
  if (!lua_istable(L, -1))
    r.Fail(path, "expected a world file (a string) or {class = C, seeds = {first, last}}, got " + Describe(L, -1));
  r.OnlyKeys(-1, path, {"file", "class", "seeds"});
  lua_getfield(L, -1, "file");
  const bool has_file = !lua_isnil(L, -1);
  if (has_file) w.file = r.StringAt(-1, path + ".file");
  lua_pop(L, 1);
  lua_getfield(L, -1, "class");
  const bool has_class = !lua_isnil(L, -1);
  if (has_class) w.world_class = r.StringAt(-1, path + ".class");
  lua_pop(L, 1);
  if (has_file == has_class) r.Fail(path, "expected either file = F or class = C with seeds = {first, last}");
  if (has_file) {
    lua_getfield(L, -1, "seeds");
    if (!lua_isnil(L, -1)) r.Fail(path + ".seeds", "only with class (a world file has no seeds)");
    lua_pop(L, 1);
    return w;
  }
  if (!sim::IsWorldClass(w.world_class)) {
    std::string known;
    for (const auto& c : sim::WorldClasses()) known += (known.empty() ? "" : ", ") + c;
    r.Fail(path + ".class", "unknown world class '" + w.world_class + "' (known: " + known + ")");
  }
  lua_getfield(L, -1, "seeds");
  const std::string sp = path + ".seeds";
  if (!lua_istable(L, -1) || r.ListLength(-1, sp, "{first, last}") != 2)
    r.Fail(sp, "expected {first, last} (the seed range, both included), got " + Describe(L, -1));
  lua_geti(L, -1, 1);
  w.first_seed = r.IntegerAt(-1, sp + "[1]", 0xffffffffULL);
  lua_geti(L, -2, 2);
  w.last_seed = r.IntegerAt(-1, sp + "[2]", 0xffffffffULL);
  lua_pop(L, 3);
  if (w.last_seed < w.first_seed) r.Fail(sp, "expected first <= last");
  return w;
}

Manifest ReadManifest(lua_State* L, const std::string& file) {
  Manifest m;
  m.path = file;
  m.dir = fs::path(file).parent_path().string();
  m.name = fs::path(file).stem().string();
  Reader r(L, file);
  r.OnlyKeys(-1, "", {"name", "missions", "worlds", "seeds", "modes", "params", "config", "time_limit"});
  const auto field = [&](const char* key, auto&& read, bool required) {
    lua_getfield(L, -1, key);
    if (lua_isnil(L, -1)) {
      lua_pop(L, 1);
      if (required) r.Fail(key, "missing");
      return;
    }
    read();
    lua_pop(L, 1);
  };
  field("name", [&] { m.name = r.StringAt(-1, "name"); }, false);
  field("missions", [&] {
    if (lua_type(L, -1) == LUA_TSTRING) return m.missions.push_back(r.StringAt(-1, "missions"));
    r.EachOf("missions", "a list of mission files", [&](const std::string& p) { m.missions.push_back(r.StringAt(-1, p)); });
  }, true);
  field("worlds", [&] {
    r.EachOf("worlds", "a list of worlds (files or {class = C, seeds = {first, last}})",
             [&](const std::string& p) { m.worlds.push_back(ReadWorld(L, r, p)); });
  }, true);
  field("seeds", [&] {
    m.seeds.clear();
    r.EachOf("seeds", "a list of simulator seeds",
             [&](const std::string& p) { m.seeds.push_back(static_cast<std::uint32_t>(r.IntegerAt(-1, p, 0xffffffffULL))); });
  }, false);
  field("modes", [&] {
    m.modes.clear();
    r.EachOf("modes", "a list of estimation modes", [&](const std::string& p) {
      const std::string mode = r.StringAt(-1, p);
      if (std::find(kModes.begin(), kModes.end(), mode) == kModes.end())
        r.Fail(p, "expected realsense+lidar, realsense+lidar+apriori or lidar+apriori, got '" + mode + "'");
      m.modes.push_back(mode);
    });
  }, false);
  field("params", [&] {
    m.params.clear();
    r.EachOf("params", "a list of parameter sets ({} for the mission's defaults)", [&](const std::string& p) {
      if (!lua_istable(L, -1)) r.Fail(p, "expected a table of key = value, got " + Describe(L, -1));
      ParamSet set;
      lua_pushnil(L);
      while (lua_next(L, -2)) {
        if (lua_type(L, -2) != LUA_TSTRING) r.Fail(p, "expected string keys, found " + Describe(L, -2));
        const std::string key = lua_tostring(L, -2);
        set.values.emplace_back(key, ParamValue(L, r, p + "." + key));
        lua_pop(L, 1);
      }
      std::sort(set.values.begin(), set.values.end());
      m.params.push_back(set);
    });
  }, false);
  field("config", [&] { m.config = r.StringAt(-1, "config"); }, false);
  field("time_limit", [&] {
    if (lua_type(L, -1) != LUA_TNUMBER || !(lua_tonumber(L, -1) > 0) || !(lua_tonumber(L, -1) <= 86400))
      r.Fail("time_limit", "expected a number in (0, 86400] (simulated seconds), got " + Describe(L, -1));
    m.time_limit = lua_tonumber(L, -1);
  }, false);
  // Two identical entries would give runs of the same key: one is a mistake.
  std::set<std::string> seen;
  for (const Run& run : ExpandRuns(m))
    if (!seen.insert(run.key).second) throw ManifestError(file + ": the run " + run.key + " is listed twice");
  return m;
}

void Budget(lua_State* L, lua_Debug*) { luaL_error(L, "manifest ran too long (more than %d instructions)", kInstructionBudget); }

Manifest Load(const std::string& source, bool is_file, const std::string& name) {
  std::unique_ptr<lua_State, void (*)(lua_State*)> state(luaL_newstate(), lua_close);
  lua_State* L = state.get();
  if (!L) throw ManifestError(name + ": cannot create a Lua state");
  for (const auto& lib : std::vector<std::pair<const char*, lua_CFunction>>{
           {LUA_GNAME, luaopen_base}, {LUA_MATHLIBNAME, luaopen_math}, {LUA_STRLIBNAME, luaopen_string},
           {LUA_TABLIBNAME, luaopen_table}}) {
    luaL_requiref(L, lib.first, lib.second, 1);
    lua_pop(L, 1);
  }
  for (const char* unsafe : {"dofile", "loadfile", "load", "require", "collectgarbage"}) {
    lua_pushnil(L);
    lua_setglobal(L, unsafe);
  }
  lua_sethook(L, Budget, LUA_MASKCOUNT, kInstructionBudget);
  const int status = is_file ? luaL_loadfilex(L, source.c_str(), "t")
                             : luaL_loadbufferx(L, source.data(), source.size(), ("@" + name).c_str(), "t");
  if (status == LUA_ERRFILE) throw ManifestError(name + ": cannot read the manifest");
  if (status != LUA_OK) throw ManifestError(lua_tostring(L, -1) ? lua_tostring(L, -1) : name + ": cannot load");
  if (lua_pcall(L, 0, 1, 0) != LUA_OK) throw ManifestError(lua_tostring(L, -1) ? lua_tostring(L, -1) : name + ": error");
  lua_sethook(L, nullptr, 0, 0);
  if (!lua_istable(L, -1)) throw ManifestError(name + ": the manifest must return a table, it returned " + Describe(L, -1));
  return ReadManifest(L, name);
}

}  // namespace

std::string ParamSet::Label() const {
  if (values.empty()) return "default";
  std::string s;
  for (const auto& [k, v] : values) s += (s.empty() ? "" : ",") + k + "=" + v;
  return s;
}

Manifest LoadManifest(const std::string& path) { return Load(path, true, path); }
Manifest LoadManifestString(const std::string& source, const std::string& chunk_name) {
  return Load(source, false, chunk_name);
}

std::string HashId(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char b[17];
  std::snprintf(b, sizeof b, "%016" PRIx64, h);
  return b;
}

std::vector<Run> ExpandRuns(const Manifest& m) {
  std::vector<Run> runs;
  for (const std::string& mission : m.missions)
    for (const WorldSpec& w : m.worlds) {
      std::vector<Run> worlds;  // the world part of each run
      if (!w.generated()) {
        Run r;
        r.world = w.file;
        r.world_class = "file:" + std::filesystem::path(w.file).stem().string();
        worlds.push_back(r);
      } else {
        for (std::uint64_t s = w.first_seed; s <= w.last_seed; ++s) {
          Run r;
          r.world = "gen:" + w.world_class + ":" + std::to_string(s);
          r.world_class = w.world_class;
          r.world_seed = s;
          worlds.push_back(r);
        }
      }
      for (const Run& world : worlds)
        for (std::uint32_t seed : m.seeds)
          for (const std::string& mode : m.modes)
            for (const ParamSet& p : m.params) {
              Run r = world;
              r.index = runs.size();
              r.mission = mission;
              r.seed = seed;
              r.mode = mode;
              r.params = p;
              r.key = mission + "|" + r.world + "|seed=" + std::to_string(seed) + "|" + mode + "|" + p.Label();
              r.id = HashId(r.key);
              runs.push_back(std::move(r));
            }
    }
  return runs;
}

bool ParseShard(const std::string& text, int* index, int* count, std::string* error) {
  unsigned i = 0, n = 0;
  char end = 0;
  if (std::sscanf(text.c_str(), "%u/%u%c", &i, &n, &end) != 2 || n == 0 || i >= n || n > 100000) {
    *error = "--shard: expected i/N with 0 <= i < N, got '" + text + "'";
    return false;
  }
  *index = static_cast<int>(i);
  *count = static_cast<int>(n);
  return true;
}

std::vector<Run> SelectShard(const std::vector<Run>& runs, int index, int count) {
  std::vector<Run> out;
  for (const Run& r : runs)
    if (static_cast<int>(r.index % static_cast<std::size_t>(count)) == index) out.push_back(r);
  return out;
}

std::string ResolvePath(const Manifest& m, const std::string& path) {
  const fs::path p(path);
  if (p.is_absolute()) return path;
  std::error_code ec;
  const fs::path beside = fs::path(m.dir.empty() ? "." : m.dir) / p;
  if (fs::exists(beside, ec)) return fs::absolute(beside, ec).lexically_normal().string();
  if (fs::exists(p, ec)) return fs::absolute(p, ec).lexically_normal().string();
  return path;
}

}  // namespace uavm::programs::campaign
