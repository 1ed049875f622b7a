-- flythrough.lua — Fly through a window: the state machine of thesis 4.1.1.
--
-- idle -> approaching window -> hover in front -> fly through -> flythrough in progress
-- -> idle, with escaping back to the hover point when a flythrough cannot be finished.
-- The window estimate lost in approaching / hover / fly through -> idle. Used on its own
-- (`uavm sim missions/flythrough.lua --world ...`) it flies through the best window once
-- and finishes; as a library (`require "flythrough"`) a parent mission drives it with
-- M.request(...) and reads M.result() once it is back in idle: every way back to idle
-- says why (passed; the estimate lost; the passage blocked after max_attempts tries; no
-- window found), so a parent never waits on a flythrough that will not come.
local fsm = require "lib.fsm"
local params = require "lib.params"

local M = {}

M.params = {
  d_front = 2.0,       -- [m] hover point in front of the window (eq. 4.9)
  d_beh = 2.0,         -- [m] goal behind the window (eq. 4.13)
  v_appr = 1.0,        -- [m/s] approaching
  v_hover = 0.3,       -- [m/s] settling at the hover point
  v_through = 0.5,     -- [m/s] through the window
  reach = 0.25,        -- [m] goal reached
  reach_yaw = 0.15,    -- [rad] heading reached
  hover_time = 2.0,    -- [s] minimal hovering time in front
  fresh = 0.5,         -- [s] an estimate corrected this recently is up to date
  timeout = 25.0,      -- [s] flythrough in progress
  max_attempts = 2,    -- passages tried (escaping back in between) before the window is given up
  max_hover = 20.0,    -- [s] waiting in front for a fresh estimate before giving up
  approach_stuck = 10.0, -- [s] approaching without getting 0.3 m nearer the point in front: nearer, or given up
  d_front_min = 1.0,   -- [m] the nearest hover point tried when the one at d_front cannot be reached
  autostart = true,    -- fly through the best window as soon as there is one
  finish = true,       -- finish the mission after one passage (standalone use)
  search_time = 120.0, -- [s] give up when no window was found by then (standalone)
  -- [m] the corridor of the line through the window, either side of it: the 0.8 m body's
  -- half-width plus a margin. No return of the latest scan may lie inside it before the
  -- passage starts, nor while it lasts (a mullion, bars, an obstacle close behind).
  corridor_half_width = 0.5,
  blocked_time = 1.0,  -- [s] a corridor blocked this long in front of the window: given up
  -- [m] the nearest goal behind the window tried when something inside (furniture, a wall
  -- of the room) blocks the corridor to d_beh: the goal comes nearer by 0.25 m steps, its
  -- corridor checked `goal_margin` beyond it, down to this (the body well past the wall).
  d_beh_min = 1.0,
  goal_margin = 0.5,   -- [m]
  -- [s] outside, before the passage: a target without a detection for this long in the
  -- LiDAR's current mode is looked for in the other (see keep_seeing).
  mode_switch = 1.0,
}

local P = {}
local machine

-- The end of a flythrough request: back to idle with the result a parent reads.
local function give_up(m, cmd, why)
  cmd:log("flythrough: " .. why)
  m.data.result = { passed = false, why = why }
  m.data.last_passed = false
  m.data.done = true
  m.data.blocked_since, m.data.blocked_logged = nil, nil
  return "idle"
end

-- The target is an estimate id, or a window table remembered by a parent mission (when
-- the estimate itself may have been discarded, e.g. after exploring a room): then the
-- live estimate nearest to it (within 1 m) if any, else the remembered window.
local function find(ctx, target)
  if type(target) == "table" then
    local best, best_d = nil, 1.0
    for _, w in ipairs(ctx.windows) do
      local d = uavm.distance(w, target)
      if d < best_d then best, best_d = w, d end
    end
    return best or target
  end
  for _, w in ipairs(ctx.windows) do
    if w.id == target then return w end
  end
  return nil
end

