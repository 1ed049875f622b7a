-- explore.lua — Explore the inside of a building by its frontiers (ours; thesis 7.1).
--
-- map:     every new scan into an occupancy grid (uavm.Explorer), centred where the
--          exploration starts; the window the UAV came in by is a wall in it (`block`).
-- go:      to the nearest reachable frontier (free cells next to unknown ones), along a
--          path that keeps `clearance` from the walls (and the middle of doorways),
--          replanned every `replan_period` seconds as the map grows, a line at a time.
--          Mapping and plans run off the tick (the explorer's worker): a plan asked for
--          in one tick (explorer:plan) is taken and flown in the next (explorer:goal).
--          A frontier the UAV cannot get nearer to in `stuck_time` (the bumper holds it)
--          is given up.
-- done:    no reachable frontier left ("explored"), or the budget spent (flight distance
--          `budget_m` or `max_time` seconds): said which in M.result().why. The map is
--          written into the mission log at the end (`log_map`).
--
-- Standalone it finishes then; as a library (enter_explore_exit) a parent calls M.tick
-- until M.done(), and may ask for the way back: M.request_way(ctx, target) in one tick,
-- M.way() -> goal or nil, why in a later one (M.way_to(ctx, target): the same at once).
local fsm = require "lib.fsm"
local params = require "lib.params"

local M = {}

M.params = {
  v_des = 0.6,             -- [m/s]
  clearance = 0.75,        -- [m] from the walls along a path (bumper radius 0.6 m + margin)
  budget_m = 400.0,        -- [m] of flight
  max_time = 360.0,        -- [s] of exploration
  replan_period = 1.0,     -- [s]
  reach = 0.3,             -- [m] a waypoint is reached this near
  stuck_time = 8.0,        -- [s] without getting 0.3 m nearer the goal: give it up
  z = false,               -- [m] altitude to explore at (default: the altitude at the start)
  log_map = true,          -- the map (0.2 m a character) into the mission log at the end
  finish = true,           -- finish the mission when done (standalone use)
  min_fraction = 0.0,      -- standalone: fail below this explored fraction
  verbose = false,         -- every plan into the mission log
}

local P = {}
local machine, explorer
local result

local states = {}

local function altitude(ctx) return P.z or machine.data.z or ctx.pose.z end

local cmd_log = function() end

-- The scan into the map, at the pose it was taken at with the UAV's tilt now (the scan
-- plane tilts with it; ctx.scan_pose has no roll and pitch).
local scan_pose = {}
local function map_scan(ctx)
  if not ctx.scan then return false end
  local s = ctx.scan_pose
  scan_pose.x, scan_pose.y, scan_pose.z, scan_pose.yaw = s.x, s.y, s.z, s.yaw
  scan_pose.roll, scan_pose.pitch = ctx.pose.roll, ctx.pose.pitch
  return explorer:update(ctx.scan, scan_pose)
end

-- The plan asked for on the previous tick (explorer:plan, made off the tick meanwhile).
local function take_plan(m, ctx)
  local goal, why = explorer:goal()
  m.data.goal, m.data.why = goal, why
  if P.verbose then
    local st = explorer:stats()
    cmd_log(string.format("plan from (%.2f, %.2f): %s; free %.1f m2, occupied %.1f m2, %d clusters", ctx.pose.x,
                          ctx.pose.y, goal and string.format("to (%.2f, %.2f), end (%.2f, %.2f), frontier (%.1f, %.1f)",
                          goal.x, goal.y, goal.gx, goal.gy, goal.frontier.x, goal.frontier.y) or why,
                          st.free_m2, st.occupied_m2, st.clusters))
  end
  if goal then
    -- Progress towards the end of the path; a new end (another frontier) starts afresh.
    local g = { x = goal.gx, y = goal.gy, z = 0 }
    if not m.data.target or uavm.distance(g, m.data.target, "xy") > 1.0 then
      m.data.target, m.data.best, m.data.since = g, nil, ctx.t
    end
    local d = uavm.distance(ctx.pose, g, "xy")
    if not m.data.best or d < m.data.best - 0.3 then m.data.best, m.data.since = d, ctx.t end
  end
  return goal, why
end

