// lua_api_docs_test.cc — Every name bound into Lua is in docs/lua-api.md.
//
// Reads the bindings' sources as text: the functions registered in luaL_Reg arrays, and
// the ctx fields the host sets, must each appear in backticks in the API doc.
#include <gtest/gtest.h>

#include "tests/support/read_file.h"

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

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
  EXPECT_GT(names, 30);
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
  EXPECT_GT(names, 15);
}

}  // namespace
