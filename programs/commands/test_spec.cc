// test_spec.cc — Reading a test mission's `test` table, strictly (see test_spec.h).
#include "programs/commands/test_spec.h"

#include <lua5.4/lua.hpp>

#include <cmath>
#include <set>

#include "bindings/mission_host.h"
#include "programs/data_paths.h"

namespace uavm::programs::cli {

namespace {

// Reads one table's fields; every error names the field's path.
class Fields {
 public:
  Fields(lua_State* L, int index, std::string path, std::string* error)
      : L_(L), index_(lua_absindex(L, index)), path_(std::move(path)), error_(error) {}

  // Refuses keys not in `known`.
  bool OnlyKnown(const std::vector<const char*>& known) {
    std::string list;
    for (const char* k : known) list += std::string(list.empty() ? "" : ", ") + k;
    lua_pushnil(L_);
    while (lua_next(L_, index_)) {
      lua_pop(L_, 1);
      if (lua_type(L_, -1) != LUA_TSTRING) {
        lua_pop(L_, 1);
        return Fail(path_, "keys must be names (" + list + ")");
      }
      const std::string key = lua_tostring(L_, -1);
      bool ok = false;
      for (const char* k : known) ok = ok || key == k;
      if (!ok) {
        lua_pop(L_, 1);
        return Fail(path_ + "." + key, "unknown key (" + list + ")");
      }
    }
    return true;
  }

  // Each: true when absent or read; false (with the error) when of the wrong kind.
  bool String(const char* key, std::optional<std::string>* out) {
    return Get(key, LUA_TSTRING, "a string", [&] { *out = lua_tostring(L_, -1); return true; });
  }
  bool Bool(const char* key, std::optional<bool>* out) {
    return Get(key, LUA_TBOOLEAN, "true or false", [&] { *out = lua_toboolean(L_, -1) != 0; return true; });
  }
  bool Number(const char* key, double lo, double hi, std::optional<double>* out) {
    return Get(key, LUA_TNUMBER, "a number", [&] {
      const double v = lua_tonumber(L_, -1);
      if (!(v >= lo && v <= hi)) return Fail(path_ + "." + key, "expected a number in [" + Num(lo) + ", " + Num(hi) + "], got " + Num(v));
      *out = v;
      return true;
    });
  }
  bool Integer(const char* key, long long lo, long long hi, std::optional<long long>* out) {
    return Get(key, LUA_TNUMBER, "a whole number", [&] {
      if (!lua_isinteger(L_, -1)) return Fail(path_ + "." + key, "expected a whole number, got " + Num(lua_tonumber(L_, -1)));
      const long long v = lua_tointeger(L_, -1);
      if (v < lo || v > hi) return Fail(path_ + "." + key, "expected " + std::to_string(lo) + " ... " + std::to_string(hi) + ", got " + std::to_string(v));
      *out = v;
      return true;
    });
  }
  // A nested table: pushed for `read`, popped after.
  template <typename F>
  bool Table(const char* key, F read) {
    return Get(key, LUA_TTABLE, "a table", [&] { return read(Fields(L_, -1, path_ + "." + key, error_)); });
  }

  lua_State* L() const { return L_; }
  int index() const { return index_; }
  const std::string& path() const { return path_; }
  bool Fail(const std::string& path, const std::string& what) {
    *error_ = path + ": " + what;
    return false;
  }

