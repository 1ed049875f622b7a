// read_file.h — A whole text file as a string (test support; empty when unreadable).
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace uavm::testing {

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace uavm::testing
