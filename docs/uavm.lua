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

---@class uavm.AprioriWindow
---@field width number    @[m]
---@field height number   @[m]
---@field altitude number @[m] of the window's centre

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
---@field landed boolean         @down at cmd:land's height and not moving vertically
---@field lidar_mode "stability"|"sensitivity"
---@field dark_gaps integer      @facade gaps waiting for a look in the indoor LiDAR mode
---@field apriori uavm.AprioriWindow[] @the a-priori windows the mission knows beforehand
---@field range_down number     @[m] the lower rangefinder, unfiltered (NaN without a reading)
---@field range_up number       @[m] the upper rangefinder as a vertical distance, unfiltered: the ceiling above (NaN without a reading: sky, or beyond its range)
---@field scan uavm.Scan|nil     @the latest scan (UAV frame)
---@field scan_pose uavm.Pose|nil @where it was taken

---@class uavm.Mission
---@field tick fun(ctx: uavm.Context, cmd: uavm.Command) @every 20 ms
---@field init? fun(ctx: uavm.Context, params: table<string, number|boolean|string>) @once, with --param k=v
---@field state? fun(): string            @what it is doing (status(), the report's path colours)
---@field request? fun(what: string, ...: any): any @asked from the REPL: request("cancel"), ...
---@field on_reload? fun(old: uavm.Mission, ctx: uavm.Context) @hot reload: take over the old version's data
---@field params? table<string, any>       @defaults; after init the values in use (lib/params.lua)
---@field test? uavm.TestTable             @makes the file a `uavm test` test

---@class uavm.TestTable
---@field world string         @a world file, relative to the test file (else the installed examples/worlds)
---@field seed? integer
---@field mode? "lidar+apriori"|"realsense+lidar"|"realsense+lidar+apriori"
---@field time_limit? number   @[s] simulated
---@field params? table<string, number|boolean|string> @the mission's init params
---@field config? string       @an engine configuration file, relative to the test file
---@field expect? uavm.TestExpect

---@class uavm.TestExpect
---@field success? boolean
---@field passages? integer|("in"|"out"|"through")[] @a count, or the directions in order
---@field max_position_m? number @largest window position error
---@field max_yaw_rad? number
---@field min_mission_errors? integer
---@field max_mission_errors? integer
---@field max_false_safe_estimates? integer
---@field hover_after_error? boolean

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
---Straight down to 0.35 m above the ground below, heading kept, and hold there.
---@param speed? number [m/s], default 0.3, at most 1
function Command:land(speed) end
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
---No return of the engine's latest scan within half_width of the segment from -> to (xy)?
---@param from uavm.Point
---@param to uavm.Point
---@param half_width number
---@return boolean clear, number along, number lateral
function uavm.corridor_clear(from, to, half_width) end
---Any WallFollowParams key (docs/parameters.md), over the engine configuration's wall_follow.
---@param opts? uavm.WallFollowParams
---@return uavm.WallFollower
function uavm.WallFollower(opts) end

---A goal of the explorer: the first waypoint of its path (docs/lua-api.md, uavm.Explorer).
---@class uavm.ExplorerGoal
---@field x number
---@field y number
---@field z number the pose's altitude
---@field yaw number along the leg
---@field distance number [m] along the whole path
---@field gx number the path's end
---@field gy number
---@field waypoints integer
---@field frontier {x: number, y: number} the frontier cluster aimed at

---@class uavm.Explorer
local Explorer = {}
---@param scan uavm.Scan
---@param pose {x: number, y: number, z: number, yaw?: number, roll?: number, pitch?: number}
---@return boolean? mapped, string? reason
function Explorer:update(scan, pose) end
---@param pose uavm.Point
---@return uavm.ExplorerGoal? goal, string? reason
function Explorer:next_goal(pose) end
---@param pose uavm.Point
---@param target {x: number, y: number}
---@param radius? number
---@return uavm.ExplorerGoal? goal, string? reason
function Explorer:path_to(pose, target, radius) end
---Asks for next_goal(pose), planned off the tick; taken by goal() (on a later tick).
---@param pose uavm.Point
---@return boolean? asked, string? reason
function Explorer:plan(pose) end
---Asks for path_to(pose, target, radius), planned off the tick; taken by goal().
---@param pose uavm.Point
---@param target {x: number, y: number}
---@param radius? number
---@return boolean? asked, string? reason
function Explorer:plan_to(pose, target, radius) end
---The result of the last plan / plan_to (waiting for it if need be), once.
---@return uavm.ExplorerGoal? goal, string? reason
function Explorer:goal() end
---True while a plan asked for has not been taken by goal().
---@return boolean
function Explorer:pending() end
---@param a {x: number, y: number}
---@param b {x: number, y: number}
function Explorer:block(a, b) end
---@param point {x: number, y: number}
function Explorer:give_up(point) end
---@param centre? {x: number, y: number}
function Explorer:reset(centre) end
---@return number
function Explorer:explored_fraction() end
---@return table
function Explorer:stats() end
---@return table
function Explorer:map() end
---Any OccupancyGridParams or FrontierParams key (docs/parameters.md).
---@param opts? table
---@return uavm.Explorer
function uavm.Explorer(opts) end

-- Engine objects -----------------------------------------------------------------------

---@class uavm.Scan
local Scan = {}
---@return integer
function Scan:size() end
---@param i integer 1-based beam
---@return number range [m], math.huge = no return
function Scan:range(i) end
---@param i integer
---@return number bearing [rad] in the UAV frame
function Scan:bearing(i) end
---@return number|nil range, number|nil bearing
function Scan:nearest() end

---@class uavm.LidarDetection
---@field x1 number @edge 1 [m], world frame
---@field y1 number
---@field x2 number @edge 2
---@field y2 number
---@field x number  @centre
---@field y number
---@field z number
---@field yaw number
---@field width number
---@field scan_z number
---@field estimate_id integer @Alg. 3 link, -1 = none
---@field apriori integer     @Alg. 4 a-priori window (1-based), 0 = none

---@class uavm.LidarDetector
local LidarDetector = {}
---@param scan uavm.Scan
---@param pose uavm.Pose
---@param opts? uavm.LidarDetectOptions how the flight ran the detector on this scan
---@return uavm.LidarDetection[]|nil detections, string|nil reason
function LidarDetector:detect(scan, pose, opts) end
---The last scan's dark gaps: pairs Alg. 4 refused only for their missing returns.
---@return uavm.LidarDetection[]
function LidarDetector:dark_gaps() end
---@return integer
function LidarDetector:candidates() end

---How EnginePipeline::OnScan runs the detector (defaults: outside, stability mode).
---@class uavm.LidarDetectOptions
---@field inside? boolean                       @the UAV is inside the building (ctx.inside)
---@field mode? "sensitivity"|"stability"        @the scan's LiDAR mode (ctx.lidar_mode); "sensitivity" sees black
---@field building_direction? number            @[rad, world] towards the building; pairs behind are skipped
---@field verified_open? {x: number, y: number, z: number}[] @dark-gap centres a sensitivity look found open
---@field estimates? uavm.Window[]              @link to these (Alg. 3), e.g. ctx.windows

---@class uavm.DepthDetection
---@field x number
---@field y number
---@field z number
---@field nx number
---@field ny number
---@field nz number
---@field width number
---@field height number
---@field distance number
---@field valid {top: boolean, left: boolean, right: boolean, bottom: boolean}

---@class uavm.DepthDetector
local DepthDetector = {}
---@param image {width: integer, height: integer, depth: number[]}
---@param intrinsics {fx: number, fy: number, cx: number, cy: number}
---@param pose uavm.Pose
---@return uavm.DepthDetection[]|nil detections, string|nil reason
function DepthDetector:detect(image, intrinsics, pose) end

---@class uavm.WindowEstimator
local WindowEstimator = {}
---@param detections (uavm.LidarDetection|uavm.DepthDetection)[]
function WindowEstimator:add(detections) end
---@param uav uavm.Point
---@param t number [s]
function WindowEstimator:step(uav, t) end
---@return uavm.Window[]
function WindowEstimator:estimates() end
---@return uavm.Window|nil
function WindowEstimator:best() end

---@class uavm.AltitudeFilter
local AltitudeFilter = {}
---@param lower number|nil [m]
---@param upper? number|nil [m]
---@param roll? number [rad]
---@param pitch? number [rad]
---@return number|nil altitude
function AltitudeFilter:update(lower, upper, roll, pitch) end
---@param inside boolean
function AltitudeFilter:set_inside(inside) end
---@return number|nil
function AltitudeFilter:output() end

---@param opts {ranges: number[], angle_min: number, angle_increment: number, range_min?: number, range_max?: number}
---@return uavm.Scan
function uavm.Scan(opts) end
---@param opts? uavm.LidarDetectorOptions LidarDetectorParams keys and apriori = {{width =, height =, altitude =}}
---@return uavm.LidarDetector
function uavm.LidarDetector(opts) end
---@param opts? uavm.DepthDetectorParams
---@return uavm.DepthDetector
function uavm.DepthDetector(opts) end
---@param opts? uavm.WindowEstimatorOptions mode, apriori and WindowEstimatorParams keys
---@return uavm.WindowEstimator
function uavm.WindowEstimator(opts) end
---@param opts? uavm.AltitudeFilterParams
---@return uavm.AltitudeFilter
function uavm.AltitudeFilter(opts) end
---@param from uavm.Pose
---@param to uavm.Point
---@param opts? uavm.LineOptions
---@return {dt: number, [integer]: {x: number, y: number, z: number, heading: number}}
function uavm.line(from, to, opts) end

-- uavm.Sim (stock lua5.4 only) ----------------------------------------------------------

-- The JSON summary's fields (docs/summary.md); null ones absent.
---@class uavm.Summary
---@field success boolean
---@field finished boolean
---@field message string
---@field collisions integer
---@field min_clearance_m number
---@field sim_time_s number
---@field wall_time_s number
---@field real_time_factor number
---@field windows_entered integer
---@field mission_errors integer
---@field commands_refused integer
---@field trajectories_cut integer
---@field window_errors {window: string, state: string, estimate_id: integer, position_m: number, yaw_rad: number, width_m: number, height_m: number}[]
---@field mode string
---@field seed integer
---@field world string
---@field mission string
---@field false_safe_estimates integer
---@field passages {window: string, direction: "in"|"out"|"through", t: number}[]
---@field safe_estimates {id: integer, x: number, y: number, z: number, nearest: string, state: string, distance_m: number, false_safe: boolean, t_first_s: number}[]
---@field after_first_error? {t_s: number, ticks: integer, hover_ticks: integer, drift_m: number, max_speed_after_1s_mps: number}

---@class uavm.Sim
local Sim = {}
---@return boolean running
function Sim:tick() end
---@return uavm.Summary
function Sim:run() end
---@return uavm.Summary
function Sim:summary() end
---@return uavm.Pose
function Sim:truth() end
---@return number
function Sim:time() end
---@return boolean
function Sim:done() end
---@return {name: string, state: string, x: number, y: number, z: number, yaw: number, width: number, height: number}[]
function Sim:windows() end
---@return uavm.Window[]
function Sim:estimates() end
---@param sensor "lidar"|"depth"
---@param seconds number
function Sim:sensor_fault(sensor, seconds) end

---@param opts {world: string, mission: string, seed?: integer, mode?: string, time_limit?: number, params?: table, bumper?: boolean}
---@return uavm.Sim
function uavm.Sim(opts) end

-- The simulator's test API (missions flown in the simulator) ----------------------------

---@class uavm.SimTestApi
sim = {}
---@return uavm.Pose
function sim.truth() end
---@return number
function sim.time() end
---@param sensor "lidar"|"depth"
---@param seconds number
function sim.sensor_fault(sensor, seconds) end

-- Option tables and the engine configuration ------------------------------------------
-- Generated from the parameter descriptions (engine/parameters.cc) by
-- tests/engine/params_docs_test.cc (UAVM_UPDATE_DOCS=1 rewrites it): do not edit by hand.
-- A configuration file can start with `---@type uavm.EngineConfig`.

-- BEGIN generated
---@class uavm.LidarDetectorParams
---@field d_thr_sef? number [m] (0, 5], default 0.3. Range jump between neighbouring beams that separates segments. (Alg. 1, eq. 3.3–3.4)
---@field sub_beam_edges? boolean default true. Move a jump edge along its wall half a beam towards the gap, the expected position of the true edge.
---@field d_thr_iepf? number [m] (0, 2], default 0.1. Distance from the chord that splits a segment and makes a corner. (Alg. 2)
---@field d_thr_iepf_per_m? number [m/m] [0, 1], default 0.01. The split threshold is max(`d_thr_iepf`, this × the range). (Alg. 2)
---@field h_tol? number [m] (0, 10], default 0.5. Altitude tolerance for a window to be in the scan plane. (eq. 3.5, 3.12)
---@field alpha? number [0, 10], default 0.5. Weight of the distance-to-centre term against the distance-to-corner term. (eq. 3.6)
---@field d_cor_max? number [m] (0, 10], default 0.6. Largest distance between an estimate's corner and the edge linked to it. (eq. 3.7)
---@field w_w_min? number [m] (0, 20], default 0.6. Narrowest plausible window of a linked pair. (eq. 3.9)
---@field w_w_max? number [m] (0, 50], default 5. Widest plausible window of a linked pair. (eq. 3.9)
---@field f_max? number [0, 1], default 0.2. Largest fraction of beams between the edges that do not go beyond the window. (eq. 3.11)
---@field d_beyond_outside? number [m] [0, 10], default 0.2. A beam counts as through the window when it reaches this far behind the window line. (SPACE_IS_EMPTY)
---@field d_empty? number [m] [0, 20], default 1. Free space required behind a window seen from inside. (eq. 3.14)
---@field max_reveal_depth? number [m] [0, 10], default 0.6. Returns less than this behind the window line, at a jamb (within `reveal_tolerance` plus the edge's beam spacing along the line), are the jamb's reveal and left out of the fraction. (SPACE_IS_EMPTY)
---@field reveal_tolerance? number [m] [0, 1], default 0.05. How far from a jamb along the window line (plus the edge's beam spacing on its wall), and in front of the line, a return still counts as the reveal. (SPACE_IS_EMPTY)
---@field black_range? number [m] (0, 100], default 10. From inside, a pair whose far edge is farther than this, with fewer than `f_min_finite` of its beams returning, is not reported. (Alg. 4)
---@field l_min? integer [beams] [1, 1000], default 8. One edge must end a wall segment at least this long (in measurements, as in the thesis). (Alg. 4 line 5)
---@field l_min_length? number [m] [0, 100], default 0.25. ... or a wall segment at least this long in metres (and of at least 3 beams). (Alg. 4 line 5)
---@field w_tol? number [m] [0, 5], default 0.25. Tolerance between the edge distance and an a-priori width. (eq. 3.13)
---@field fov_min? number [rad] [0, π], default 0.05235987755982988. The window must subtend at least this angle. (eq. 3.15)
---@field f_min_finite? number [0, 1], default 0.3. Least fraction of returns between the edges in a scan of the outdoor (stability) mode. (Alg. 4 line 10)
---@field d_duplicate? number [m] [0, 10], default 0.3. Standalone pairs whose centres are closer than this describe one window; the best-scored pair is kept.
---@field alignment_weight? number [m] [0, 100], default 0.5. Score of a standalone pair = width error + this × sine of the angle between the pair's line and the walls its edges end.
---@field max_misalignment? number [rad] [0, π/2], default 0.5235987755982988. Standalone pairs whose line turns more than this from the wall either edge ends are not a window in that wall.
---@field max_jamb_offset? number [m] [0, 10], default 0.3. Standalone pairs whose edges both end walls running along the pair, the far edge this far off the better placed wall (plus its direction's uncertainty over the pair's width), are not a window in one wall.
---@field perpendicular_jambs? boolean default true. From inside, a jump edge ending a wall at right angles to the pair, the wall in front of the window line, is aligned too.
---@field max_edge_spacing? number [m] (0, 10], default 0.2. Standalone pairs with an edge whose beams fall further apart than this on its wall are not reported.
---@field d_verified? number [m] [0, 10], default 0.5. A dark gap whose centre is this close to one verified open (at the same altitude) is a window.
---@field sun_openings? boolean default true. Outside, in a scan of the indoor (sensitivity) mode, look for openings in the facade lines the outdoor mode saw: a run of returns from behind the line between beams without return.
---@field sun_d_through? number [m] [0, 20], default 0.6. A return this far behind the facade line (perpendicular) comes from the room.
---@field sun_d_front? number [m] [0, 10], default 0.3. A return this far in front of the facade line is something before the wall: the opening's extent is not known there.
---@field sun_min_silent? integer [beams] [1, 1000], default 3. The run of returns must be bounded on each side by this many beams without return (the sunlit wall); fewer within it are dropped beams.
---@field sun_min_wall? number [m] [0, 100], default 0.25. ... spanning at least this along the facade line; shorter stretches without return are dropouts.
---@field sun_f_through? number [0, 1], default 0.5. Least fraction of the run's returns that come from the room (the others: its reveals).
---@field sun_reach? number [m] [0, 100], default 6. An opening may lie this far along a facade line beyond the wall the outdoor mode saw.
---@field sun_corner_margin? number [m] [0, 100], default 1. ... but not past a corner: another facade line (turned more than `max_misalignment`) crossing the line within this of both lines' seen extents.
---@field sun_max_incidence? number [rad] [0, π/2], default 1.2217304763960306. Beams meeting the facade line at a larger incidence are not used.
---@field sun_min_distance? number [m] [0, 100], default 0.5. The UAV must be at least this far in front of a facade line to use it.
---@field sun_min_blind_beams? integer [beams] [1, 100000], default 10. The scan must be blind to the facade line: at least this many of its beams meeting the line where the outdoor mode saw the wall return nothing ...
---@field sun_max_face_fraction? number [0, 1], default 0.25. ... and at most this fraction of those without return or returning from the wall's face return from the face.
---@field sun_blind_range? number [m] (0, 100], default 20. Beams meeting the facade line farther than this are not counted for `sun_min_blind_beams`.
---@field sun_blind_incidence? number [rad] [0, π/2], default 1.3962634015954636. ... nor those meeting it at a larger incidence.
---@field sun_face_tolerance? number [m/m] [0, 10], default 0.01. A return within this × (1 m + its range to the line) of the facade line is from the wall's face.
---@field min_length? number [m] [0, 100], default 1. A wall segment of the outdoor mode's scans outside this long is a facade line.
---@field min_beams? integer [beams] [2, 100000], default 8. ... and has at least this many returns.
---@field memory_scans? integer [scans] [1, 100000], default 130. A facade line not seen again for this many scans of the outdoor mode outside is forgotten (the indoor mode's scans do not count: nothing refreshes the lines while it looks).
---@field merge_angle? number [rad] [0, π/2], default 0.05. Wall segments this parallel to a facade line ...
---@field merge_offset? number [m] [0, 10], default 0.15. ... with both ends this close to the line are that wall (the line is extended over both).
---@field merge_dz? number [m] [0, 10], default 0.3. ... when seen from altitudes this close.
---@field max_lines? integer [1, 1024], default 32. Facade lines remembered (fixed storage; the oldest makes room).
---@field confirm_travel? number [m] [0, 100], default 1. A line is a facade's only once seen from UAV positions this far apart along it or in distance from it.
---@field max_gap? number [m] (0, 100], default 0.5. A wall's returns are no farther apart than this; a segment is cut into walls there.
---@field ground_margin? number [m/m] [0, 10], default 0.15. Returns within this fraction of the range where the scan plane, tilted by roll and pitch, meets the ground (at the UAV's altitude) are not a wall's.
---@field max_rms? number [m] (0, 10], default 0.02. A wall's returns lie this close to their fitted line (RMS).
---@field through_beams? integer [beams] [1, 10000], default 3. A facade line does not run on past the place where this many beams of one outdoor scan return from `through_depth` behind its extension ...
---@field through_depth? number [m] [0, 100], default 0.6. ... this far behind it, perpendicular ...
---@field reach? number [m] [0, 100], default 6. ... within this past an end of the wall seen.
---@field open_width? number [m] (0, 100], default 3. A stretch of a line's seen extent this wide that one outdoor scan saw through (consecutive beams all returning from `through_depth` behind it) is no wall: no window is put there.
---@field max_beams? integer [beams] [16, 1048576], default 16384. A scan with more beams is a corrupt message and is refused.

---@class uavm.DepthDetectorParams
---@field working_width? integer [px] [8, 4096], default 160. Images are block-downsampled by `width / working_width`.
---@field min_depth? number [m] [0, 100], default 0.105. Nearest valid reading; nearer ones are "no data".
---@field max_depth? number [m] (0, 100], default 10. Farthest valid reading; farther ones are "no data".
---@field continuity_abs? number [m] [0, 5], default 0.15. Neighbouring pixels closer than `continuity_abs + continuity_rel·depth` belong to one surface.
---@field continuity_rel? number [0, 1], default 0.04. The relative part of the continuity threshold.
---@field min_surface_pixels? integer [px] [1, 1000000], default 40. Surfaces smaller than this cannot frame a window.
---@field coplanar_tol? number [m] [0, 5], default 0.1. Planar surface pieces whose planes agree within this (and 0.1 rad) are one wall.
---@field min_hole_pixels? integer [px] [1, 1000000], default 12. Smallest enclosed region examined (working resolution).
---@field frame_ring? integer [px] [1, 100], default 2. Width of the band of wall around a hole fitted by the wall plane.
---@field max_plane_rms? number [m] (0, 5], default 0.04. The frame must be planar to `max_plane_rms + max_plane_rms_quadratic·z²` RMS at depth z (after one outlier rejection).
---@field max_plane_rms_quadratic? number [1/m] [0, 1], default 0.003. The quadratic part of the planarity threshold.
---@field behind_margin? number [m] [0, 10], default 0.25. Hole pixels must lie at least this far behind the wall plane (no data counts as behind).
---@field min_behind_fraction? number [0, 1], default 0.85. Fraction of hole pixels that must be behind.
---@field min_fill? number [0, 1], default 0.8. Fraction of the rectangle fitted in the wall plane that the hole must cover.
---@field min_size? number [m] [0, 20], default 0.3. Smallest seen width and height.
---@field max_invalid_edges? integer [0, 4], default 2. Largest number of the four edges that may be cut by the image border.
---@field apriori_sizes? {width: number, height: number}[] [m] (0, 50], default {}. Optional a-priori (width, height) filter: detections must fit one of them; empty = none. (thesis 3.1)
---@field apriori_tol? number [m] [0, 10], default 0.3. Tolerance of the a-priori size filter.
---@field max_detections? integer [1, 1024], default 16. Detections per frame.

---@class uavm.WindowEstimatorParams
---@field rate_hz? number [Hz] [1, 1000], default 20. How often the estimator steps; `q` and the step counts are per step.
---@field q? number[] [m², rad²] (0, 100], default {1e-05, 1e-05, 1e-05, 1e-05, 1e-05, 1e-05}. Process noise per step of [cx, cy, cz, φ, w, h] (m², rad² for φ). (eq. 3.27)
---@field r_depth? number[] [m², rad²] (0, 100], default {0.05, 0.05, 0.05, 0.05, 0.05, 0.05}. Measurement noise of depth detections of [cx, cy, cz, φ, w, h] (m², rad² for φ). (eq. 3.35)
---@field r_lidar? number[] [m², rad²] (0, 100], default {0.0025, 0.0025, 0.0025, 0.0025}. Measurement noise of LiDAR detections of [cx, cy, φ, w] (m², rad² for φ). (eq. 3.42)
---@field lidar_quantisation? boolean default true. Add each LiDAR detection's edge quantisation variance to `r_lidar`.
---@field p0? number[] [m², rad²] (0, 1000000], default {1, 1, 1, 1, 1, 1}. Initial covariance of [cx, cy, cz, φ, w, h] (m², rad² for φ).
---@field w_min? number [m] [0, 20], default 0.5. Narrowest plausible depth detection, when both vertical edges are seen. (eq. 3.28)
---@field w_max? number [m] (0, 50], default 5. Widest plausible depth detection. (eq. 3.28)
---@field h_min? number [m] [0, 20], default 0.3. Lowest plausible depth detection, when both horizontal edges are seen. (eq. 3.29)
---@field h_max? number [m] (0, 50], default 5. Highest plausible depth detection. (eq. 3.29)
---@field v_max? number [0, 1], default 0.3. Largest `|v_z|` of a detection's unit normal. (eq. 3.30)
---@field d_depth_thr? number [m] (0, 20], default 1. A depth detection is linked to the estimate whose centre is nearer than this (3D). (3.3.2)
---@field d_lidar_thr? number [m] (0, 20], default 0.8. A LiDAR detection is linked by 2D centre distance below this (a-priori modes). (3.3.2)
---@field z_lidar_thr? number [m] (0, 20], default 1. … and by an altitude difference between estimate and detection below this. (3.3.2)
---@field apriori_size_tol? number [m] [0, 10], default 0.3. A partial depth detection matches an a-priori window when its seen sizes fit within this.
---@field apriori_altitude_tol? number [m] [0, 10], default 0.5. … and its seen edges lie at the a-priori window's edges within this.
---@field k_safe? integer [steps] [1, 100000], default 20. After this many filter steps an estimate is judged: safe or discarded. (3.3.2)
---@field sigma2_max_safe? number [m²] (0, 100], default 0.005. Largest var(cx), var(cy) to be marked safe. (3.3.2)
---@field n_lost_max? integer [steps] [1, 1000000], default 200. Discard an estimate after this many steps without a detection. (3.3.2)
---@field sigma2_max_best? number [m²] (0, 100], default 0.002. Largest var(cx), var(cy) for the best estimate. (3.3.2)
---@field n_min? integer [0, 100000], default 10. Detections an estimate needs to be the best. (3.3.2)
---@field min_safe_width? number [m] [0, 50], default 1.3. Narrower estimates are never marked safe, nor chosen as the best.
---@field min_safe_height? number [m] [0, 50], default 0.75. Lower estimates are never marked safe, nor chosen as the best.
---@field apriori_width_tol? number [m] [0, 5], default 0.1. An estimate from LiDAR pairs may be each a-priori window whose width is within this, plus twice the filtered width's standard deviation, of its filtered width (and whose opening one of its scan planes crossed).
---@field narrowed_margin? number [m] [0, 5], default 0.1. A safe estimate that narrows more than this below `min_safe_width` or `min_safe_height` is no longer safe (kept, and safe again once passable).
---@field probe_altitude_tol? number [m] [0, 5], default 0.2. Three pairs whose tilted scan plane lay, at the window, further than this outside an a-priori window's opening rule that window out of an estimate's candidates.
---@field min_lidar_detections? integer [1, 100000], default 5. In realsense+lidar, LiDAR detections (Alg. 3) an estimate needs by `k_safe` to be marked safe. (3.3.2)
---@field max_estimates? integer [1, 1024], default 32. Live estimates; further ones are refused and counted.
---@field max_queued? integer [1, 4096], default 64. Detections of each kind queued between steps; more are dropped and counted.

---@class uavm.DarkGapParams
---@field max_age_scans? integer [scans] [1, 10000], default 40. A dark gap waits this long for a look in the sensitivity mode.
---@field d_same? number [m] [0, 10], default 0.5. Dark gaps with closer centres (at one altitude) are one gap.
---@field plane_tol? number [m] [0, 10], default 0.3. Only a scan within this of the plane the gap was seen in looks at it.
---@field edge_margin? number [m] [0, 5], default 0.15. Beams this close to an edge are not counted.
---@field d_behind? number [m] [0, 20], default 1. A return this far behind the gap's line comes from the room.
---@field min_beams? integer [beams] [1, 1000], default 4. Fewer crossing beams give no verdict.
---@field min_open_fraction? number [0, 1], default 0.3. Of the crossing beams, this many must return from behind.
---@field max_pending? integer [1, 1024], default 16. Dark gaps waiting for a look (fixed storage).
---@field max_verified? integer [1, 1024], default 16. Gaps verified open that are remembered (fixed storage).
---@field d_at_line? number [m] [0, 5], default 0.5. A return this close to an opening's line (either side) is a surface in the opening.
---@field min_closed_fraction? number [0, 1], default 0.8. Of the beams crossing an opening, this many must return at its line to close it.
---@field closed_plane_margin? number [m] [0, 5], default 0.3. A return at an opening's line counts as a surface only where the tilted scan plane crosses it this far from the sill and the lintel (the tilt taken either way).
---@field max_closed? integer [1, 1024], default 16. Openings found closed that are remembered (fixed storage; the oldest goes first).

---@class uavm.AltitudeFilterParams
---@field k_edge? integer [samples] [1, 101], default 5. Edge median filter window. (eq. 4.29)
---@field delta_edge? number [m] (0, 10], default 0.25. A reading further than this from the edge median is an edge. (eq. 4.29)
---@field delta_step? number [m] (0, 10], default 0.1. A change from the previous reading larger than this is an edge too, whatever the edge median says. (Alg. 5 line 2 (ours))
---@field k_stable? integer [samples] [1, 101], default 15. Stable median filter window. (eq. 4.29)
---@field delta_stable? number [m] (0, 10], default 0.04. Readings this close to the stable median are stable. (eq. 4.29)
---@field d_off_max? number [m] (0, 10], default 0.15. Disagreement between the stable and edge offsets that re-anchors the offset. (Alg. 5 line 6)
---@field k_upper? integer [samples] [1, 101], default 7. Upper rangefinder median window.
---@field delta_upper? number [m] (0, 10], default 0.08. Upper readings this close to their median are stable.
---@field room_height? number [m] [0, 100], default 0. Expected floor-to-ceiling height; when > 0 the outside→inside switch also needs `lower + upper ≈ room_height`.
---@field room_height_tol? number [m] [0, 10], default 0.4. … within this.
---@field range_min? number [m] [0, 100], default 0.05. Shortest valid rangefinder reading; others are no reading.
---@field range_max? number [m] (0, 1000], default 40. Longest valid rangefinder reading; others are no reading.
---@field max_tilt? number [rad] (0, π/2], default 0.6. Readings at larger roll or pitch are not used.
---@field exit_offset_decay? number [m/reading] [0, 1], default 0.002. After flying out, the offset carried over from inside goes back to zero this fast while the lower readings are stable; an edge (an obstacle below) ends it. 0 keeps the offset. (4.3.3, 5.3)

---@class uavm.OpeningCheckParams
---@field min_width? number [m] [0, 50], default 1.2. Free parts of an opening narrower than this are not reported as windows.
---@field depth_front? number [m] [0, 10], default 0.3. Returns between the jambs up to this far in front of the window line block the opening.
---@field depth_behind? number [m] [0, 20], default 1. … and up to this far behind it.
---@field black_margin? number [m] [0, 10], default 0.5. A beam without a return that meets the window line farther than `black_range` minus this is no look at empty space to a scan that sees black only to `black_range`; each part of an opening needs `f_min_finite` of its beams seen open.
---@field threshold_zone? number [m] [0, 10], default 1. Outside, a scan taken this close to a window's line (a detection's, or an estimate's between its edges) is taken in that window's threshold: its detections of that window do not count as seen from outside, what it sees off that window's line is dropped, and a pair there only corrects an estimate of its width (within twice `w_tol`) — it starts none.

---@class uavm.BumperParams
---@field enabled? boolean default true. Cut trajectories short before LiDAR returns (uavm sim --no-bumper turns it off).
---@field radius? number [m] [0, 10], default 0.6. From the UAV's centre to a return.
---@field vertical_band? number [m] [0, 100], default 0.5. Only points within this of the scan's height are checked.
---@field scans_kept? integer [scans] [1, 100], default 3. The returns of this many latest scans are checked.
---@field max_age_scans? integer [scans] [1, 10000], default 40. A scan's returns are checked until this many scans (of either LiDAR mode) came after it.

---@class uavm.CommandLimits
---@field v_max? number [m/s] (0, 50], default 2. Largest speed between consecutive points of a trajectory, and from the UAV to the first.
---@field max_first_jump? number [m] (0, 100], default 1. Largest distance of a trajectory's first point from the UAV.
---@field fence_min? number[] [m] default {-10000, -10000, -10000}. Geofence: every point must be at or above these {x, y, z}.
---@field fence_max? number[] [m] default {10000, 10000, 10000}. Geofence: every point must be at or below these {x, y, z}.
---@field dt_min? number [s] [0.001, 10], default 0.01. Smallest sampling step of a trajectory: a smaller dt is refused (the tracker divides by it).
---@field dt_max? number [s] [0.001, 60], default 10. Largest sampling step of a trajectory.
---@field ground_clearance? number [m] [0, 10], default 0.2. Every point at least this far above the ground the altitude filter and the lower rangefinder know.
---@field ceiling_clearance? number [m] [0, 10], default 0.2. Inside, every point at least this far below the ceiling the upper rangefinder sees.

---@class uavm.WallFollowParams
---@field counter_clockwise? boolean default true. Counter-clockwise keeps the wall on the UAV's right; clockwise on its left. (5.2)
---@field d_des? number [m] (0, 20], default 1.5. Desired wall distance. (4.2)
---@field phi_des? number [rad] [-π, π], default 1.5707963267948966. Yaw relative to the motion. (4.2)
---@field d_off? number [m] [0, 20], default 0.5. Oncoming-wall offset. (eq. 4.28)
---@field v_des? number [m/s] (0, 20], default 0.5. Following speed. (5.2)
---@field dt? number [s] [0.01, 10], default 0.2. Trajectory sampling.
---@field alpha_1_back? number [rad] [0, π], default 0.3490658503988659. The P1 sector starts this far behind the wall-side perpendicular … (Fig. 4.2a)
---@field alpha_1? number [rad] (0, 2π], default 1.9198621771937625. … and spans this far towards the motion. (Fig. 4.2a)
---@field alpha_off? number [rad] [0, π], default 0.17453292519943295. Offset of the P2 sector from P1. (eq. 4.21)
---@field alpha_2? number [rad] (0, 2π], default 1.0471975511965976. Size of the P2 sector. (eq. 4.22)
---@field alpha_2_max? number [rad] (0, 2π], default 2.6179938779914944. The P2 search goes on up to this far when nothing nearer than `d_p2_max` is in the first `alpha_2`.
---@field d_p2_max? number [m] (0, 100], default 6. P2 is the first return nearer than this; farther returns are holes (windows, doors), stepped over.
---@field lookahead? number [m] (0, 20], default 1. Length of the wall vector. (eq. 4.25)
---@field w_seg? number [m] (0, 20], default 1. Half-length of the wall segment inspected ahead. (eq. 4.27)
---@field beta_default? number [rad] [0, π], default 0.5235987755982988. The angle without a previous `d_min`. (eq. 4.27)
---@field goal_jump_max? number [m] [0, 100], default 1. Wall approach hysteresis: a new goal farther than this from the last …
---@field goal_yaw_jump_max? number [rad] [0, π], default 0.7853981633974483. … or turned more than this is ignored …
---@field goal_hold_max? integer [updates] [0, 100000], default 25. … but only this many times in a row (then the wall really changed).
---@field reach_distance? number [m] (0, 20], default 0.25. Wall approach done within this (2D) …
---@field reach_yaw? number [rad] (0, π], default 0.17453292519943295. … and this yaw error.
---@field done_radius? number [m] (0, 100], default 1. Wall following is done back within this of the start after a full turn. (4.2.2)
---@field round_tolerance? number [rad] [0, π], default 0.7853981633974483. The full turn of the round-completion check may fall short of 2π by this much. (4.2.2)
---@field round_corners? boolean default false. Where the wall ends (no P2 beyond P1: an outer corner, a pillar), round P1 at `d_des` (eq. 4.24–4.26 with the tangent of the circle round P1) instead of stopping. (ours)

---@class uavm.InputCheckParams
---@field stale_odometry_s? number [s] (0, 60], default 0.2. Odometry older than this (or no input at all for this long): failsafe hover, the mission is not asked.
---@field silent_sensor_s? number [s] (0, 600], default 1. A LiDAR or depth stream silent this long while others talk: a warning and a counted fault.

---@class uavm.AprioriWindow
---@field width number [m] (0, 50], Window width w_w. (eq. 3.13)
---@field height number [m] (0, 50], Window height w_h.
---@field altitude number [m] [-1000, 10000], Altitude c_z of the window centre. (eq. 3.12)

---@class uavm.LidarDetectorOptions: uavm.LidarDetectorParams
---@field apriori? uavm.AprioriWindow[] a-priori windows for standalone detection (Alg. 4)

---@class uavm.WindowEstimatorOptions: uavm.WindowEstimatorParams
---@field mode? "realsense+lidar"|"realsense+lidar+apriori"|"lidar+apriori" default "lidar+apriori" (thesis 3.3)
---@field apriori? uavm.AprioriWindow[] a-priori windows (a-priori modes)

---@class uavm.PipelineConfig
---@field lidar? uavm.LidarDetectorParams
---@field depth? uavm.DepthDetectorParams
---@field estimator? uavm.WindowEstimatorParams
---@field dark_gaps? uavm.DarkGapParams
---@field altitude? uavm.AltitudeFilterParams
---@field opening? uavm.OpeningCheckParams

---The engine configuration file (--config FILE; docs/configuration.md).
---@class uavm.EngineConfig
---@field mode? "realsense+lidar"|"realsense+lidar+apriori"|"lidar+apriori" default "lidar+apriori" (thesis 3.3)
---@field apriori? uavm.AprioriWindow[] a-priori windows (a world file's, in the simulator, when this has none)
---@field pipeline? uavm.PipelineConfig
---@field bumper? uavm.BumperParams
---@field limits? uavm.CommandLimits
---@field wall_follow? uavm.WallFollowParams
---@field runner? uavm.InputCheckParams
-- END generated