 private:
  template <typename F>
  bool Get(const char* key, int type, const char* expected, F read) {
    lua_pushstring(L_, key);
    const int t = lua_rawget(L_, index_);  // raw: reading the test table runs none of its code
    bool ok = true;
    if (t == LUA_TNIL) {
    } else if (t != type) {
      ok = Fail(path_ + "." + key, std::string("expected ") + expected + ", got a " + lua_typename(L_, t));
    } else {
      ok = read();
    }
    lua_pop(L_, 1);
    return ok;
  }
  static std::string Num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
  }
  lua_State* L_;
  int index_;
  std::string path_;
  std::string* error_;
};

std::string DirOf(const std::string& file) {
  const auto slash = file.find_last_of('/');
  return slash == std::string::npos ? "." : file.substr(0, slash);
}

bool ReadExpect(Fields f, TestSpec* spec) {
  if (!f.OnlyKnown({"success", "passages", "max_position_m", "max_yaw_rad", "min_mission_errors", "max_mission_errors",
                    "max_false_safe_estimates", "hover_after_error"}))
    return false;
  std::optional<long long> n;
  if (!f.Bool("success", &spec->success) || !f.Bool("hover_after_error", &spec->hover_after_error)) return false;
  if (!f.Number("max_position_m", 0, 1e3, &spec->max_position_m)) return false;
  if (!f.Number("max_yaw_rad", 0, 4, &spec->max_yaw_rad)) return false;
  if (!f.Integer("min_mission_errors", 0, 1e9, &n)) return false;
  if (n) spec->min_mission_errors = static_cast<int>(*n);
  n.reset();
  if (!f.Integer("max_mission_errors", 0, 1e9, &n)) return false;
  if (n) spec->max_mission_errors = static_cast<int>(*n);
  n.reset();
  if (!f.Integer("max_false_safe_estimates", 0, 1e9, &n)) return false;
  if (n) spec->max_false_safe_estimates = static_cast<int>(*n);
  // passages: a count, or the directions in order.
  lua_State* L = f.L();
  lua_pushliteral(L, "passages");
  const int t = lua_rawget(L, f.index());
  bool ok = true;
  if (t == LUA_TNUMBER) {
    if (!lua_isinteger(L, -1) || lua_tointeger(L, -1) < 0) ok = f.Fail(f.path() + ".passages", "expected a count >= 0 or a list of \"in\" / \"out\" / \"through\"");
    else spec->passage_count = static_cast<int>(lua_tointeger(L, -1));
  } else if (t == LUA_TTABLE) {
    std::vector<std::string> dirs;
    const lua_Integer len = static_cast<lua_Integer>(lua_rawlen(L, -1));
    for (lua_Integer i = 1; ok && i <= len; ++i) {
      lua_rawgeti(L, -1, i);
      const char* d = lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : nullptr;
      const std::string v = d ? d : "";
      if (v != "in" && v != "out" && v != "through")
        ok = f.Fail(f.path() + ".passages[" + std::to_string(i) + "]", "expected \"in\", \"out\" or \"through\"");
      dirs.push_back(v);
      lua_pop(L, 1);
    }
    // Only a list: other keys would be ignored.
    if (ok) {
      lua_pushnil(L);
      while (lua_next(L, -2)) {
        lua_pop(L, 1);
        if (!lua_isinteger(L, -1) || lua_tointeger(L, -1) < 1 || lua_tointeger(L, -1) > len) {
          ok = f.Fail(f.path() + ".passages", "expected a list of \"in\" / \"out\" / \"through\"");
          lua_pop(L, 1);
          break;
        }
      }
    }
    if (ok) spec->passages = dirs;
  } else if (t != LUA_TNIL) {
    ok = f.Fail(f.path() + ".passages", std::string("expected a count or a list of directions, got a ") + lua_typename(L, t));
  }
  lua_pop(L, 1);
  return ok;
}

bool ReadParams(Fields f, SimOptions* o) {
  lua_State* L = f.L();
  lua_pushnil(L);
  while (lua_next(L, f.index())) {
    if (lua_type(L, -2) != LUA_TSTRING) {
      lua_pop(L, 2);
      return f.Fail(f.path(), "keys must be parameter names");
    }
    const std::string key = lua_tostring(L, -2);
    std::string value;
    if (lua_isboolean(L, -1)) value = lua_toboolean(L, -1) ? "true" : "false";
    else if (lua_type(L, -1) == LUA_TNUMBER || lua_type(L, -1) == LUA_TSTRING) value = lua_tostring(L, -1);
    else {
      const std::string type = luaL_typename(L, -1);
      lua_pop(L, 2);
      return f.Fail(f.path() + "." + key, "expected a number, boolean or string, got a " + type);
    }
    o->params.push_back(key + "=" + value);
    lua_pop(L, 1);
  }
  return true;
}

}  // namespace

bool ReadTestSpec(const std::string& file, TestSpec* spec, std::string* error) {
  lua::MissionHost probe(file, MissionLibraryDirs());
  lua_State* L = probe.sandbox().L();
  if (luaL_loadfilex(L, file.c_str(), "t") != LUA_OK) {
    *error = lua_tostring(L, -1);
    return false;
  }
  if (!probe.sandbox().Call(0, 1, error)) return false;
  if (!lua_istable(L, -1) || (lua_pushliteral(L, "test"), lua_rawget(L, -2)) != LUA_TTABLE) {
    *error = file + ": a test mission needs a `test` table (world, params, expect)";
    return false;
  }
  SimOptions& o = spec->flight;
  Fields t(L, -1, file + ": test", error);
  if (!t.OnlyKnown({"world", "seed", "mode", "time_limit", "params", "expect", "config"})) return false;
  std::optional<std::string> world, mode, config;
  std::optional<long long> seed;
  std::optional<double> time_limit;
  if (!t.String("world", &world) || !t.String("mode", &mode) || !t.String("config", &config) ||
      !t.Integer("seed", 0, 4294967295ll, &seed) ||
      !t.Number("time_limit", 1e-3, 1e9, &time_limit))
    return false;
  if (!world) return t.Fail(t.path() + ".world", "missing (a world file, relative to this file)");
  if (mode && !ParseEstimationMode(*mode))
    return t.Fail(t.path() + ".mode", "expected realsense+lidar, realsense+lidar+apriori or lidar+apriori, got '" + *mode + "'");
  if (!t.Table("params", [&](Fields f) { return ReadParams(f, &o); })) return false;
  if (!t.Table("expect", [&](Fields f) { return ReadExpect(f, spec); })) return false;
  // The world: relative to the test file, else in the installed examples/worlds.
  const std::string beside = (*world)[0] == '/' ? *world : DirOf(file) + "/" + *world;
  std::string unused;
  std::string found = FindDataFile(beside, DataKind::kWorld, &unused);
  if (found.empty()) found = FindDataFile(*world, DataKind::kWorld, &unused);
  o.mission.world = found.empty() ? beside : found;  // else the loader names it in its error
  o.mission.mission = file;
  if (mode) o.mode = *mode;
  o.mode_given = mode.has_value();
  // An engine configuration (docs/configuration.md), relative to the test file like the world.
  if (config) o.config = (*config)[0] == '/' ? *config : DirOf(file) + "/" + *config;
  if (seed) o.mission.seed = static_cast<unsigned long>(*seed);
  if (time_limit) o.mission.time_limit = *time_limit;
  return true;
}

}  // namespace uavm::programs::cli
