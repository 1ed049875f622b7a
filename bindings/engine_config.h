// engine_config.h — The engine configuration file, and Lua tables read through the
// parameter descriptions.
//
// A configuration is a Lua file that returns a table of every engine parameter: the
// estimation mode, the a-priori windows, the pipeline's groups (lidar, depth, estimator,
// dark_gaps, altitude), the bumper, the command limits and geofence, the defaults of
// uavm.WallFollower{} and the runner's input checks (docs/configuration.md; every key
// with its default: examples/configs/default.lua). It is read strictly, like a world: the
// file runs in a state of its own (base, string, table and math only; a memory cap and an
// instruction budget), and every key is checked against the descriptions
// (engine/parameters.h) — an unknown key, a wrong type or a value out of range is an
// error naming the file and the key path:
//
//   cfg.lua: pipeline.lidar.d_thr_sef: expected a number in (0, 5] m, got -1
//   cfg.lua: pipeline.lidr: unknown key (known here: lidar, depth, estimator, dark_gaps, altitude, opening)
//
// Keys left out keep their defaults. EffectiveConfigLua writes a configuration back with
// every value, so that a report or a log carries exactly what flew and loading it again
// gives the same configuration.
//
// The Lua option readers of the `uavm` library (uavm.LidarDetector{...}, DepthDetector,
// WindowEstimator, AltitudeFilter, WallFollower) read their tables through the same
// descriptions (ReadParamOptions).
#pragma once

#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include "engine/common/parameters.h"
#include "engine/engine_pipeline.h"
#include "engine/parameters.h"

struct lua_State;

namespace uavm::lua {

struct EngineConfig {
  EstimationMode mode = EstimationMode::kLidarApriori;
  std::vector<AprioriWindow> apriori;  // the mission knowledge of thesis 3.3 (a-priori modes)
  EnginePipelineParams pipeline;
  bool bumper_enabled = true;
  BumperParams bumper;
  CommandLimits limits;                // speed limits and the geofence
  WallFollowParams wall_follow;        // what uavm.WallFollower{} starts from in missions
  InputCheckParams runner;             // stale odometry, silent sensors
};

// One table of described parameters in a configuration: its key path ("pipeline.lidar")
// and its fields bound to a configuration; `validate` checks the cross-field conditions.
struct ConfigGroup {
  std::string path;
  std::string type_name;  // the struct described ("LidarDetectorParams")
  std::vector<ParamRef> fields;
  std::function<std::string()> validate;
};
// Every group, in the order of the file: pipeline.lidar, pipeline.depth,
// pipeline.estimator, pipeline.dark_gaps, pipeline.altitude, pipeline.opening, bumper, limits, wall_follow,
// runner. `bumper` holds `enabled` (bumper_enabled) before the BumperParams fields.
std::vector<ConfigGroup> ConfigGroups(EngineConfig* config);

// Reads a configuration file over the defaults in *out. False with the error (file and key
// path, or Lua's file:line) in *error; *out is then unchanged.
bool LoadEngineConfigFile(const std::string& path, EngineConfig* out, std::string* error);
// The same for source held in memory; `chunk_name` names it in messages.
bool LoadEngineConfigString(const std::string& source, const std::string& chunk_name, EngineConfig* out,
                            std::string* error);

// The configuration as a config file: every key with its value, unit, range and doc.
std::string EffectiveConfigLua(const EngineConfig& config);

// --- Lua option tables ----------------------------------------------------------------

// Reads the table at `index` into `fields`: each key must be a field's name or one of
// `extra` (which the caller reads itself), with a value of the field's type in its range.
// Returns "" or the error: "unknown option 'w_toll' (known: d_thr_sef, ...)" or
// "d_thr_sef: expected a number in (0, 5] m, got -1".
std::string ReadParamOptions(lua_State* L, int index, const std::vector<ParamRef>& fields,
                             const std::vector<std::string>& extra = {});

// Reads the options table at `arg` (none or nil: nothing changes) into *params through its
// description, then checks the cross-field conditions. A bad table raises the Lua error
// "bad argument #arg to 'F' (<error>)".
template <typename P>
void ReadDescribedOptions(lua_State* L, int arg, P* params, std::initializer_list<const char*> extra = {});

// Reads a list of {width =, height =, altitude =} (each key required) at `index`; "" or
// the error ("[2].width: expected a number in (0, 50] m, got -1").
std::string ReadAprioriList(lua_State* L, int index, std::vector<AprioriWindow>* out);

// The defaults uavm.WallFollower{} starts from in this state (compiled defaults until set).
// Defined in lua_uavm.cc.
void SetWallFollowDefaults(lua_State* L, const WallFollowParams& params);
WallFollowParams WallFollowDefaults(lua_State* L);

// --- implementation -------------------------------------------------------------------

namespace config_detail {
bool IsNoneOrNil(lua_State* L, int arg);
void CheckTable(lua_State* L, int arg);  // luaL_checktype
// Pushes the error message and returns true when reading failed. Every C++ object of the
// reading is gone when it returns, so luaL_argerror's long jump skips no destructor.
bool PushOptionsError(lua_State* L, int arg, const std::vector<ParamRef>& fields, std::initializer_list<const char*> extra,
                      const std::function<std::string()>& validate);
[[noreturn]] void RaiseArgError(lua_State* L, int arg);  // with the message on top
}  // namespace config_detail

template <typename P>
void ReadDescribedOptions(lua_State* L, int arg, P* params, std::initializer_list<const char*> extra) {
  if (config_detail::IsNoneOrNil(L, arg)) return;
  config_detail::CheckTable(L, arg);
  if (config_detail::PushOptionsError(L, arg, Bind(Description<P>(), params), extra,
                                      [params] { return Validate(*params); }))
    config_detail::RaiseArgError(L, arg);
}

}  // namespace uavm::lua
