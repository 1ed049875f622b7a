// engine_config.cc — Reading and writing engine configurations; described option tables.
#include "bindings/engine_config.h"

#include <lua5.4/lua.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <type_traits>

namespace uavm::lua {

namespace {

// --- Lua values through a spec ----------------------------------------------------------

// A value as the messages show it: -1, 'x', true, a table.
std::string Describe(lua_State* L, int idx) {
  switch (lua_type(L, idx)) {
    case LUA_TNUMBER:
      if (lua_isinteger(L, idx)) return std::to_string(lua_tointeger(L, idx));
      return ShortestDecimal(lua_tonumber(L, idx));
    case LUA_TSTRING: return std::string("'") + lua_tostring(L, idx) + "'";
    case LUA_TBOOLEAN: return lua_toboolean(L, idx) ? "true" : "false";
    case LUA_TNIL: return "nil";
    default: return std::string("a ") + luaL_typename(L, idx);
  }
}

bool Number(lua_State* L, int idx, double* v) {
  if (lua_type(L, idx) != LUA_TNUMBER) return false;
  *v = lua_tonumber(L, idx);
  return true;
}

// Where a reading failed: the key path below the table read, and what was wrong.
struct ReadError {
  std::string path;     // "d_thr_sef", "q[3]", "apriori_sizes[1].width"
  std::string message;  // "expected a number in (0, 5] m, got -1"
  bool unknown = false; // an unknown key; `known` lists the keys of that table
  std::string known;
};

std::string Expected(const ParamSpec& s, lua_State* L, int idx) {
  return "expected " + ParamExpectation(s) + ", got " + Describe(L, idx);
}

// Checks that the table at `idx` is a list 1..n and nothing else; n in *n.
bool IsList(lua_State* L, int idx, lua_Integer* n) {
  idx = lua_absindex(L, idx);
  if (!lua_istable(L, idx)) return false;
  *n = static_cast<lua_Integer>(lua_rawlen(L, idx));
  lua_pushnil(L);
  while (lua_next(L, idx)) {
    lua_pop(L, 1);
    if (!lua_isinteger(L, -1) || lua_tointeger(L, -1) < 1 || lua_tointeger(L, -1) > *n) {
      lua_pop(L, 1);
      return false;
    }
  }
  return true;
}

// The value at `idx` into `ref` (unchanged on failure).
bool ReadValue(lua_State* L, int idx, const ParamRef& ref, const std::string& name, ReadError* err) {
  idx = lua_absindex(L, idx);
  const ParamSpec& s = *ref.spec;
  auto fail = [&](const std::string& path, const std::string& message) {
    err->path = path;
    err->message = message;
    return false;
  };
  switch (s.type) {
    case ParamType::kReal: {
      double v = 0;
      if (!Number(L, idx, &v) || !s.range.Contains(v)) return fail(name, Expected(s, L, idx));
      *static_cast<double*>(ref.value) = v;
      return true;
    }
    case ParamType::kInteger: {
      int ok = 0;
      const lua_Integer v = lua_type(L, idx) == LUA_TNUMBER ? lua_tointegerx(L, idx, &ok) : 0;
      if (!ok || !s.range.Contains(static_cast<double>(v))) return fail(name, Expected(s, L, idx));
      *static_cast<int*>(ref.value) = static_cast<int>(v);
      return true;
    }
    case ParamType::kBoolean:
      if (!lua_isboolean(L, idx)) return fail(name, Expected(s, L, idx));
      *static_cast<bool*>(ref.value) = lua_toboolean(L, idx);
      return true;
    case ParamType::kOptionalReal: {
      double v = 0;
      if (lua_isboolean(L, idx) && !lua_toboolean(L, idx)) {  // false: none
        *static_cast<std::optional<double>*>(ref.value) = std::nullopt;
        return true;
      }
      if (!Number(L, idx, &v) || !s.range.Contains(v)) return fail(name, Expected(s, L, idx));
      *static_cast<std::optional<double>*>(ref.value) = v;
      return true;
    }
    case ParamType::kRealArray: {
      lua_Integer n = 0;
      if (!IsList(L, idx, &n) || n != s.size) {
        const std::string got = lua_istable(L, idx) ? (IsList(L, idx, &n) ? "a list of " + std::to_string(n) : "a table")
                                                    : Describe(L, idx);
        return fail(name, "expected " + ParamExpectation(s) + ", got " + got);
      }
      std::vector<double> v(static_cast<std::size_t>(n));
      for (lua_Integer i = 1; i <= n; ++i) {
        lua_rawgeti(L, idx, i);
        const bool ok = Number(L, -1, &v[static_cast<std::size_t>(i - 1)]) && s.range.Contains(v[static_cast<std::size_t>(i - 1)]);
        if (!ok) {
          ParamSpec element = s;
          element.type = ParamType::kReal;
          const std::string m = Expected(element, L, -1);
          lua_pop(L, 1);
          return fail(name + "[" + std::to_string(i) + "]", m);
        }
        lua_pop(L, 1);
      }
      std::copy(v.begin(), v.end(), static_cast<double*>(ref.value));
      return true;
    }
    case ParamType::kSizes: {
      lua_Integer n = 0;
      if (!IsList(L, idx, &n)) return fail(name, Expected(s, L, idx));
      std::vector<Eigen::Vector2d> v;
      ParamSpec element = s;
      element.type = ParamType::kReal;
      for (lua_Integer i = 1; i <= n; ++i) {
        const std::string at = name + "[" + std::to_string(i) + "]";
        lua_rawgeti(L, idx, i);
        const int t = lua_gettop(L);
        if (!lua_istable(L, t)) {
          const std::string m = "expected a table {width = , height = }, got " + Describe(L, t);
          lua_pop(L, 1);
          return fail(at, m);
        }
        Eigen::Vector2d size;
        const char* keys[] = {"width", "height"};
        for (int k = 0; k < 2; ++k) {
          lua_getfield(L, t, keys[k]);
          if (!Number(L, -1, &size[k]) || !s.range.Contains(size[k])) {
            const std::string m = Expected(element, L, -1);
            lua_pop(L, 2);
            return fail(at + "." + keys[k], m);
          }
          lua_pop(L, 1);
        }
        lua_pushnil(L);
        while (lua_next(L, t)) {
          lua_pop(L, 1);
          if (lua_type(L, -1) != LUA_TSTRING || (std::string(lua_tostring(L, -1)) != "width" &&
                                                 std::string(lua_tostring(L, -1)) != "height")) {
            err->path = at + "." + (lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : Describe(L, -1));
            err->message = "unknown key (known here: width, height)";
            err->unknown = true;
            err->known = "width, height";
            lua_pop(L, 2);
            return false;
          }
        }
        v.push_back(size);
        lua_pop(L, 1);
      }
      *static_cast<std::vector<Eigen::Vector2d>*>(ref.value) = std::move(v);
      return true;
    }
  }
  return fail(name, "unsupported parameter type");
}

// Reads the table at `idx`: the fields in their order, then refuses keys that are neither a
// field nor `extra` (the alphabetically first, so the message does not depend on hashing).
// With `all_required`, every field must be there.
bool ReadTable(lua_State* L, int idx, const std::vector<ParamRef>& fields, const std::vector<std::string>& extra,
               bool all_required, ReadError* err) {
  idx = lua_absindex(L, idx);
  for (const ParamRef& f : fields) {
    lua_getfield(L, idx, f.spec->name.c_str());
    if (lua_isnil(L, -1)) {
      lua_pop(L, 1);
      if (all_required) {
        err->path = f.spec->name;
        err->message = "missing (expected " + ParamExpectation(*f.spec) + ")";
        return false;
      }
      continue;
    }
    const bool ok = ReadValue(L, -1, f, f.spec->name, err);
    lua_pop(L, 1);
    if (!ok) return false;
  }
  std::vector<std::string> unknown;
  lua_pushnil(L);
  while (lua_next(L, idx)) {
    lua_pop(L, 1);
    if (lua_type(L, -1) != LUA_TSTRING) {
      unknown.push_back("[" + Describe(L, -1) + "]");
      continue;
    }
    const std::string key = lua_tostring(L, -1);
    bool known = std::find(extra.begin(), extra.end(), key) != extra.end();
    for (const ParamRef& f : fields) known = known || f.spec->name == key;
    if (!known) unknown.push_back(key);
  }
  if (unknown.empty()) return true;
  std::sort(unknown.begin(), unknown.end());
  err->path = unknown.front();
  err->unknown = true;
  for (const ParamRef& f : fields) err->known += (err->known.empty() ? "" : ", ") + f.spec->name;
  for (const std::string& e : extra) err->known += (err->known.empty() ? "" : ", ") + e;
  err->message = "unknown key (known here: " + err->known + ")";
  return false;
}

// --- the configuration file -------------------------------------------------------------

constexpr std::size_t kMemoryCap = 16u << 20;     // a configuration is a few kilobytes
constexpr int kInstructionBudget = 10'000'000;    // a configuration that runs longer is stuck
constexpr int kHookEvery = 1000;

struct ConfigState {
  std::size_t used = 0;
  int instructions = 0;
};

void* CappedAlloc(void* ud, void* ptr, std::size_t osize, std::size_t nsize) {
  auto* s = static_cast<ConfigState*>(ud);
  const std::size_t old = ptr ? osize : 0;
  if (nsize == 0) {
    std::free(ptr);
    s->used -= old;
    return nullptr;
  }
  if (nsize > old && s->used - old + nsize > kMemoryCap) return nullptr;
  void* p = std::realloc(ptr, nsize);
  if (p) s->used = s->used - old + nsize;
  return p;
}

void BudgetHook(lua_State* L, lua_Debug*) {
  void* ud = nullptr;
  lua_getallocf(L, &ud);
  auto* s = static_cast<ConfigState*>(ud);
  s->instructions += kHookEvery;
  if (s->instructions <= kInstructionBudget) return;
  luaL_where(L, 0);  // the running chunk's file:line (level 1 would be its caller)
  lua_pushstring(L, "instruction budget exhausted (an endless loop?)");
  lua_concat(L, 2);
  lua_error(L);
}

std::string ModeNames() { return "'realsense+lidar', 'realsense+lidar+apriori' or 'lidar+apriori'"; }

// A top-level or pipeline table's keys: `known`, else an unknown-key error.
bool CheckKeys(lua_State* L, int idx, const std::vector<std::string>& known, const std::string& prefix, std::string* error) {
  ReadError err;
  if (ReadTable(L, idx, {}, known, false, &err)) return true;
  *error = prefix + err.path + ": " + err.message;
  return false;
}

// Reads the table returned by the file (on top of the stack) into *c.
bool ReadConfig(lua_State* L, const std::string& file, EngineConfig* c, std::string* error) {
  const int root = lua_gettop(L);
  const std::string at = file + ": ";
  if (!lua_istable(L, root)) {
    *error = at + "must return a table (the engine configuration), got " + Describe(L, root);
    return false;
  }
  if (!CheckKeys(L, root, {"mode", "apriori", "pipeline", "bumper", "limits", "wall_follow", "runner"}, at, error))
    return false;
  if (lua_getfield(L, root, "mode") != LUA_TNIL) {
    const auto m = lua_type(L, -1) == LUA_TSTRING ? ParseEstimationMode(lua_tostring(L, -1)) : std::nullopt;
    if (!m) {
      *error = at + "mode: expected " + ModeNames() + ", got " + Describe(L, -1);
      return false;
    }
    c->mode = *m;
  }
  lua_pop(L, 1);
  if (lua_getfield(L, root, "apriori") != LUA_TNIL) {
    std::vector<AprioriWindow> apriori;
    const std::string e = ReadAprioriList(L, -1, &apriori);
    if (!e.empty()) {
      *error = at + "apriori" + e;
      return false;
    }
    c->apriori = std::move(apriori);
  }
  lua_pop(L, 1);
  // The groups: pipeline.* inside the pipeline table, the others at the top.
  if (lua_getfield(L, root, "pipeline") != LUA_TNIL) {
    if (!lua_istable(L, -1)) {
      *error = at + "pipeline: expected a table, got " + Describe(L, -1);
      return false;
    }
    if (!CheckKeys(L, -1, {"lidar", "depth", "estimator", "dark_gaps", "altitude", "opening"}, at + "pipeline.", error)) return false;
  }
  const int pipeline = lua_gettop(L);
  for (ConfigGroup& g : ConfigGroups(c)) {
    const bool in_pipeline = g.path.rfind("pipeline.", 0) == 0;
    const std::string key = in_pipeline ? g.path.substr(9) : g.path;
    if (in_pipeline && lua_isnil(L, pipeline)) continue;
    if (lua_getfield(L, in_pipeline ? pipeline : root, key.c_str()) == LUA_TNIL) {
      lua_pop(L, 1);
      continue;
    }
    if (!lua_istable(L, -1)) {
      *error = at + g.path + ": expected a table (" + g.type_name + "), got " + Describe(L, -1);
      return false;
    }
    ReadError err;
    if (!ReadTable(L, -1, g.fields, {}, false, &err)) {
      *error = at + g.path + "." + err.path + ": " + err.message;
      return false;
    }
    lua_pop(L, 1);
    if (const std::string e = g.validate(); !e.empty()) {
      *error = at + e;
      return false;
    }
  }
  lua_pop(L, 1);  // pipeline
  return true;
}

bool LoadConfig(const std::string& source, const std::string& file, EngineConfig* out, std::string* error) {
  ConfigState state;
  std::unique_ptr<lua_State, void (*)(lua_State*)> holder(lua_newstate(CappedAlloc, &state), lua_close);
  lua_State* L = holder.get();
  if (!L) {
    *error = file + ": cannot make a Lua state";
    return false;
  }
  // Base (without file access or code loading), string, table and math: enough to compute
  // values (math.pi / 2) and to share a table between keys.
  for (const auto& lib : {std::pair<const char*, lua_CFunction>{LUA_GNAME, luaopen_base}, {LUA_STRLIBNAME, luaopen_string},
                          {LUA_TABLIBNAME, luaopen_table}, {LUA_MATHLIBNAME, luaopen_math}}) {
    luaL_requiref(L, lib.first, lib.second, 1);
    lua_pop(L, 1);
  }
  // Also what could escape the instruction budget (docs/safety.md): pcall swallowing its
  // error, __gc finalizers (unhooked, at lua_close), C calls the hook cannot stop.
  for (const char* unsafe : {"dofile", "loadfile", "load", "require", "collectgarbage", "print", "pcall", "xpcall",
                             "setmetatable", "getmetatable"}) {
    lua_pushnil(L);
    lua_setglobal(L, unsafe);
  }
  for (const auto& [lib, fn] : {std::pair<const char*, const char*>{LUA_STRLIBNAME, "find"}, {LUA_STRLIBNAME, "match"},
                                {LUA_STRLIBNAME, "gmatch"}, {LUA_STRLIBNAME, "gsub"}, {LUA_STRLIBNAME, "rep"},
                                {LUA_TABLIBNAME, "move"}}) {
    lua_getglobal(L, lib);
    lua_pushnil(L);
    lua_setfield(L, -2, fn);
    lua_pop(L, 1);
  }
  if (luaL_loadbufferx(L, source.data(), source.size(), ("@" + file).c_str(), "t") != LUA_OK) {
    *error = lua_tostring(L, -1);
    return false;
  }
  lua_sethook(L, BudgetHook, LUA_MASKCOUNT, kHookEvery);
  if (const int rc = lua_pcall(L, 0, 1, 0); rc != LUA_OK) {
    *error = lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : "error while running the configuration";
    if (rc == LUA_ERRMEM) *error += " (a configuration's Lua state is capped at 16 MB)";
    if (error->rfind(file, 0) != 0) *error = file + ": " + *error;
    return false;
  }
  lua_sethook(L, nullptr, 0, 0);
  EngineConfig c = *out;
  if (!ReadConfig(L, file, &c, error)) return false;
  *out = std::move(c);
  return true;
}

// --- writing ----------------------------------------------------------------------------

std::string Comment(const ParamSpec& s) {
  std::string c = "-- ";
  if (!s.unit.empty()) c += "[" + s.unit + "] ";
  const std::string range = s.range.ToString();
  if (!range.empty() && s.type != ParamType::kBoolean) c += range + " ";
  c += s.doc;
  if (!s.equation.empty()) c += " (" + s.equation + ")";
  return c;
}

const ParamSpec& EnabledSpec() {
  static const ParamSpec s = [] {
    ParamSpec p;
    p.name = p.member = "enabled";
    p.type = ParamType::kBoolean;
    p.doc = "Cut trajectories short before LiDAR returns (uavm sim --no-bumper turns it off).";
    return p;
  }();
  return s;
}

}  // namespace

std::vector<ConfigGroup> ConfigGroups(EngineConfig* c) {
  std::vector<ConfigGroup> groups;
  auto add = [&](const std::string& path, auto* params) {
    using P = std::remove_pointer_t<decltype(params)>;
    groups.push_back({path, Description<P>().type_name, Bind(Description<P>(), params),
                      [params, path] { return Validate(*params, path + "."); }});
  };
  add("pipeline.lidar", &c->pipeline.lidar);
  add("pipeline.depth", &c->pipeline.depth);
  add("pipeline.estimator", &c->pipeline.estimator);
  add("pipeline.dark_gaps", &c->pipeline.dark_gaps);
  add("pipeline.altitude", &c->pipeline.altitude);
  add("pipeline.opening", &c->pipeline.opening);
  add("bumper", &c->bumper);
  groups.back().fields.insert(groups.back().fields.begin(), ParamRef{&EnabledSpec(), &c->bumper_enabled});
  add("limits", &c->limits);
  add("wall_follow", &c->wall_follow);
  add("runner", &c->runner);
  return groups;
}

bool LoadEngineConfigString(const std::string& source, const std::string& chunk_name, EngineConfig* out,
                            std::string* error) {
  return LoadConfig(source, chunk_name, out, error);
}

bool LoadEngineConfigFile(const std::string& path, EngineConfig* out, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = path + ": cannot read the configuration file";
    return false;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return LoadConfig(text.str(), path, out, error);
}

std::string EffectiveConfigLua(const EngineConfig& config) {
  EngineConfig c = config;  // bound below; nothing is written
  std::ostringstream o;
  o << "-- uavm engine configuration: every engine parameter (uavm sim/run/replay/repl --config FILE).\n"
       "-- Keys, units and ranges: docs/configuration.md, docs/parameters.md. Keys left out keep\n"
       "-- their defaults; an unknown key or a value out of range is an error.\n"
       "---@type uavm.EngineConfig\n"
       "return {\n";
  o << "  mode = \"" << ToString(c.mode) << "\",  -- realsense+lidar | realsense+lidar+apriori | lidar+apriori\n";
  o << "  -- A-priori windows {width [m], height [m], altitude [m] of the centre} (a-priori modes;\n"
       "  -- a world file's apriori_windows when this is empty).\n";
  if (c.apriori.empty()) {
    o << "  apriori = {},\n";
  } else {
    o << "  apriori = {\n";
    for (AprioriWindow w : c.apriori) {
      o << "    {";
      bool first = true;
      for (const ParamRef& r : Bind(Description<AprioriWindow>(), &w)) {
        o << (first ? " " : ", ") << r.spec->name << " = " << ParamValueLua(r);
        first = false;
      }
      o << " },\n";
    }
    o << "  },\n";
  }
  bool in_pipeline = false;
  for (const ConfigGroup& g : ConfigGroups(&c)) {
    const bool pipeline = g.path.rfind("pipeline.", 0) == 0;
    if (pipeline && !in_pipeline) o << "  pipeline = {\n";
    if (!pipeline && in_pipeline) o << "  },\n";
    in_pipeline = pipeline;
    const std::string indent = pipeline ? "    " : "  ";
    o << indent << (pipeline ? g.path.substr(9) : g.path) << " = {  -- " << g.type_name << "\n";
    for (const ParamRef& r : g.fields) {
      std::string comment = Comment(*r.spec);
      if (r.spec->unit == "rad" && r.spec->type == ParamType::kReal) {  // the angle in degrees too
        char deg[32];
        std::snprintf(deg, sizeof deg, " = %.4g°", *static_cast<const double*>(r.value) * 180.0 / 3.14159265358979323846);
        comment.insert(comment.find(']') + 1, deg);
      }
      o << indent << "  " << r.spec->name << " = " << ParamValueLua(r) << ",  " << comment << "\n";
    }
    o << indent << "},\n";
  }
  if (in_pipeline) o << "  },\n";
  o << "}\n";
  return o.str();
}

std::string ReadAprioriList(lua_State* L, int index, std::vector<AprioriWindow>* out) {
  index = lua_absindex(L, index);
  lua_Integer n = 0;
  if (!IsList(L, index, &n)) return ": expected a list of {width =, height =, altitude =}, got " + Describe(L, index);
  std::vector<AprioriWindow> windows;
  for (lua_Integer i = 1; i <= n; ++i) {
    const std::string at = "[" + std::to_string(i) + "]";
    lua_rawgeti(L, index, i);
    if (!lua_istable(L, -1)) {
      const std::string got = Describe(L, -1);
      lua_pop(L, 1);
      return at + ": expected a table {width =, height =, altitude =}, got " + got;
    }
    AprioriWindow w;
    ReadError err;
    const bool ok = ReadTable(L, -1, Bind(Description<AprioriWindow>(), &w), {}, true, &err);
    lua_pop(L, 1);
    if (!ok) return at + "." + err.path + ": " + err.message;
    windows.push_back(w);
  }
  *out = std::move(windows);
  return "";
}

std::string ReadParamOptions(lua_State* L, int index, const std::vector<ParamRef>& fields,
                             const std::vector<std::string>& extra) {
  ReadError err;
  if (ReadTable(L, index, fields, extra, false, &err)) return "";
  if (err.unknown) {
    if (err.path.find('.') == std::string::npos && err.path.find('[') == std::string::npos)
      return "unknown option '" + err.path + "' (known: " + err.known + ")";
    return err.path + ": " + err.message;
  }
  return err.path + ": " + err.message;
}

namespace config_detail {

bool IsNoneOrNil(lua_State* L, int arg) { return lua_isnoneornil(L, arg); }

void CheckTable(lua_State* L, int arg) { luaL_checktype(L, arg, LUA_TTABLE); }

bool PushOptionsError(lua_State* L, int arg, const std::vector<ParamRef>& fields, std::initializer_list<const char*> extra,
                      const std::function<std::string()>& validate) {
  std::string e = ReadParamOptions(L, arg, fields, std::vector<std::string>(extra.begin(), extra.end()));
  if (e.empty()) e = validate();
  if (e.empty()) return false;
  lua_pushlstring(L, e.data(), e.size());
  return true;
}

void RaiseArgError(lua_State* L, int arg) {
  luaL_argerror(L, arg, lua_tostring(L, -1));
  std::abort();  // not reached: luaL_argerror does not return
}

}  // namespace config_detail

}  // namespace uavm::lua
