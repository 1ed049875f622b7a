// lua_engine_objects.h — The engine's objects as Lua userdata (part of the `uavm` library).
//
//   uavm.Scan{ranges = {...}, angle_min = a, angle_increment = d [, range_min, range_max]}
//   uavm.LidarDetector{apriori = {{width, height, altitude}, ...}, <LidarDetectorParams>}
//     :detect(scan, pose [, {inside = false, mode = "stability", building_direction,
//                            verified_open = {{x, y, z}...}, estimates = ctx.windows}]) -> detections
//     (as EnginePipeline::OnScan runs it), :dark_gaps(), :candidates()
//   uavm.DepthDetector{<DepthDetectorParams>}
//     :detect({width, height, depth = {...}}, {fx, fy, cx, cy}, pose) -> detections
//   uavm.WindowEstimator{mode = "lidar+apriori", apriori = {...}, <WindowEstimatorParams>}
//     :add(detections), :step(uav_point, t), :estimates(), :best()
//   uavm.AltitudeFilter{<AltitudeFilterParams>}
//     :update(lower, upper [, roll, pitch]) -> altitude, :set_inside(b), :output()
//   uavm.line(from, to [, {speed, dt, heading, face, altitude}]) -> {dt =, {x, y, z, heading}...}
//
// Vectors and poses are plain tables ({x, y, z [, yaw]}), as in ctx, so that they mix with
// ctx values and cost nothing to make. Options tables refuse unknown keys. Each object has
// __tostring and __gc. Docs with examples: docs/lua-api.md.
#pragma once

struct lua_State;
struct luaL_Reg;
typedef int (*lua_CFunction)(lua_State* L);

namespace uavm {
struct WindowEstimate;
struct LaserScan;
struct Pose;
}

namespace uavm::lua {

// Adds the constructors and functions above to the table on top of the stack.
void RegisterEngineObjects(lua_State* L);

// Sets the fields of a window estimate (id, x, y, z, yaw, width, height, var_x, var_y,
// updated, detections, safe) in the table at `index`: ctx.windows entries and
// WindowEstimator:estimates() entries are the same shape.
void SetEstimateFields(lua_State* L, int index, const WindowEstimate& e);

// Pushes a new, empty uavm.Scan and returns it (the host fills ctx.scan through it).
LaserScan* PushNewScan(lua_State* L);

// Defines the metatable `meta` (once): methods as __index, __gc, __tostring and an
// optional __len. Leaves the stack as it was.
void DefineClass(lua_State* L, const char* meta, const luaL_Reg* methods, lua_CFunction gc, lua_CFunction tostring,
                 lua_CFunction len = nullptr);

// Pushes {x, y, z, yaw} of a pose.
void PushPose(lua_State* L, const Pose& pose);

}  // namespace uavm::lua
