// repl_evaluator.cc — Evaluation, pretty-printing and completion at the REPL prompt.
#include "runtime/repl_evaluator.h"

#include <lua5.4/lua.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <set>
#include <sstream>

#include "runtime/engine_loop.h"

namespace uavm::runtime {

namespace {


// Output of print() at the prompt goes here while a chunk runs.
std::string* g_out = nullptr;

int PrintL(lua_State* L) {
  const int n = lua_gettop(L);
  std::string line;
  for (int i = 1; i <= n; ++i) {
    if (i > 1) line += "\t";
    line += luaL_tolstring(L, i, nullptr);
    lua_pop(L, 1);
  }
  if (g_out) *g_out += line + "\n";
  else std::printf("%s\n", line.c_str());
  return 0;
}

EngineLoop* Loop(lua_State* L) { return static_cast<EngineLoop*>(lua_touserdata(L, lua_upvalueindex(2))); }

int ReloadL(lua_State* L) {
  EngineLoop* loop = Loop(L);
  // Runs nested, under this chunk's budget (the sandbox leaves the outer call armed).
  const bool ok = loop->host().Reload(loop->Input(loop->last_uav()));
  if (loop->host().sandbox().budget_spent()) return luaL_error(L, "reload(): the CPU budget of this input was spent");
  lua_pushboolean(L, ok);
  if (ok) return 1;
  lua_pushstring(L, loop->host().last_error().c_str());
  return 2;
}

int RequestL(lua_State* L) {
  EngineLoop* loop = Loop(L);
  const int n = lua_gettop(L);
  loop->host().PushMission();
  if (lua_getfield(L, -1, "request") != LUA_TFUNCTION)
    return luaL_error(L, "request: the mission %s has no request function", loop->host().path().c_str());
  lua_remove(L, -2);
  lua_insert(L, 1);
  lua_call(L, n, LUA_MULTRET);
  return lua_gettop(L);
}

int StatusL(lua_State* L) {
  EngineLoop* loop = Loop(L);
  const auto& host = loop->host();
  lua_createtable(L, 0, 10);
  lua_pushnumber(L, loop->last_uav().t);
  lua_setfield(L, -2, "t");
  lua_pushstring(L, host.path().c_str());
  lua_setfield(L, -2, "mission");
  const std::string state = loop->host().StateName();  // nested, under this chunk's budget
  if (!state.empty()) {
    lua_pushstring(L, state.c_str());
    lua_setfield(L, -2, "state");
  }
  lua_pushinteger(L, host.errors());
  lua_setfield(L, -2, "errors");
  if (!host.last_error().empty()) {
    lua_pushstring(L, host.last_error().c_str());
    lua_setfield(L, -2, "last_error");
  }
  lua_pushinteger(L, host.reloads());
  lua_setfield(L, -2, "reloads");
  lua_pushinteger(L, loop->stats().commands_refused);
  lua_setfield(L, -2, "commands_refused");
  lua_pushinteger(L, loop->stats().trajectories_cut);
  lua_setfield(L, -2, "trajectories_cut");
  // Why the command check refused the last command it refused (as on stderr).
  if (!loop->stats().last_refusal.empty()) {
    lua_pushstring(L, loop->stats().last_refusal.c_str());
    lua_setfield(L, -2, "last_refusal");
  }
  lua_pushinteger(L, static_cast<lua_Integer>(loop->pipeline().estimator().estimates().size()));
  lua_setfield(L, -2, "windows");
  lua_pushinteger(L, loop->pipeline().estimator().best_id());
  lua_setfield(L, -2, "best");
  lua_pushboolean(L, loop->inside());
  lua_setfield(L, -2, "inside");
  return 1;
}

int ErrorsL(lua_State* L) {
  const auto& errors = Loop(L)->host().recent_errors();
  lua_createtable(L, static_cast<int>(errors.size()), 0);
  for (std::size_t i = 0; i < errors.size(); ++i) {
    lua_pushstring(L, errors[i].c_str());
    lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
  }
  return 1;
}

int LogL(lua_State* L) {
  const auto& log = Loop(L)->host().log();
  const lua_Integer n = luaL_optinteger(L, 1, 10);
  luaL_argcheck(L, n >= 0, 1, "a number of lines >= 0");
  const std::size_t first = log.size() > static_cast<std::size_t>(n) ? log.size() - n : 0;
  lua_createtable(L, static_cast<int>(log.size() - first), 0);
  for (std::size_t i = first; i < log.size(); ++i) {
    lua_pushstring(L, log[i].c_str());
    lua_rawseti(L, -2, static_cast<lua_Integer>(i - first + 1));
  }
  return 1;
}

const char* kHelp =
    "ctx          what the mission sees (live): ctx.pose, ctx.windows, ctx.best, ...\n"
    "mission      the mission table\n"
    "reload()     reload the mission file now\n"
    "request(...) mission.request(...), e.g. request(\"fly_through\", 3), request(\"cancel\")\n"
    "status()     time, state, errors, reloads, refused (and why) and cut commands\n"
    "errors()     the last mission errors with tracebacks\n"
    "log([n])     the last n lines of cmd:log\n"
    "uavm.*       the uavm library; sim.* the simulator's test API (in the simulator)\n";

int HelpL(lua_State* L) {
  lua_pushstring(L, kHelp);
  return PrintL(L);
}

void PrettyValue(lua_State* L, int index, int depth, int max_depth, std::vector<const void*>* seen, std::string* out);

bool IsIdentifier(const char* s) {
  static const std::set<std::string> keywords = {"and", "break", "do", "else", "elseif", "end", "false", "for",
                                                 "function", "goto", "if", "in", "local", "nil", "not", "or",
                                                 "repeat", "return", "then", "true", "until", "while"};
  if (!s || !(*s == '_' || std::isalpha(static_cast<unsigned char>(*s)))) return false;
  for (const char* p = s; *p; ++p)
    if (!(*p == '_' || std::isalnum(static_cast<unsigned char>(*p)))) return false;
  return !keywords.count(s);
}

void PrettyTable(lua_State* L, int t, int depth, int max_depth, std::vector<const void*>* seen, std::string* out) {
  const void* id = lua_topointer(L, t);
  if (std::find(seen->begin(), seen->end(), id) != seen->end()) {
    *out += "<cycle>";
    return;
  }
  if (depth >= max_depth) {
    *out += "{...}";
    return;
  }
  seen->push_back(id);
  // Array part in order, then the other keys sorted by their printed form.
  const lua_Integer n = static_cast<lua_Integer>(lua_rawlen(L, t));
  std::vector<std::string> items;
  constexpr std::size_t kMaxItems = 40;
  for (lua_Integer i = 1; i <= n && items.size() < kMaxItems; ++i) {
    lua_rawgeti(L, t, i);
    std::string v;
    PrettyValue(L, lua_gettop(L), depth + 1, max_depth, seen, &v);
    lua_pop(L, 1);
    items.push_back(v);
  }
  std::vector<std::pair<std::string, std::string>> fields;
  std::size_t total = static_cast<std::size_t>(n);
  lua_pushnil(L);
  while (lua_next(L, t)) {
    const bool in_array = lua_isinteger(L, -2) && lua_tointeger(L, -2) >= 1 && lua_tointeger(L, -2) <= n;
    if (!in_array) {
      ++total;
      if (fields.size() < kMaxItems) {
        std::string k;
        if (lua_type(L, -2) == LUA_TSTRING && IsIdentifier(lua_tostring(L, -2))) {
          k = lua_tostring(L, -2);
        } else {
          std::string inner;
          PrettyValue(L, lua_gettop(L) - 1, max_depth, max_depth, seen, &inner);
          k = "[" + inner + "]";
        }
        std::string v;
        PrettyValue(L, lua_gettop(L), depth + 1, max_depth, seen, &v);
        fields.push_back({k, v});
      }
    }
    lua_pop(L, 1);
  }
  seen->pop_back();
  std::sort(fields.begin(), fields.end());
  for (const auto& [k, v] : fields) items.push_back(k + " = " + v);
  if (total > items.size()) items.push_back("... (" + std::to_string(total - items.size()) + " more)");
  if (items.empty()) {
    *out += "{}";
    return;
  }
  std::size_t length = 0;
  bool nested = false;
  for (const auto& i : items) {
    length += i.size() + 2;
    nested = nested || i.find('\n') != std::string::npos;
  }
  if (length + 4 * depth <= 72 && !nested) {
    *out += "{ ";
    for (std::size_t i = 0; i < items.size(); ++i) *out += (i ? ", " : "") + items[i];
    *out += " }";
    return;
  }
  // One item per line, indented under the brace.
  const std::string indent(2 * (depth + 1), ' ');
  *out += "{\n";
  for (const auto& i : items) *out += indent + i + ",\n";
  *out += std::string(2 * depth, ' ') + "}";
}

void PrettyValue(lua_State* L, int index, int depth, int max_depth, std::vector<const void*>* seen, std::string* out) {
  index = lua_absindex(L, index);
  switch (lua_type(L, index)) {
    case LUA_TSTRING: {
      lua_getglobal(L, "string");
      lua_getfield(L, -1, "format");
      lua_pushstring(L, "%q");
      lua_pushvalue(L, index);
      lua_call(L, 2, 1);
      *out += lua_tostring(L, -1);
      lua_pop(L, 2);
      return;
    }
    case LUA_TNUMBER:
      if (lua_isinteger(L, index)) {
        *out += std::to_string(lua_tointeger(L, index));
      } else {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.14g", lua_tonumber(L, index));
        *out += buf;
      }
      return;
    case LUA_TTABLE:
      if (luaL_getmetafield(L, index, "__tostring") != LUA_TNIL) {
        lua_pop(L, 1);
        break;
      }
      PrettyTable(L, index, depth, max_depth, seen, out);
      return;
    default:
      break;
  }
  *out += luaL_tolstring(L, index, nullptr);
  lua_pop(L, 1);
}

// Keys of the value on top of the stack (a table's own keys and those of __index
// tables up its metatables; a userdata's metatable __index).
void CollectKeys(lua_State* L, std::set<std::string>* keys, int guard = 0) {
  const int v = lua_gettop(L);
  if (lua_istable(L, v)) {
    lua_pushnil(L);
    while (lua_next(L, v)) {
      if (lua_type(L, -2) == LUA_TSTRING) keys->insert(lua_tostring(L, -2));
      lua_pop(L, 1);
    }
  }
  if (guard < 4 && luaL_getmetafield(L, v, "__index") != LUA_TNIL) {
    if (lua_istable(L, -1)) CollectKeys(L, keys, guard + 1);
    lua_pop(L, 1);
  }
}

// --- Operator requests at the prompt (firsthour): hold(), resume(), land(), home(),
// abort() work whatever the mission (EngineLoop::Operator); request() without a mission
// request function says so and points to them; help() lists them.
int OperatorL(lua_State* L) {
  auto* loop = static_cast<EngineLoop*>(lua_touserdata(L, lua_upvalueindex(1)));
  const std::string why = loop->Operator(lua_tostring(L, lua_upvalueindex(2)));
  if (!why.empty()) return luaL_error(L, "%s", why.c_str());
  char line[96];
  std::snprintf(line, sizeof line, "operator: %s (t = %.1f s)", lua_tostring(L, lua_upvalueindex(2)), loop->last_uav().t);
  lua_pushstring(L, line);
  return 1;
}

int OperatorRequestL(lua_State* L) {
  auto* loop = static_cast<EngineLoop*>(lua_touserdata(L, lua_upvalueindex(1)));
  loop->host().PushMission();
  const bool has_request = lua_getfield(L, -1, "request") == LUA_TFUNCTION;
  lua_pop(L, 2);
  if (!has_request) {
    const char* what = luaL_optstring(L, 1, "");
    return luaL_error(L,
                      "request(\"%s\"): the mission %s takes no requests (it has no M.request); the operator's "
                      "hold(), resume(), land(), home() and abort() work in every mission",
                      what, loop->host().path().c_str());
  }
  lua_pushvalue(L, lua_upvalueindex(2));  // the prompt's own request()
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
  return lua_gettop(L);
}

const char* kOperatorHelp =
    "hold()       operator: hover where the UAV is (the mission is paused)\n"
    "resume()     operator: hand back to the mission\n"
    "land()       operator: land here (the mission then finishes: failure)\n"
    "home()       operator: fly back above the start at this altitude, then land\n"
    "abort()      operator: finish the mission with failure, and hover\n";

int OperatorHelpL(lua_State* L) {
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_call(L, 0, 0);
  lua_pushstring(L, kOperatorHelp);
  return PrintL(L);
}

// status() with the operator override's state (status().operator, nil when the mission flies).
int OperatorStatusL(lua_State* L) {
  auto* loop = static_cast<EngineLoop*>(lua_touserdata(L, lua_upvalueindex(1)));
  lua_pushvalue(L, lua_upvalueindex(2));
  lua_call(L, 0, 1);
  const std::string state = loop->OperatorState();
  if (lua_istable(L, -1) && !state.empty()) {
    lua_pushstring(L, state.c_str());
    lua_setfield(L, -2, "operator");
  }
  return 1;
}

// Into the prompt's globals table at `env`.
void InstallOperatorGlobals(lua_State* L, int env, EngineLoop* loop) {
  for (const char* name : {"hold", "resume", "land", "home", "abort"}) {
    lua_pushlightuserdata(L, loop);
    lua_pushstring(L, name);
    lua_pushcclosure(L, OperatorL, 2);
    lua_setfield(L, env, name);
  }
  lua_pushlightuserdata(L, loop);
  lua_getfield(L, env, "request");
  lua_pushcclosure(L, OperatorRequestL, 2);
  lua_setfield(L, env, "request");
  lua_pushlightuserdata(L, loop);
  lua_getfield(L, env, "status");
  lua_pushcclosure(L, OperatorStatusL, 2);
  lua_setfield(L, env, "status");
  lua_getfield(L, env, "help");
  lua_pushcclosure(L, OperatorHelpL, 1);
  lua_setfield(L, env, "help");
}
// --- end of the operator requests (firsthour)

}  // namespace

ReplEvaluator::ReplEvaluator(EngineLoop* loop) : loop_(loop) { InstallEnvironment(); }

void ReplEvaluator::InstallEnvironment() {
  lua_State* L = loop_->host().sandbox().L();
  lua_newtable(L);  // the prompt's globals
  const int env = lua_gettop(L);
  static const luaL_Reg fns[] = {{"print", PrintL},   {"reload", ReloadL}, {"request", RequestL}, {"status", StatusL},
                                 {"errors", ErrorsL}, {"log", LogL},       {"help", HelpL},       {nullptr, nullptr}};
  lua_pushlightuserdata(L, this);
  lua_pushlightuserdata(L, loop_);
  luaL_setfuncs(L, fns, 2);
  InstallOperatorGlobals(L, env, loop_);  // hold(), land(), home(), ... (firsthour)
  lua_newtable(L);  // metatable: ctx and mission are looked up live, then the mission's globals
  lua_pushlightuserdata(L, loop_);
  lua_pushcclosure(
      L,
      [](lua_State* L) -> int {
        auto* loop = static_cast<EngineLoop*>(lua_touserdata(L, lua_upvalueindex(1)));
        const char* k = lua_tostring(L, 2);
        if (k && std::strcmp(k, "ctx") == 0) {
          loop->host().PushContext();
          return 1;
        }
        if (k && std::strcmp(k, "mission") == 0) {
          loop->host().PushMission();
          return 1;
        }
        lua_pushglobaltable(L);
        lua_pushvalue(L, 2);
        lua_rawget(L, -2);
        return 1;
      },
      1);
  lua_setfield(L, -2, "__index");
  lua_setmetatable(L, env);
  env_ref_ = luaL_ref(L, LUA_REGISTRYINDEX);
}

ReplResult ReplEvaluator::Evaluate(const std::string& chunk) {
  ReplResult r;
  r.output = notes_;
  notes_.clear();
  lua_State* L = loop_->host().sandbox().L();
  const int top = lua_gettop(L);
  const std::string as_expression = "return " + chunk + ";";
  if (luaL_loadbufferx(L, as_expression.data(), as_expression.size(), "=repl", "t") != LUA_OK) {
    lua_pop(L, 1);
    if (luaL_loadbufferx(L, chunk.data(), chunk.size(), "=repl", "t") != LUA_OK) {
      const std::string msg = lua_tostring(L, -1);
      lua_settop(L, top);
      static const std::string eof = "<eof>";
      if (msg.size() >= eof.size() && msg.compare(msg.size() - eof.size(), eof.size(), eof) == 0) {
        r.status = ReplResult::Status::kIncomplete;
        return r;
      }
      r.status = ReplResult::Status::kError;
      r.output += msg + "\n";
      return r;
    }
  }
  lua_rawgeti(L, LUA_REGISTRYINDEX, env_ref_);
  lua_setupvalue(L, -2, 1);  // _ENV of the chunk
  std::string out;
  g_out = &out;
  std::string error;
  bool ok = loop_->host().sandbox().Call(0, LUA_MULTRET, &error);
  if (ok) {
    // Printing runs __tostring and __name of the script's values: a protected call of its
    // own under the budget, like the chunk.
    const int n = lua_gettop(L) - top;
    std::string line;
    std::vector<const void*> seen;
    ok = loop_->host().sandbox().Run(n, [&](lua_State* L) {
      for (int i = 1; i <= n; ++i) {
        if (i > 1) line += "\t";
        seen.clear();
        PrettyValue(L, i, 0, 3, &seen, &line);
      }
    }, &error);
    if (ok && n > 0) out += line + "\n";
    if (!ok) error = "printing the result failed: " + error;
  }
  g_out = nullptr;
  lua_settop(L, top);
  r.output += out;
  if (!ok) {
    r.status = ReplResult::Status::kError;
    r.output += error + "\n";
  }
  return r;
}

std::string ReplEvaluator::Pretty(lua_State* L, int index, int max_depth) {
  std::string out;
  std::vector<const void*> seen;
  PrettyValue(L, index, 0, max_depth, &seen, &out);
  return out;
}

std::vector<std::string> ReplEvaluator::Complete(const std::string& word) {
  lua_State* L = loop_->host().sandbox().L();
  const int top = lua_gettop(L);
  std::set<std::string> keys;
  // Split "a.b:c" into the path ("a", "b"), the separator before the last part and the part.
  const std::size_t cut = word.find_last_of(".:");
  const std::string head = cut == std::string::npos ? "" : word.substr(0, cut + 1);
  const std::string part = cut == std::string::npos ? word : word.substr(cut + 1);
  // A protected call under the budget: a path through the script's tables may meet a
  // metamethod (the globals' __index), which then cannot abort or hang the engine.
  std::string error;
  loop_->host().sandbox().Run(0, [&](lua_State* L) {
  lua_rawgeti(L, LUA_REGISTRYINDEX, env_ref_);
  if (cut == std::string::npos) {
    // The prompt's names, the live ones and the mission's globals.
    for (const char* k : {"ctx", "mission"}) keys.insert(k);
    CollectKeys(L, &keys);
    lua_pushglobaltable(L);
    CollectKeys(L, &keys);
    for (const char* k : {"and", "break", "do", "else", "elseif", "end", "false", "for", "function", "if", "in",
                          "local", "nil", "not", "or", "repeat", "return", "then", "true", "until", "while"})
      keys.insert(k);
  } else {
    // Walk the path through plain field reads (rawget on tables, __index tables on
    // userdata): completion never runs user code.
    std::size_t start = 0;
    bool ok = true;
    while (ok && start < cut) {
      const std::size_t end = word.find_first_of(".:", start);
      const std::string name = word.substr(start, end - start);
      const int holder = lua_gettop(L);
      if (holder == 1 && (name == "ctx" || name == "mission")) {
        name == "ctx" ? loop_->host().PushContext() : loop_->host().PushMission();
      } else if (lua_istable(L, holder)) {
        lua_pushstring(L, name.c_str());
        lua_rawget(L, holder);
        if (lua_isnil(L, -1) && holder == 1) {
          lua_pop(L, 1);
          lua_pushglobaltable(L);
          lua_pushstring(L, name.c_str());
          lua_rawget(L, -2);
          lua_remove(L, -2);
        }
      } else if (luaL_getmetafield(L, holder, "__index") == LUA_TTABLE) {
        lua_pushstring(L, name.c_str());
        lua_rawget(L, -2);
        lua_remove(L, -2);
      } else {
        ok = false;
        break;
      }
      ok = !lua_isnil(L, -1);
      start = end + 1;
    }
    if (ok) CollectKeys(L, &keys);
  }
  }, &error);
  lua_settop(L, top);
  std::vector<std::string> out;
  for (const auto& k : keys)
    if (k.compare(0, part.size(), part) == 0) out.push_back(head + k);
  return out;
}

}  // namespace uavm::runtime
