// docs_test.cc — Every field of every *Params struct in engine/ is described; the
// architecture picture names every target.
//
// Parameters that users can set must not drift from their description
// (engine/parameters.cc), from which docs/parameters.md, the Lua option readers and the
// configuration file are made: this reads the headers as text, so a new field without a
// description fails here (params_docs_test.cc checks the docs against the descriptions).
#include <gtest/gtest.h>

#include "engine/parameters.h"
#include "tests/support/read_file.h"

#include <dirent.h>

#include <cstdio>
#include <cstdlib>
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

void Headers(const std::string& dir, std::vector<std::string>* out) {
  DIR* d = opendir(dir.c_str());
  if (!d) return;
  while (dirent* e = readdir(d)) {
    const std::string name = e->d_name;
    if (name == "." || name == "..") continue;
    const std::string path = dir + "/" + name;
    if (name.size() > 2 && name.substr(name.size() - 2) == ".h") out->push_back(path);
    else if (name.find('.') == std::string::npos) Headers(path, out);
  }
  closedir(d);
}

TEST(Docs, EveryParameterIsDescribed) {
  const std::string root = UAVM_SOURCE_DIR;
  // Described members, by struct: the first component of each member path.
  std::map<std::string, std::set<std::string>> described;
  for (const uavm::DescribedStruct& d : uavm::AllDescriptions())
    for (const uavm::ParamSpec& f : d.fields) described[d.type_name].insert(f.member.substr(0, f.member.find('.')));
  // EnginePipelineParams groups described structs (the configuration's pipeline.* tables).
  described["EnginePipelineParams"] = {"lidar", "depth", "estimator", "dark_gaps", "altitude", "opening"};
  std::vector<std::string> headers;
  Headers(root + "/engine", &headers);
  ASSERT_FALSE(headers.empty());
  // The body ends at the first "};" at the start of a line (initialisers use braces).
  const std::regex params_struct("struct (\\w+Params|CommandLimits|AprioriWindow) \\{([\\s\\S]*?)\n\\};");
  // A member line: type, then one or more names, each optionally with an initialiser.
  const std::regex member("^\\s*(?:std::[\\w:<>, ]+|[\\w:]+(?:<[\\w:, ]+>)?)\\s+(\\w+)(?:\\s*=[^,;]*)?((?:,\\s*\\w+(?:\\s*=[^,;]*)?)*)\\s*;");
  int fields = 0;
  std::set<std::string> structs;
  for (const std::string& h : headers) {
    const std::string text = Read(h);
    for (auto it = std::sregex_iterator(text.begin(), text.end(), params_struct); it != std::sregex_iterator(); ++it) {
      const std::string type = (*it)[1];
      structs.insert(type);
      std::set<std::string> parsed;
      std::istringstream body((*it)[2].str());
      std::string line;
      while (std::getline(body, line)) {
        std::string code = line.substr(0, line.find("//"));
        code = std::regex_replace(code, std::regex("\\{[^}]*\\}"), "{}");      // {1, 2, 3} initialisers
        code = std::regex_replace(code, std::regex("\\([^)]*\\)"), "()");      // DegToRad(20.0)
        std::smatch m;
        if (!std::regex_search(code, m, member)) continue;
        std::vector<std::string> names = {m[1]};
        const std::string rest = m[2];
        const std::regex more(",\\s*(\\w+)");
        for (auto jt = std::sregex_iterator(rest.begin(), rest.end(), more); jt != std::sregex_iterator(); ++jt)
          names.push_back((*jt)[1]);
        for (const std::string& n : names) {
          ++fields;
          parsed.insert(n);
          if (std::getenv("UAVM_DOCS_TEST_VERBOSE")) std::printf("%s::%s\n", type.c_str(), n.c_str());
          EXPECT_TRUE(described[type].count(n)) << type << "::" << n << " (" << h << ") has no description in engine/parameters.cc";
        }
      }
      for (const std::string& n : described[type])
        EXPECT_TRUE(parsed.count(n)) << type << ": the description names " << n << ", which the parser did not see in " << h;
    }
  }
  for (const uavm::DescribedStruct& d : uavm::AllDescriptions())
    EXPECT_TRUE(structs.count(d.type_name)) << d.type_name << " not found in engine/ headers";
  EXPECT_GT(fields, 110);  // the parser still sees them all
}

}  // namespace

namespace {

// Every CMake target of the tree outside tests/ is in the picture of docs/architecture.md,
// and every uavm_* target the picture names exists: the picture matches the build.
TEST(Docs, TheArchitecturePictureNamesEveryTarget) {
  const std::string root = UAVM_SOURCE_DIR;
  const std::string doc = Read(root + "/docs/architecture.md");
  std::set<std::string> targets;
  const std::regex def(R"((?:add_library|add_executable)\(\s*([A-Za-z0-9_-]+))");
  for (const char* dir : {"engine", "bindings", "runtime", "drivers", "drivers/sim", "drivers/lcm", "drivers/report",
                          "drivers/synthetic", "programs"}) {
    const std::string cmake = Read(root + "/" + dir + "/CMakeLists.txt");
    for (std::sregex_iterator it(cmake.begin(), cmake.end(), def), end; it != end; ++it) targets.insert((*it)[1]);
  }
  EXPECT_GE(targets.size(), 10u);
  for (const std::string& t : targets) {
    if (t == "uavm_lua_headers" || t == "uavm_lcm_types" || t == "uavm-demo") continue;  // helpers, the demo
    EXPECT_NE(doc.find(t), std::string::npos) << "target " << t << " is not in docs/architecture.md";
  }
  const std::regex named(R"(\buavm_[a-z_]+\b)");
  for (std::sregex_iterator it(doc.begin(), doc.end(), named), end; it != end; ++it)
    EXPECT_TRUE(targets.count(it->str())) << "docs/architecture.md names " << it->str() << ", which is no target";
}

}  // namespace