-- The estimate `w` with its normal turned to agree with the yaw the passage started on.
-- A window's normal has no preferred sign: standing in the opening, the UAV's scans of both
-- sides made a new estimate of the same window facing the other way, and the goal behind
-- it (d_beh along the normal, on the far side) flipped back into the room
-- (generated multi_floor 28: out through the window, back in, and held inside).
local function aligned(w, yaw0)
  if not yaw0 or math.abs(uavm.angle_diff(w.yaw, yaw0)) <= math.pi / 2 then return w end
  local yaw = w.yaw + math.pi
  if yaw > math.pi then yaw = yaw - 2 * math.pi end
  return { x = w.x, y = w.y, z = w.z, yaw = yaw, width = w.width, height = w.height, id = w.id, updated = w.updated }
end

local function reached(ctx, x, y, z, heading, planar)
  local d = planar and uavm.distance(ctx.pose, { x = x, y = y, z = z }, "xy")
                    or uavm.distance(ctx.pose, { x = x, y = y, z = z })
  return d < P.reach and math.abs(uavm.angle_diff(heading, ctx.pose.yaw)) < P.reach_yaw
end

-- Which side of the window the UAV is on, along the window's normal.
local function side_of(w, p)
  return (p.x - w.x) * math.cos(w.yaw) + (p.y - w.y) * math.sin(w.yaw)
end

-- ctx.inside follows where the UAV is, not what was planned: whenever the UAV is on the
-- other side of the window it started the passage from, it is in where it was out (and
-- the other way round) — also when it crosses back while escaping, or an estimate is
-- lost half-way. Out only under the sky: past a false estimate's plane the UAV is still
-- under the ceiling, and the detections it then took as "from outside" judged a closed
-- window inside SAFE (the UAV flew into it next).
local function track_inside(m, ctx, cmd)
  local w = m.data.window
  if not w or not m.data.start_side then return end
  local beyond = side_of(w, ctx.pose) * m.data.start_side < 0
  local want = m.data.start_inside ~= beyond
  if not want and ctx.range_up == ctx.range_up then want = m.data.inside_cmd end  -- a ceiling above
  if want ~= m.data.inside_cmd then
    cmd:set_inside(want)
    m.data.inside_cmd = want
  end
  return beyond
end

-- Whether the straight corridor from the UAV through the window to its goal behind is
-- free of returns of the latest scan; logs the first blocking return.
local function corridor_clear(m, ctx, cmd, x, y, z)
  local clear, along, lateral = uavm.corridor_clear(ctx.pose, { x = x, y = y, z = z }, P.corridor_half_width)
  if not clear and not m.data.blocked_logged then
    cmd:log(string.format("corridor blocked: a return %.2f m ahead, %.2f m from the line", along, lateral))
    m.data.blocked_logged = true
  end
  return clear
end

-- The goal's depth behind the window: d_beh when the corridor to it is free, else the
-- deepest of d_beh - 0.25, - 0.5, ... down to d_beh_min whose corridor is free to
-- goal_margin beyond it (a cabinet or the room's far wall 2 m inside must not turn a
-- passable window away); nil when none is.
local function goal_depth(ctx, w, side, z)
  local d = P.d_beh
  while d >= P.d_beh_min - 1e-9 do
    local margin = d < P.d_beh and P.goal_margin or 0.0
    local gx, gy, gz = uavm.through_goal(w, side, d + margin, z)
    if uavm.corridor_clear(ctx.pose, { x = gx, y = gy, z = gz }, P.corridor_half_width) then return d end
    d = d - 0.25
  end
  return nil
end

local states = {}

states.idle = {
  enter = function(m, ctx, cmd) cmd:hover() end,
  tick = function(m, ctx, cmd)
    cmd:hover()
    if m.data.request then
      m.data.target, m.data.request = m.data.request, nil
      m.data.mode_since, m.data.mode_logged, m.data.fruitless, m.data.seen_in_mode = nil, nil, nil, nil
      return "approaching"
    end
    if P.autostart and ctx.best and not m.data.done then
      m.data.target = ctx.best.id
      m.data.mode_since, m.data.mode_logged, m.data.fruitless, m.data.seen_in_mode = nil, nil, nil, nil
      return "approaching"
    end
  end,
}

