// parameters.h — The one description of every parameter struct of the engine.
//
// Description<P>() is the single place where a parameter's key, unit, range, default
// (the struct's own initialiser), doc and equation are written down. The Lua option
// readers (uavm.LidarDetector{...} and friends), the engine configuration file
// (bindings/engine_config.h), docs/parameters.md, the LuaLS option classes in
// docs/uavm.lua and Validate() are made from or checked against them
// (tests/engine/parameters_test.cc, tests/engine/docs_test.cc).
#pragma once

#include <string>
#include <vector>

#include "engine/command/command_check.h"
#include "engine/common/parameters.h"
#include "engine/common/window_geometry.h"
#include "engine/estimation/altitude_filter.h"
#include "engine/estimation/window_estimator.h"
#include "engine/perception/dark_gap_verifier.h"
#include "engine/perception/depth_window_detector.h"
#include "engine/perception/lidar_window_detector.h"
#include "engine/perception/opening_check.h"
#include "engine/planning/bumper.h"
#include "engine/planning/flythrough_goals.h"
#include "engine/planning/frontier_exploration.h"
#include "engine/planning/occupancy_grid.h"
#include "engine/planning/trajectory.h"
#include "engine/planning/wall_following.h"

namespace uavm {

// The runtime's checks of a driver's input (EngineRunnerConfig in runtime/ takes them from
// here): the engine flies on a pose and on sensors, and must notice when they stop.
struct InputCheckParams {
  double stale_odometry_s = 0.2;  // [s] odometry older than this: failsafe hover
  double silent_sensor_s = 1.0;   // [s] a sensor quiet this long while others talk: a fault
};

template <typename P>
const ParamStruct<P>& Description();

template <> const ParamStruct<LidarDetectorParams>& Description<LidarDetectorParams>();
template <> const ParamStruct<DarkGapParams>& Description<DarkGapParams>();
template <> const ParamStruct<OpeningCheckParams>& Description<OpeningCheckParams>();
template <> const ParamStruct<DepthDetectorParams>& Description<DepthDetectorParams>();
template <> const ParamStruct<WindowEstimatorParams>& Description<WindowEstimatorParams>();
template <> const ParamStruct<AltitudeFilterParams>& Description<AltitudeFilterParams>();
template <> const ParamStruct<LineTrajectoryParams>& Description<LineTrajectoryParams>();
template <> const ParamStruct<FlythroughParams>& Description<FlythroughParams>();
template <> const ParamStruct<WallFollowParams>& Description<WallFollowParams>();
template <> const ParamStruct<BumperParams>& Description<BumperParams>();
template <> const ParamStruct<OccupancyGridParams>& Description<OccupancyGridParams>();
template <> const ParamStruct<FrontierParams>& Description<FrontierParams>();
template <> const ParamStruct<CommandLimits>& Description<CommandLimits>();
template <> const ParamStruct<AprioriWindow>& Description<AprioriWindow>();
template <> const ParamStruct<InputCheckParams>& Description<InputCheckParams>();

// Every description, without its type, with the defaults as Lua values (ParamValueLua):
// for the docs, the LuaLS annotations and tools. In the order of docs/parameters.md.
struct DescribedStruct {
  std::string type_name;
  std::vector<ParamSpec> fields;
  std::vector<std::string> defaults;
};
std::vector<DescribedStruct> AllDescriptions();

// The first parameter out of range (or failed cross-field condition), named with its
// range and unit; "" when every value is valid.
template <typename P>
std::string Validate(const P& params, const std::string& path = "") {
  return Validate(Description<P>(), params, path);
}

}  // namespace uavm
