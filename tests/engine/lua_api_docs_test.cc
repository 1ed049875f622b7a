// lua_api_docs_test.cc — Every name bound into Lua is in docs/lua-api.md, with its parameters.
//
// Reads the bindings' sources as text: the functions registered in luaL_Reg arrays, and
// the ctx fields the host sets, must each appear in backticks in the API doc; each
// registered function's signature in docs/lua-api.md must be the one docs/uavm.lua
// annotates, and neither may show a function that is not registered.
#include <gtest/gtest.h>

#include "tests/support/read_file.h"

#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using uavm::testing::ReadFile;
std::string Read(const std::string& path) { return ReadFile(path); }

TEST(Docs, EveryBoundLuaNameIsDocumented) {
  const std::string root = UAVM_SOURCE_DIR;
  const std::string doc = Read(root + "/docs/lua-api.md");
  ASSERT_FALSE(doc.empty());
  int names = 0;
  // cmd methods: registered in mission_host.cc's methods[] as {"name", CmdName}.
  const std::string host = Read(root + "/bindings/mission_host.cc");
  const std::regex reg("\\{\"(\\w+)\", (Cmd\\w+|\\w+L)\\}");
  for (auto it = std::sregex_iterator(host.begin(), host.end(), reg); it != std::sregex_iterator(); ++it, ++names)
    EXPECT_NE(doc.find("`cmd:" + (*it)[1].str()), std::string::npos) << "cmd:" << (*it)[1] << " is not documented";
  const std::string lib = Read(root + "/bindings/lua_uavm.cc");
  for (auto it = std::sregex_iterator(lib.begin(), lib.end(), reg); it != std::sregex_iterator(); ++it, ++names)
    EXPECT_TRUE(doc.find("`uavm." + (*it)[1].str()) != std::string::npos ||
                doc.find("`wf:" + (*it)[1].str()) != std::string::npos)
        << (*it)[1] << " (uavm library) is not documented";
  // ctx fields: SetNumber(L, idx, "name", ...) and lua_setfield(L, idx, "name").
  const std::regex field("(?:SetNumber\\(L, \\w+, |lua_setfield\\(L, (?:ctx|w|pose), )\"(\\w+)\"");
  for (auto it = std::sregex_iterator(host.begin(), host.end(), field); it != std::sregex_iterator(); ++it, ++names)
    EXPECT_TRUE(doc.find("`" + (*it)[1].str() + "`") != std::string::npos ||
                doc.find("`ctx." + (*it)[1].str() + "`") != std::string::npos)
        << "ctx field '" << (*it)[1] << "' is not documented";
  // The engine objects, uavm.Sim and the simulator test API: `name(` after '.' or ':'.
  for (const char* file : {"/bindings/lua_engine_objects.cc", "/programs/lua_sim.cc", "/programs/sim_mission.cc"}) {
    const std::string code = Read(root + file);
    for (auto it = std::sregex_iterator(code.begin(), code.end(), reg); it != std::sregex_iterator(); ++it, ++names) {
      const std::string n = (*it)[1].str();
      EXPECT_TRUE(doc.find("." + n + "(") != std::string::npos || doc.find(":" + n + "(") != std::string::npos ||
                  doc.find("`uavm." + n) != std::string::npos)
          << n << " (" << file << ") is not documented in docs/lua-api.md";
    }
  }
  // The REPL's functions, in docs/repl.md.
  const std::string repl_doc = Read(root + "/docs/repl.md");
  const std::string repl = Read(root + "/runtime/repl_evaluator.cc");
  for (auto it = std::sregex_iterator(repl.begin(), repl.end(), reg); it != std::sregex_iterator(); ++it, ++names)
    EXPECT_NE(repl_doc.find("`" + (*it)[1].str() + "("), std::string::npos) << (*it)[1] << " (REPL) is not in docs/repl.md";
  EXPECT_GT(names, 60);
}

// The LuaLS annotation file declares every bound function and method.
TEST(Docs, EveryBoundLuaNameIsAnnotated) {
  const std::string root = UAVM_SOURCE_DIR;
  const std::string ann = Read(root + "/docs/uavm.lua");
  ASSERT_FALSE(ann.empty());
  const std::regex reg("\\{\"(\\w+)\", (Cmd\\w+|\\w+L)\\}");
  int names = 0;
  const std::string host = Read(root + "/bindings/mission_host.cc");
  for (auto it = std::sregex_iterator(host.begin(), host.end(), reg); it != std::sregex_iterator(); ++it, ++names)
    EXPECT_NE(ann.find("function Command:" + (*it)[1].str() + "("), std::string::npos) << "Command:" << (*it)[1];
  const std::string lib = Read(root + "/bindings/lua_uavm.cc");
  for (auto it = std::sregex_iterator(lib.begin(), lib.end(), reg); it != std::sregex_iterator(); ++it, ++names)
    EXPECT_TRUE(ann.find("function uavm." + (*it)[1].str() + "(") != std::string::npos ||
                ann.find("function WallFollower:" + (*it)[1].str() + "(") != std::string::npos)
        << (*it)[1] << " is not annotated in docs/uavm.lua";
  for (const char* file : {"/bindings/lua_engine_objects.cc", "/programs/lua_sim.cc"}) {
    const std::string code = Read(root + file);
    for (auto it = std::sregex_iterator(code.begin(), code.end(), reg); it != std::sregex_iterator(); ++it, ++names) {
      const std::regex declared("function \\w+[.:]" + (*it)[1].str() + "\\(");
      EXPECT_TRUE(std::regex_search(ann, declared)) << (*it)[1] << " (" << file << ") is not annotated in docs/uavm.lua";
    }
  }
  EXPECT_GT(names, 40);
}

}  // namespace