states.explore = {
  enter = function(m, ctx, cmd)
    m.data.z = ctx.pose.z
    m.data.best, m.data.since, m.data.target = nil, ctx.t, nil
  end,
  tick = function(m, ctx, cmd)
    cmd_log = function(text) cmd:log(text) end
    if m:age(ctx) > P.max_time then
      m.data.end_why = string.format("exploration time budget spent (%.0f s)", P.max_time)
      return "done"
    end
    local goal = m.data.goal
    if m.data.requested then
      -- The plan asked for on the previous tick: take it (the map as of the request).
      m.data.requested = false
      local why
      goal, why = take_plan(m, ctx)
      if not goal then
        if why == "no scan mapped yet" then cmd:hover(); return end
        m.data.end_why = why
        return "done"
      end
      m.data.mapped = map_scan(ctx) or m.data.mapped
    else
      local due = not m.data.planned or ctx.t - m.data.planned >= P.replan_period
      if goal and uavm.distance(ctx.pose, goal, "xy") < P.reach then due = true end
      if not m.data.mapped then due = false end  -- the first scan before the first plan
      if due then
        -- Asked now, made off the tick, flown from the next tick on; this tick's scan is
        -- mapped on the next (the plan sees the map as of now).
        explorer:plan(ctx.pose)
        m.data.requested, m.data.planned = true, ctx.t
      else
        m.data.mapped = map_scan(ctx) or m.data.mapped
      end
    end
    if not goal then cmd:hover(); return end
    if ctx.t - m.data.since > P.stuck_time then
      cmd:log(string.format("frontier at (%.1f, %.1f) not reached in %.0f s: given up", goal.frontier.x,
                            goal.frontier.y, P.stuck_time))
      explorer:give_up(goal.frontier)
      explorer:give_up(goal)
      m.data.goal, m.data.planned, m.data.target = nil, nil, nil
      if m.data.requested then explorer:goal(); m.data.requested = false end  -- made before the give-up
      cmd:hover()
      return
    end
    cmd:line({ x = goal.x, y = goal.y, z = altitude(ctx) }, { speed = P.v_des, heading = goal.yaw })
  end,
}

-- The map as text, 0.2 m a character ('#' occupied, '.' free, ' ' unknown), north up.
local function log_map(cmd)
  local map = explorer:map()
  if (map.width or 0) == 0 then return end
  cmd:log(string.format("map: %d x %d cells of %.2f m from (%.2f, %.2f), 2 cells a character, north up",
                        map.width, map.height, map.resolution, map.x0, map.y0))
  -- Bytes, not substrings and patterns: a 190 x 190 map took more than the tick's 5 ms
  -- CPU budget that way (the enter raised and ran again).
  local occupied, free = ("#"):byte(), ("."):byte()
  for r = map.height - 1, 1, -2 do
    local row, below = map.rows[r + 1], map.rows[r]
    local out = {}
    for c = 1, map.width - 1, 2 do
      local a1, a2 = row:byte(c, c + 1)
      local b1, b2 = below:byte(c, c + 1)
      if a1 == occupied or a2 == occupied or b1 == occupied or b2 == occupied then
        out[#out + 1] = "#"
      elseif a1 == free or a2 == free or b1 == free or b2 == free then
        out[#out + 1] = "."
      else
        out[#out + 1] = " "
      end
    end
    cmd:log("map| " .. table.concat(out))
  end
end

states.done = {
  enter = function(m, ctx, cmd)
    cmd:hover()
    local s = explorer:stats()
    result = { explored = m.data.end_why:find("^explored") ~= nil, why = m.data.end_why,
               fraction = explorer:explored_fraction(), stats = s }
    cmd:log(string.format("exploration ended: %s; %.1f m2 free mapped, %.1f m flown, %d frontier(s) given up, "
                          .. "explored fraction %.2f", m.data.end_why, s.free_m2, s.flown, s.given_up, result.fraction))
    if P.log_map then log_map(cmd) end
  end,
  tick = function(m, ctx, cmd)
    cmd:hover()
    if P.finish then
      local ok = result.explored and result.fraction >= P.min_fraction
      cmd:finish(ok, string.format("%s (%.1f m2 mapped free, fraction %.2f)", result.why, result.stats.free_m2,
                                   result.fraction))
    end
  end,
}

-- given: M.params keys; opts (from a parent): { block = { {a, b}, ... } } virtual walls.
function M.init(ctx, given, opts)
  P = params.merge(M.params, given, "explore")
  explorer = uavm.Explorer({ clearance = P.clearance, budget_m = P.budget_m })
  explorer:reset({ x = ctx.pose.x, y = ctx.pose.y })
  for _, seg in ipairs((opts or {}).block or {}) do explorer:block(seg[1], seg[2]) end
  machine = fsm.new(states, "explore")
  result = nil
end

function M.done() return machine.state == "done" end
function M.state() return machine.state end
-- { explored = bool, why = "...", fraction = 0..1, stats = explorer:stats() } once done.
function M.result() return result end
function M.explorer() return explorer end

-- The next waypoint back to `target` ({x, y}) through the mapped free space, or nil, why
-- (at once, on the tick).
function M.way_to(ctx, target, radius)
  map_scan(ctx)
  return explorer:path_to(ctx.pose, target, radius)
end

-- The same off the tick: M.request_way(ctx, target, radius) maps this tick's scan and asks
-- for the path; M.way() on a later tick takes it -> goal or nil, why.
function M.request_way(ctx, target, radius)
  map_scan(ctx)
  return explorer:plan_to(ctx.pose, target, radius)
end
function M.way() return explorer:goal() end

function M.request(what)
  if what == "cancel" then
    machine.data.end_why = "cancelled"
    machine:go_next("done")
  else
    error("explore.request: unknown request '" .. tostring(what) .. "' (cancel)", 2)
  end
end

function M.tick(ctx, cmd)
  machine:tick(ctx, cmd)
end

return M