-- Outside, before the passage, the LiDAR mode that keeps seeing the window. Behind a
-- smoke plume only the indoor (sensitivity) mode sees it — the outdoor mode loses the
-- walls in smoke (thesis 6.4) — while in the sun the indoor mode is blind to the facade:
-- neither mode is right everywhere, so when the target has had no detection for a while
-- in the current mode, the other one is tried. The while is mode_switch seconds, times one
-- more for every time the other mode was tried for this target and gave nothing: in the
-- sun the indoor mode is tried less and less, and the outdoor mode, which sees the window
-- there, keeps the scans. A window the outdoor mode keeps seeing never switches; one seen
-- only through smoke settles in the indoor mode, which the passage uses anyway.
local function keep_seeing(m, ctx, cmd, w)
  if ctx.inside or not w.updated then return end  -- a remembered window has no detections
  local d = m.data
  d.fruitless = d.fruitless or { stability = 0, sensitivity = 0 }
  d.mode_since = d.mode_since or ctx.t
  if w.updated > d.mode_since then
    d.fruitless[ctx.lidar_mode] = 0  -- this mode sees it
    d.seen_in_mode = true
  end
  local other = ctx.lidar_mode == "stability" and "sensitivity" or "stability"
  local wait = P.mode_switch * (1 + math.min(d.fruitless[other], 4))
  if ctx.t - math.max(w.updated, d.mode_since) > wait then
    if not d.seen_in_mode then d.fruitless[ctx.lidar_mode] = d.fruitless[ctx.lidar_mode] + 1 end
    cmd:lidar_mode(other)
    d.mode_since, d.seen_in_mode = ctx.t, false
    if not d.mode_logged then
      cmd:log(string.format("no detection of the window for %.1f s: LiDAR to the %s mode", ctx.t - w.updated, other))
      d.mode_logged = true
    end
  end
end

-- A live estimate the flythrough was asked for by id that is no longer SAFE: it narrowed
-- below what the UAV passes (WindowEstimatorParams::min_safe_height, min_safe_width).
-- A remembered window (the way out) is flown as remembered.
local function no_longer_safe(m, w)
  return type(m.data.target) ~= "table" and w.id ~= nil and w.safe == false
end

-- To the point in front of the window, facing its centre, at `speed`; the goal, or nil
-- when the estimate is lost.
local function to_front(m, ctx, cmd, speed, state)
  local w = find(ctx, m.data.target)
  if not w then cmd:log(state .. ": estimate lost"); return nil end
  if no_longer_safe(m, w) then return nil, false, true end
  keep_seeing(m, ctx, cmd, w)
  local x, y, z, h = uavm.approach_goal(w, ctx.pose, m.data.d_front or P.d_front)
  cmd:line({ x = x, y = y, z = z }, { speed = speed, face = w })
  return w, reached(ctx, x, y, z, h)
end

-- Flying to the point in front of the window. When the UAV stops getting nearer (the
-- bumper holding it short of a column or furniture near that point, inside) the point
-- comes 0.5 m nearer the window, down to d_front_min; then the window is given up.
states.approaching = {
  enter = function(m, ctx, cmd)
    m.data.nearest, m.data.nearer_at, m.data.d_front = math.huge, ctx.t, P.d_front
  end,
  tick = function(m, ctx, cmd)
    local w, there, unsafe = to_front(m, ctx, cmd, P.v_appr, "approaching")
    if unsafe then return give_up(m, cmd, "the window's estimate is no longer passable (it narrowed)") end
    if not w then return give_up(m, cmd, "estimate lost while approaching") end
    if there then return "hover" end
    local x, y, z = uavm.approach_goal(w, ctx.pose, m.data.d_front)
    local d = uavm.distance(ctx.pose, { x = x, y = y, z = z })
    if d < m.data.nearest - 0.3 then m.data.nearest, m.data.nearer_at = d, ctx.t end
    if ctx.t - m.data.nearer_at > P.approach_stuck then
      if m.data.d_front - 0.5 >= P.d_front_min - 1e-9 then
        m.data.d_front = m.data.d_front - 0.5
        m.data.nearest, m.data.nearer_at = math.huge, ctx.t
        cmd:log(string.format("approaching: held %.1f m short of the point in front; trying %.1f m in front",
                              d, m.data.d_front))
        return
      end
      return give_up(m, cmd, string.format("approach blocked: held %.1f m short of the point %.1f m in front of "
                                           .. "the window for %.0f s", d, m.data.d_front, P.approach_stuck))
    end
  end,
}