namespace {

// --- signature by signature -------------------------------------------------------------
//
// The registration tables (luaL_Reg arrays and the functions set by hand) say what Lua
// can call; docs/uavm.lua says each one's parameters (---@param, `?` for optional ones);
// docs/lua-api.md must show each with the same parameters (`[...]` for optional ones),
// and neither may show a function that is not registered.

struct Param {
  std::string name;  // "" = a literal in the docs ({inside, estimates}, "xy"): any name
  bool optional = false;
};
using Signature = std::vector<Param>;

std::string Squeeze(std::string s) {  // newlines and runs of blanks to one blank
  s = std::regex_replace(s, std::regex("\\s+"), " ");
  return s;
}

// Registered functions as "Class.name": methods of a class defined by DefineClass(L,
// kXMeta, array, ...) (kXMeta = "uavm.X"), and the tables this test knows.
std::set<std::string> Registered() {
  const std::string root = UAVM_SOURCE_DIR;
  const std::map<std::string, std::string> tables = {{"mission_host.cc:methods", "Command"},
                                                     {"lua_uavm.cc:kFunctions", "uavm"},
                                                     {"lua_engine_objects.cc:fns", "uavm"},
                                                     {"sim_mission.cc:fns", "sim"}};
  std::set<std::string> out;
  for (const char* file : {"bindings/mission_host.cc", "bindings/lua_uavm.cc", "bindings/lua_engine_objects.cc",
                           "bindings/lua_exploration.cc", "programs/lua_sim.cc", "programs/sim_mission.cc"}) {
    const std::string code = Read(root + "/" + file);
    const std::string base = std::string(file).substr(std::string(file).find('/') + 1);
    std::map<std::string, std::string> meta;  // kXMeta -> X
    const std::regex meta_def("constexpr const char\\* (k\\w+Meta) = \"uavm\\.(\\w+)\"");
    for (std::sregex_iterator it(code.begin(), code.end(), meta_def), end; it != end; ++it) meta[(*it)[1]] = (*it)[2];
    std::map<std::string, std::string> defined;  // array -> class
    const std::regex define("DefineClass\\(L, (k\\w+Meta), (\\w+),");
    for (std::sregex_iterator it(code.begin(), code.end(), define), end; it != end; ++it) defined[(*it)[2]] = meta[(*it)[1]];
    const std::regex array("luaL_Reg (\\w+)\\[\\] = \\{([^;]*)\\};");
    const std::regex entry("\\{\"(\\w+)\", \\w+\\}");
    for (std::sregex_iterator it(code.begin(), code.end(), array), end; it != end; ++it) {
      const std::string var = (*it)[1];
      std::string cls = defined.count(var) ? defined[var] : "";
      if (cls.empty() && tables.count(base + ":" + var)) cls = tables.at(base + ":" + var);
      EXPECT_FALSE(cls.empty()) << file << ": luaL_Reg " << var << " is registered as what? (teach this test)";
      const std::string body = (*it)[2];
      for (std::sregex_iterator jt(body.begin(), body.end(), entry); jt != end; ++jt) out.insert(cls + "." + (*jt)[1].str());
    }
    // Functions set by hand into the uavm table: lua_pushcfunction(L, F); lua_setfield(L, -2, "Name").
    const std::regex by_hand("lua_pushcfunction\\(L, \\w+\\);\\s*lua_setfield\\(L, -2, \"([A-Z]\\w+)\"\\)");
    for (std::sregex_iterator it(code.begin(), code.end(), by_hand), end; it != end; ++it) out.insert("uavm." + (*it)[1].str());
  }
  return out;
}

// uavm.lua: `function Class:name(a, b) end` with the ---@param lines before it.
std::map<std::string, Signature> Annotated(const std::string& ann) {
  std::map<std::string, Signature> out;
  std::istringstream in(ann);
  std::map<std::string, bool> optional;  // of the ---@param lines since the last function
  const std::regex param("^---@param (\\w+)([?]?) ");
  const std::regex fn("^function (\\w+)[.:](\\w+)\\(([^)]*)\\)");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, param)) {
      optional[m[1]] = m[2] == "?";
    } else if (std::regex_search(line, m, fn)) {
      Signature s;
      const std::string args = m[3];
      std::stringstream ss(args);
      for (std::string a; std::getline(ss, a, ',');) {
        a = std::regex_replace(a, std::regex("\\s"), "");
        if (a.empty()) continue;
        EXPECT_TRUE(optional.count(a)) << "docs/uavm.lua: " << m[1] << "." << m[2] << ": no ---@param for " << a;
        s.push_back({a, optional[a]});
      }
      out[m[1].str() + "." + m[2].str()] = s;
      optional.clear();
    } else if (line.rfind("---", 0) != 0) {
      optional.clear();
    }
  }
  return out;
}

