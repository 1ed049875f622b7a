---@meta
-- uavm.lua — LuaLS annotations for mission code (editor completion and type checks).
-- Point the Lua language server at it: in .luarc.json, "workspace.library": ["docs"].
-- Kept in step with the bindings by tests/engine/lua_api_docs_test.cc.

---@class uavm.Pose
---@field x number   @[m]
---@field y number   @[m]
---@field z number   @[m]
---@field yaw number @[rad]
---@field roll number @[rad]
---@field pitch number @[rad]

---@class uavm.Point
---@field x number
---@field y number
---@field z number

---@class uavm.Window
---@field id integer
---@field x number      @centre [m]
---@field y number
---@field z number
---@field yaw number    @normal [rad]
---@field width number  @[m]
---@field height number @[m]
---@field var_x number  @[m^2]
---@field var_y number  @[m^2]
---@field detections integer
---@field safe boolean
---@field updated number @time of the last correcting detection [s]

---@class uavm.Context
---@field t number
---@field pose uavm.Pose
---@field velocity uavm.Point
---@field windows uavm.Window[]
---@field best uavm.Window|nil
---@field altitude number
---@field inside boolean
---@field lidar_mode "stability"|"sensitivity"

---@class uavm.LineOptions
---@field speed? number    @[m/s], default 0.5
---@field heading? number  @[rad]
---@field face? uavm.Point @face this point at every sample
---@field altitude? number @hold this altitude
---@field dt? number       @[s], default 0.2

---@class uavm.Command
local Command = {}
---@param goal uavm.Point
---@param opts? uavm.LineOptions
function Command:line(goal, opts) end
function Command:hover() end
---@param mode "sensitivity"|"stability"
function Command:lidar_mode(mode) end
---@param inside boolean
function Command:set_inside(inside) end
---@param id integer
function Command:use_window(id) end
---@param success boolean
---@param message? string
function Command:finish(success, message) end
---@param message string
function Command:log(message) end

---@class uavm.WallFollower
local WallFollower = {}
---@param ctx uavm.Context
---@return number? x, number? y, number? z, number? heading, boolean? reached
function WallFollower:approach(ctx) end
---@param ctx uavm.Context
---@return number? x, number? y, number? z, number? heading, number? d_wall, boolean? oncoming
function WallFollower:follow(ctx) end
---@param ctx uavm.Context
function WallFollower:start_round(ctx) end
---@param ctx uavm.Context
---@return boolean done, number turned
function WallFollower:round_done(ctx) end

---@class uavm
uavm = {}
---@type string
uavm.version = "0.1"
---@param window uavm.Window
---@param point uavm.Point
---@return integer side
function uavm.window_side(window, point) end
---@param window uavm.Window
---@param point uavm.Point
---@param d_front number
---@return number x, number y, number z, number heading
function uavm.approach_goal(window, point, d_front) end
---@param window uavm.Window
---@param side integer
---@param d_beh number
---@param z number
---@return number x, number y, number z, number heading
function uavm.through_goal(window, side, d_beh, z) end
---@param a uavm.Point
---@param b uavm.Point
---@param plane? "xy"
---@return number
function uavm.distance(a, b, plane) end
---@param a number
---@return number
function uavm.wrap_angle(a) end
---@param to number
---@param from number
---@return number
function uavm.angle_diff(to, from) end
---@param opts? table
---@return uavm.WallFollower
function uavm.WallFollower(opts) end