-- Hovering in front for a minimal time.
states.hover = {
  tick = function(m, ctx, cmd)
    local w, there, unsafe = to_front(m, ctx, cmd, P.v_hover, "hover")
    if unsafe then return give_up(m, cmd, "the window's estimate is no longer passable (it narrowed)") end
    if not w then return give_up(m, cmd, "estimate lost while hovering in front") end
    if m:age(ctx) >= P.hover_time and there then return "fly_through" end
    if m:age(ctx) > P.max_hover then return give_up(m, cmd, "could not settle in front of the window") end
  end,
}

-- Waiting for an estimate corrected by a detection since we got here.
states.fly_through = {
  tick = function(m, ctx, cmd)
    local w = find(ctx, m.data.target)
    if not w then return give_up(m, cmd, "estimate lost before the passage") end
    if no_longer_safe(m, w) then return give_up(m, cmd, "the window's estimate is no longer passable (it narrowed)") end
    if m:age(ctx) > P.max_hover then return give_up(m, cmd, "no fresh detection of the window in front of it") end
    keep_seeing(m, ctx, cmd, w)
    local x, y, z = uavm.approach_goal(w, ctx.pose, m.data.d_front or P.d_front)
    cmd:line({ x = x, y = y, z = z }, { speed = P.v_hover, face = w })
    -- A remembered window (no id) has no detections to wait for.
    -- The line through the window must be free before the passage starts.
    local side = uavm.window_side(w, ctx.pose)
    local depth = goal_depth(ctx, w, side, ctx.pose.z)
    local gx, gy, gz = uavm.through_goal(w, side, depth or P.d_beh, ctx.pose.z)
    if not depth and not corridor_clear(m, ctx, cmd, gx, gy, gz) then
      m.data.blocked_since = m.data.blocked_since or ctx.t
      if ctx.t - m.data.blocked_since > P.blocked_time then
        return give_up(m, cmd, "passage blocked: a return inside the corridor through the window")
      end
      return
    end
    m.data.blocked_since = nil
    if w.id == nil or (w.updated > m.since and ctx.t - w.updated < P.fresh) then
      m.data.side = side
      m.data.d_beh = depth
      if depth < P.d_beh then
        cmd:log(string.format("the corridor to %.2f m behind the window is blocked: the goal %.2f m behind", P.d_beh, depth))
      end
      m.data.start_inside = ctx.inside
      m.data.inside_cmd = ctx.inside
      m.data.z0 = ctx.pose.z
      m.data.start_side = side_of(w, ctx.pose)
      m.data.window = { x = w.x, y = w.y, z = w.z, yaw = w.yaw, width = w.width, height = w.height }
      m.data.yaw0 = w.yaw
      m.data.passed = false
      m.data.attempts = (m.data.attempts or 0) + 1
      if w.id then cmd:use_window(w.id) end
      return "in_progress"
    end
  end,
}