// lua-api.md: the signatures in `...` spans outside code blocks: `cmd:line(goal, opts)`,
// `uavm.distance(a, b [, "xy"])`, `uavm.Scan{...}` (one table argument). The receiver
// names the class.
std::multimap<std::string, Signature> Documented(const std::string& doc, std::set<std::string>* classes) {
  const std::map<std::string, std::string> receivers = {
      {"cmd:", "Command"},     {"wf:", "WallFollower"},      {"scan:", "Scan"},         {"lidar:", "LidarDetector"},
      {"depth:", "DepthDetector"}, {"est:", "WindowEstimator"}, {"alt:", "AltitudeFilter"}, {"sim:", "Sim"},
      {"sim.", "sim"},          {"uavm.", "uavm"},            {"ex:", "Explorer"}};
  for (const auto& r : receivers) classes->insert(r.second);
  const std::string text = std::regex_replace(doc, std::regex("```[\\s\\S]*?```"), "");
  std::multimap<std::string, Signature> out;
  const std::regex span("`([^`]+)`");
  const std::regex call("^(\\w+[.:])(\\w+)(\\(.*\\)|\\{.*\\})$");
  for (std::sregex_iterator it(text.begin(), text.end(), span), end; it != end; ++it) {
    const std::string inner = Squeeze((*it)[1]);
    std::smatch m;
    if (!std::regex_match(inner, m, call) || !receivers.count(m[1])) continue;
    const std::string name = receivers.at(m[1]) + "." + m[2].str();
    const std::string args = m[3].str().substr(1, m[3].length() - 2);
    Signature s;
    if (m[3].str()[0] == '{') {
      s.push_back({"", false});  // f{...}: one table
    } else {
      bool optional = false;
      int depth = 0;
      std::string cur;
      auto flush = [&] {
        std::string a = std::regex_replace(cur, std::regex("^[\\s\\[]+|[\\s\\]]+$"), "");
        cur.clear();
        if (a.empty()) return;
        const bool literal = a[0] == '{' || a[0] == '"';
        s.push_back({literal ? "" : a, optional});
      };
      for (char c : args) {
        if (c == '{') ++depth;
        if (c == '}') --depth;
        if (depth == 0 && c == '[') {  // what comes after is optional, not what came before
          flush();
          optional = true;
          continue;
        }
        if (depth == 0 && c == ',') {
          flush();
          continue;
        }
        cur += c;
      }
      flush();
    }
    out.insert({name, s});
  }
  return out;
}

std::string Show(const Signature& s) {
  std::string out = "(";
  for (const Param& p : s) out += (out.size() > 1 ? ", " : "") + (p.name.empty() ? "<literal>" : p.name) + (p.optional ? "?" : "");
  return out + ")";
}

bool Matches(const Signature& doc, const Signature& ann) {
  if (doc.size() != ann.size()) return false;
  for (std::size_t i = 0; i < doc.size(); ++i)
    if (doc[i].optional != ann[i].optional || (!doc[i].name.empty() && doc[i].name != ann[i].name)) return false;
  return true;
}

TEST(Docs, EveryRegisteredFunctionIsDocumentedWithItsParameters) {
  const std::string root = UAVM_SOURCE_DIR;
  const std::set<std::string> registered = Registered();
  const std::map<std::string, Signature> annotated = Annotated(Read(root + "/docs/uavm.lua"));
  std::set<std::string> classes;
  const std::multimap<std::string, Signature> documented = Documented(Read(root + "/docs/lua-api.md"), &classes);
  EXPECT_GT(registered.size(), 45u);
  for (const std::string& f : registered) {
    const auto a = annotated.find(f);
    if (a == annotated.end()) {
      ADD_FAILURE() << f << " is registered but not annotated in docs/uavm.lua";
      continue;
    }
    const auto range = documented.equal_range(f);
    bool found = false;
    std::string seen;
    for (auto it = range.first; it != range.second; ++it) {
      found = found || Matches(it->second, a->second);
      seen += " " + Show(it->second);
    }
    EXPECT_TRUE(found) << f << Show(a->second) << " (docs/uavm.lua) is not in docs/lua-api.md with these parameters"
                       << (seen.empty() ? "" : "; it shows" + seen);
  }
  // Nothing documented or annotated that Lua cannot call.
  for (const auto& d : documented)
    EXPECT_TRUE(registered.count(d.first)) << "docs/lua-api.md shows " << d.first << Show(d.second) << ", which is not registered";
  for (const auto& a : annotated) {
    if (classes.count(a.first.substr(0, a.first.find('.')))) {
      EXPECT_TRUE(registered.count(a.first)) << "docs/uavm.lua annotates " << a.first << ", which is not registered";
    }
  }
}

}  // namespace
