// world_loader.h — Reads a world from a Lua file, strictly (schema: docs/worlds.md).
//
// The file runs in a sandbox (no io, os, require or file loading; an instruction budget)
// and must return a table. Every key is checked: an unknown key, a wrong type, a bad
// value or impossible geometry is an error naming the file and the key path
// ("worlds/x.lua: walls[2].openings[1].width: expected a number > 0, got -1"), the way
// Cartographer's parameter dictionary refuses a misspelt parameter. Syntax and runtime
// errors in the file come with Lua's own file:line.
#pragma once

#include <stdexcept>
#include <string>

#include "drivers/sim/world.h"

namespace uavm::sim {

class WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws WorldError.
World LoadWorldFile(const std::string& path);
// The same for Lua source held in memory; `chunk_name` names it in messages.
World LoadWorldString(const std::string& source, const std::string& chunk_name);

}  // namespace uavm::sim