-- Through the centre to d_beh behind, at the altitude the manoeuvre started at.
states.in_progress = {
  enter = function(m, ctx, cmd)
    cmd:lidar_mode(ctx.inside and "stability" or "sensitivity")  -- outdoor mode outside only
  end,
  tick = function(m, ctx, cmd)
    local w = find(ctx, m.data.target)
    if not w then
      -- Estimate lost (thesis 4.1.1): finish on the last known window once through,
      -- otherwise escape back to the hover point.
      if not m.data.passed then cmd:log("in progress: estimate lost before the window; escaping"); return "escaping" end
      w = m.data.window
    elseif not m.data.passed and no_longer_safe(m, w) then
      cmd:log("in progress: the window's estimate is no longer passable (it narrowed); escaping")
      return "escaping"
    end
    w = aligned(w, m.data.yaw0)
    if w ~= m.data.window then
      m.data.window = { x = w.x, y = w.y, z = w.z, yaw = w.yaw, width = w.width, height = w.height }
    end
    local x, y, z, h = uavm.through_goal(w, m.data.side, m.data.d_beh, m.data.z0)
    -- Until the window is passed, every scan is checked against the corridor ahead (to the
    -- margin beyond a goal brought nearer).
    local cx, cy, cz = x, y, z
    if m.data.d_beh < P.d_beh then cx, cy, cz = uavm.through_goal(w, m.data.side, m.data.d_beh + P.goal_margin, m.data.z0) end
    if not m.data.passed and not corridor_clear(m, ctx, cmd, cx, cy, cz) then
      -- Nearer, the scans see further inside: a goal brought nearer may still be free.
      local depth = goal_depth(ctx, w, m.data.side, m.data.z0)
      if depth and depth < m.data.d_beh then
        cmd:log(string.format("in progress: the corridor is blocked further in: the goal %.2f m behind", depth))
        m.data.d_beh = depth
        return
      end
      cmd:log("in progress: corridor blocked; escaping")
      cmd:hover()
      return "escaping"
    end
    cmd:line({ x = x, y = y, z = z }, { speed = P.v_through, heading = h, altitude = m.data.z0 })
    local beyond = track_inside(m, ctx, cmd)
    if not m.data.passed and beyond then
      m.data.passed = true
      cmd:log("passed the window")
    end
    if reached(ctx, x, y, z, h, true) then
      m.data.done = true
      m.data.last_passed = m.data.passed
      m.data.result = { passed = m.data.passed, why = m.data.passed and "passed" or "reached the goal without crossing the window" }
      if P.finish then cmd:finish(m.data.passed, m.data.passed and "through the window" or "did not pass") end
      return "idle"
    end
    if m:age(ctx) > P.timeout then
      cmd:log("flythrough timed out")
      if m.data.passed then
        m.data.done, m.data.last_passed = true, true
        m.data.result = { passed = true, why = "passed (the goal behind it not reached in time)" }
        return "idle"
      end
      return "escaping"
    end
  end,
}

-- Back to the hover point at full approach speed.
states.escaping = {
  tick = function(m, ctx, cmd)
    local w = find(ctx, m.data.target) or m.data.window
    track_inside(m, ctx, cmd)
    local x, y, z, h = uavm.approach_goal(w, ctx.pose, m.data.d_front or P.d_front)
    cmd:line({ x = x, y = y, z = z }, { speed = P.v_appr, face = w })
    if reached(ctx, x, y, z, h) then
      if (m.data.attempts or 0) >= P.max_attempts then
        return give_up(m, cmd, string.format("passage blocked: %d attempts did not get through", m.data.attempts))
      end
      return "hover"
    end
  end,
}

function M.init(ctx, given)
  P = params.merge(M.params, given, "flythrough")
  machine = fsm.new(states, "idle")
end

-- Requests from a parent mission or the REPL: fly through estimate `id`, or cancel.
-- They take effect at the next tick (thesis 4.1.1: a new goal preempts idle, hover in
-- front and fly through; a cancel stops those, and escapes from an unfinished flythrough).
function M.request(what, id)
  if what == "fly_through" then
    local s = machine.state
    if s == "idle" or s == "hover" or s == "fly_through" then
      machine.data.request = id
      machine.data.done = false
      machine.data.last_passed = nil
      machine.data.result = nil
      machine.data.attempts = 0
      machine:go_next("idle")
    end
  elseif what == "cancel" then
    if machine.state == "in_progress" then
      if not machine.data.passed then machine:go_next("escaping") end
    else
      machine:go_next("idle")
    end
  else
    error("flythrough.request: unknown request '" .. tostring(what) .. "' (fly_through, cancel)", 2)
  end
end

function M.state() return machine.state end
-- The last states entered, oldest first (at most 64).
function M.history() return machine.history end
-- After a flythrough: whether the UAV passed the window (nil while none finished).
function M.last_passed() return machine.data.last_passed end
-- After a flythrough request, once back in idle: { passed = bool, why = "..." }; nil while
-- it is still under way (or none was asked for).
function M.result() return machine.data.result end

function M.tick(ctx, cmd)
  machine:tick(ctx, cmd)
  if P.finish and machine.state == "idle" and not machine.data.done and ctx.t > P.search_time then
    cmd:finish(false, "no window found in " .. P.search_time .. " s")
  end
end

return M
