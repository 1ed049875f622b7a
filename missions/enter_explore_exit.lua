-- enter_explore_exit.lua — The whole thesis task (chapter 5): find a window, fly in,
-- explore the room along its walls, leave through the same window, return to the start.
--
-- search:  LiDAR in outdoor mode, along the facade nearest the start at d_search (facing
--          it) and round the building's corners, or towards a given search point, until
--          the estimator offers a safe window not already given up; the window is
--          remembered. Once round the whole building with none: "no open window found",
--          home, land.
-- enter:   the flythrough state machine through it (LiDAR switched to indoor mode as the
--          flythrough starts, the altitude filter told at the passage).
-- explore: frontier exploration (explore.lua: an occupancy grid from the scans, the
--          nearest reachable frontier, through doorways into further rooms, around
--          columns) until no reachable frontier is left or its budget is spent, then back
--          through the map to the front of the window; or (param explore = "walls") wall
--          following once round the room. In a room too narrow for either (narrower than
--          2 d_des + 0.2 m, e.g. a hut) "auto" turns in place at the room's centre.
-- exit:    the flythrough out through the same window (the live estimate if it is still
--          there, else the remembered geometry).
-- home:    back to the start pose outside (and down, with land_at_home).
--
-- Nothing waits for ever: a flythrough that gives up (estimate lost, passage blocked) sends
-- the search on with that window marked doubtful; the mission has its own time budget
-- (max_time, below the simulator's limit); every failure's message names the phase and
-- the cause.
local flythrough = require "flythrough"
local wall_follow = require "wall_follow"
local explore = require "explore"
local fsm = require "lib.fsm"
local params = require "lib.params"

local M = {}

M.params = {
  -- A search point [m, rad]; when not given, the facade nearest the start is followed.
  search_x = false, search_y = false, search_z = false, search_heading = false,
  d_search = 6.0,          -- [m] distance from the facade while searching
  v_search = 1.0,          -- [m/s]
  v_home = 1.0,            -- [m/s]
  d_des = 1.5,             -- [m] wall distance inside (thesis 6.2: 1.5)
  d_off = 0.5,             -- [m] (thesis 6.2: 0.5)
  phi_des = math.pi / 2,   -- [rad] facing the room
  v_wall = 0.5,            -- [m/s]
  max_time = 540.0,        -- [s] the mission's budget (the simulator stops at 600 s)
  tries_per_window = 2,    -- flythroughs at one window before it is given up
  search_rounds = 1,       -- rounds of the building before "no open window found"
  land_at_home = true,     -- land at the start pose once back
  trail_step = 1.5,        -- [m] home is flown back along the way came, a point every this far
  -- Windows onto smoke look like black covers to the LiDAR's outdoor mode. While the
  -- engine holds such dark gaps (ctx.dark_gaps), look at them in the indoor mode for
  -- dark_look seconds, at most every dark_period seconds (the indoor mode is blind to
  -- sunlit walls, so the search plan is not fed its scans meanwhile).
  -- "frontier", "walls", "turn" or "auto" (frontier where the room is wide enough, else turn).
  explore = "auto",
  explore_time = 300.0,    -- [s] the frontier exploration's budget (of max_time)
  explore_budget_m = 300.0, -- [m] of flight inside
  d_back = 2.0,            -- [m] in front of the window, the end of the way back to it
  explore_clearance = 0.75, -- [m] the exploration's paths from the walls (bumper radius 0.6 m + margin)
  log_map = true,          -- the exploration's map into the mission log
  explore_verbose = false, -- every plan of the exploration into the mission log
  dark_check = true,
  dark_look = 0.4,         -- [s] about five scans
  dark_period = 2.0,       -- [s]
  dark_look_max = 4.0,     -- [s] a look that keeps seeing a window only the indoor mode sees goes on to this
  -- Look every dark_period while searching, dark gaps or not: a smoke plume before the
  -- facade hides the walls beside the window as well as the window, so the outdoor mode
  -- sees no gap of a window's width to ask for a look (false: only while ctx.dark_gaps > 0).
  dark_look_always = true,
}

local P = {}
local machine
local start, window

local states = {}

-- Which estimates only the indoor mode sees. Between two looks (from a quarter of a
-- second after one, when the scans are the outdoor mode's again) an estimate that gets a
-- detection, or is born, is one the outdoor mode sees (m.data.outdoor); one that lived
-- through such a spell without a detection (m.data.unseen_outdoors) is not.
local function note_outdoor(m, ctx)
  local d = m.data
  d.outdoor, d.counted, d.unseen_outdoors = d.outdoor or {}, d.counted or {}, d.unseen_outdoors or {}
  local between_looks = not d.look_until and ctx.t - (d.last_look or -math.huge) > 0.25
  for _, w in ipairs(ctx.windows) do
    if between_looks then
      if d.counted[w.id] == nil or w.detections > d.counted[w.id] then
        d.outdoor[w.id] = true
      else
        d.unseen_outdoors[w.id] = true
      end
    end
    d.counted[w.id] = w.detections
  end
end

-- Detections of the estimates only the indoor mode sees, not the best yet: a look that
-- adds to them is seeing a window the outdoor mode does not (behind a smoke plume).
local function indoor_only_detections(m, ctx)
  local d, n = m.data, 0
  for _, w in ipairs(ctx.windows) do
    if d.unseen_outdoors[w.id] and not d.outdoor[w.id] and not (ctx.best and ctx.best.id == w.id) then
      n = n + w.detections
    end
  end
  return n
end

-- A look at the dark gaps in the indoor mode; true while it lasts (the last reference
-- keeps flying: the indoor mode's scans are no good for following a sunlit facade). A
-- look that keeps adding detections to an estimate only the indoor mode sees goes on, up
-- to dark_look_max: behind a smoke plume the outdoor mode never sees the window, and a
-- few scans every dark_period never make its estimate the best (n_min detections, the
-- variance falling below sigma2_max_best) before the search has flown past.
local function looking(m, ctx, cmd)
  if not P.dark_check then return false end
  local d = m.data
  note_outdoor(m, ctx)
  if d.look_until then
    if ctx.t >= d.look_until and ctx.t < d.look_started + P.dark_look_max then
      local seen = indoor_only_detections(m, ctx)
      if seen > d.look_seen then d.look_until, d.look_seen = ctx.t + P.dark_look, seen end
    end
    if ctx.t < d.look_until then return true end
    d.look_until, d.last_look = nil, ctx.t
    cmd:lidar_mode("stability")
    return true  -- this tick's scan is still an indoor one
  end
  if (ctx.dark_gaps > 0 or P.dark_look_always) and ctx.t - (d.last_look or -math.huge) > P.dark_period then
    d.look_started, d.look_until, d.look_seen = ctx.t, ctx.t + P.dark_look, indoor_only_detections(m, ctx)
    cmd:lidar_mode("sensitivity")
    if ctx.dark_gaps > 0 then
      cmd:log(string.format("looking at %d dark gap(s) in the indoor LiDAR mode", ctx.dark_gaps))
    end
    return true
  end
  return ctx.lidar_mode ~= "stability"
end

-- Windows a flythrough gave up on: { x, y, z, tries, why }.
local doubtful = {}

-- The way flown outside, a point every trail_step metres: home is flown back along it
-- (a straight line home may cross the building).
local trail = {}
local function mark_trail(ctx, state)
  if ctx.inside or (state ~= "search" and state ~= "enter") then return end
  local last = trail[#trail]
  if not last or uavm.distance(last, ctx.pose) >= P.trail_step then
    trail[#trail + 1] = { x = ctx.pose.x, y = ctx.pose.y, z = ctx.pose.z }
  end
end

local function doubt(w, why)
  for _, d in ipairs(doubtful) do
    if uavm.distance(d, w) < 1.0 then
      d.tries, d.why = d.tries + 1, why
      return d.tries
    end
  end
  doubtful[#doubtful + 1] = { x = w.x, y = w.y, z = w.z, tries = 1, why = why }
  return 1
end

local function given_up(w)
  for _, d in ipairs(doubtful) do
    if d.tries >= P.tries_per_window and uavm.distance(d, w) < 1.0 then return true end
  end
  return false
end

-- The window to fly through now: the estimator's best if it is safe and not given up;
-- when the best is one given up, the nearest safe estimate that is not.
local function candidate(ctx)
  local b = ctx.best
  if not b then return nil end
  if b.safe and not given_up(b) then return b end
  if not given_up(b) then return nil end
  local best, best_d = nil, math.huge
  for _, w in ipairs(ctx.windows) do
    if w.safe and not given_up(w) then
      local d = uavm.distance(ctx.pose, w)
      if d < best_d then best, best_d = w, d end
    end
  end
  return best
end

-- Leaves the mission with a failure after flying home (and landing): `why` names the
-- phase and the cause.
local function fail_home(m, cmd, why)
  cmd:log(why .. "; returning")
  m.data.failure = why
  return "home"
end

-- The altitudes to search at: the given one, else those of the a-priori windows (the 2D
-- LiDAR sees a window only at its height), nearest to the start's first; else the start's.
local function search_altitudes(ctx)
  if P.search_z then return { P.search_z } end
  local out = {}
  for _, a in ipairs(ctx.apriori or {}) do
    local known = false
    for _, z in ipairs(out) do known = known or math.abs(z - a.altitude) < 0.3 end
    if not known then out[#out + 1] = a.altitude end
  end
  table.sort(out, function(a, b) return math.abs(a - start.z) < math.abs(b - start.z) end)
  if #out == 0 then out[1] = start.z end
  return out
end

states.search = {
  enter = function(m, ctx, cmd)
    cmd:lidar_mode("stability")
    m.data.following, m.data.round_started = false, false
    if not m.data.altitudes then m.data.altitudes, m.data.level = search_altitudes(ctx), 1 end
  end,
  tick = function(m, ctx, cmd)
    if looking(m, ctx, cmd) then return end
    local b = candidate(ctx)
    if b then
      window = { x = b.x, y = b.y, z = b.z, yaw = b.yaw, width = b.width, height = b.height }
      cmd:log(string.format("window %d found at (%.2f, %.2f, %.2f), %.2f m wide", b.id, b.x, b.y, b.z, b.width))
      flythrough.request("fly_through", b.id)
      return "enter"
    end
    if P.search_x then
      cmd:line({ x = P.search_x, y = P.search_y, z = P.search_z or ctx.pose.z },
               { speed = P.v_search, heading = P.search_heading or ctx.pose.yaw })
      if m:age(ctx) > 60 and uavm.distance(ctx.pose, { x = P.search_x, y = P.search_y, z = P.search_z or ctx.pose.z }) < 0.5 then
        return fail_home(m, cmd, "search: no open window seen from the search point")
      end
      return
    end
    if not ctx.scan then cmd:hover(); return end  -- the facade follower plans on a scan
    -- Along the facade, facing it, at the search altitude (default: the start's), round
    -- the building's corners; once round the whole building, the search has failed.
    local x, y, z, heading, reached
    if m.data.following then
      x, y, z, heading = m.data.facade:follow(ctx)
      if not x then m.data.following = false end
    end
    if not m.data.following then
      x, y, z, heading, reached = m.data.facade:approach(ctx)
      if reached then
        m.data.following = true
        if not m.data.round_started then
          m.data.facade:start_round(ctx)
          m.data.round_started, m.data.rounds = true, 0
        end
      end
    end
    if m.data.round_started and m.data.facade:round_done(ctx) then
      m.data.rounds = m.data.rounds + 1
      if m.data.rounds >= P.search_rounds then
        if m.data.level < #m.data.altitudes then
          m.data.level, m.data.rounds = m.data.level + 1, 0
          cmd:log(string.format("no open window at %.2f m after going round the building; searching at %.2f m",
                                m.data.altitudes[m.data.level - 1], m.data.altitudes[m.data.level]))
        else
          local levels = {}
          for _, a in ipairs(m.data.altitudes) do levels[#levels + 1] = string.format("%.2f", a) end
          local why = #doubtful > 0 and string.format("; %d window(s) given up (last: %s)", #doubtful, doubtful[#doubtful].why) or ""
          return fail_home(m, cmd, "search: no open window found after going round the building at " ..
                                   table.concat(levels, ", ") .. " m" .. why)
        end
      end
      m.data.facade:start_round(ctx)
    end
    if not x then cmd:hover(); return end
    cmd:line({ x = x, y = y, z = m.data.altitudes[m.data.level] }, { speed = P.v_search, heading = heading })
  end,
}

-- A flythrough in progress; when it ends, `next_state` if the UAV passed, else `failure(why)`.
local function through(ctx, cmd, next_state, failure, note)
  flythrough.tick(ctx, cmd)
  local r = flythrough.result()
  if flythrough.state() == "idle" and r ~= nil then
    if not r.passed then return failure(r.why) end
    cmd:log(note)
    return next_state
  end
end

-- The room seen in the latest scan: its narrowest width (over opposite beams) and the
-- centroid of its returns nearer than 8 m.
local function room_extent(ctx)
  local scan, pose = ctx.scan, ctx.scan_pose
  local n = #scan
  local half = n // 2
  local narrowest, sx, sy, k = math.huge, 0, 0, 0
  for i = 1, n do
    local r = scan:range(i)
    if r < 8 then
      local a = pose.yaw + scan:bearing(i)
      sx, sy, k = sx + pose.x + r * math.cos(a), sy + pose.y + r * math.sin(a), k + 1
    end
    if i <= half then
      local o = scan:range(i + half)
      if r + o < narrowest then narrowest = r + o end
    end
  end
  if k == 0 then return narrowest, nil end
  return narrowest, { x = sx / k, y = sy / k }
end

local function explore_state(ctx, cmd)
  if P.explore ~= "auto" then return P.explore end
  local width = room_extent(ctx)
  local choice = width < 2 * P.d_des + 0.2 and "turn" or "frontier"
  cmd:log(string.format("room %.2f m across at its narrowest: exploring by %s", width,
                        choice == "turn" and "turning in place" or "its frontiers"))
  return choice
end

states.enter = {
  tick = function(m, ctx, cmd)
    local next_state = through(ctx, cmd, "explore", function(why)
      local tries = doubt(window, why)
      cmd:log(string.format("entering: %s (try %d of %d at this window); searching on", why, tries, P.tries_per_window))
      return "search"
    end, "inside; exploring")
    if next_state == "explore" then
      local how = explore_state(ctx, cmd)
      if how == "turn" then return "explore_turn" end
      if how == "frontier" then return "explore_frontier" end
    end
    return next_state
  end,
}

-- Out through the window the UAV came in by.
local function leave(cmd, how)
  cmd:log(how .. "; leaving")
  flythrough.request("fly_through", window)
  return "exit"
end

-- A full turn at the room's centre (rooms too small to follow the walls in).
states.explore_turn = {
  enter = function(m, ctx, cmd)
    local _, centre = room_extent(ctx)
    m.data.centre = centre or { x = ctx.pose.x, y = ctx.pose.y }
    m.data.turned, m.data.last_yaw = 0, ctx.pose.yaw
  end,
  tick = function(m, ctx, cmd)
    local c = { x = m.data.centre.x, y = m.data.centre.y, z = ctx.pose.z }
    if not m.data.at_centre then
      cmd:line(c, { speed = P.v_wall, heading = ctx.pose.yaw })
      if uavm.distance(ctx.pose, c, "xy") < 0.2 then m.data.at_centre, m.data.last_yaw = true, ctx.pose.yaw end
      return
    end
    m.data.turned = m.data.turned + uavm.angle_diff(ctx.pose.yaw, m.data.last_yaw)
    m.data.last_yaw = ctx.pose.yaw
    cmd:line(c, { speed = P.v_wall, heading = ctx.pose.yaw + 0.6 })  -- keeps turning left
    if m.data.turned >= 2 * math.pi then return leave(cmd, "room explored by a full turn") end
  end,
}

states.explore = {
  enter = function(m, ctx, cmd)
    wall_follow.init(ctx, { d_des = P.d_des, d_off = P.d_off, phi_des = P.phi_des, v_des = P.v_wall, finish = false })
  end,
  tick = function(m, ctx, cmd)
    wall_follow.tick(ctx, cmd)
    if wall_follow.done() then return leave(cmd, "room explored") end
  end,
}

-- The entry window as walls in the exploration's map (its plane and 0.3 m inside), so
-- that no frontier seen through it draws the UAV back out.
local function window_walls(ctx)
  local tx, ty = -math.sin(window.yaw), math.cos(window.yaw)
  local nx, ny = math.cos(window.yaw), math.sin(window.yaw)
  local side = uavm.window_side(window, ctx.pose)
  local h = window.width / 2 + 0.3
  local out = {}
  for _, off in ipairs({ 0.0, 0.3 }) do
    local cx, cy = window.x + side * off * nx, window.y + side * off * ny
    out[#out + 1] = { { x = cx - h * tx, y = cy - h * ty }, { x = cx + h * tx, y = cy + h * ty } }
  end
  return out
end

states.explore_frontier = {
  enter = function(m, ctx, cmd)
    explore.init(ctx, { v_des = P.v_wall, clearance = P.explore_clearance, max_time = P.explore_time, budget_m = P.explore_budget_m, finish = false,
                        log_map = P.log_map, verbose = P.explore_verbose }, { block = window_walls(ctx) })
  end,
  tick = function(m, ctx, cmd)
    explore.tick(ctx, cmd)
    if explore.done() then
      m.data.explored = explore.result().why
      return "back_to_window"
    end
  end,
}

-- Back through the map to d_back in front of the window, then out through it.
states.back_to_window = {
  enter = function(m, ctx, cmd)
    local x, y = uavm.approach_goal(window, ctx.pose, P.d_back)
    m.data.target = { x = x, y = y, z = window.z }
    m.data.leg, m.data.planned = nil, nil
  end,
  tick = function(m, ctx, cmd)
    local target = m.data.target
    local how = "room explored (" .. m.data.explored .. ")"
    if uavm.distance(ctx.pose, target, "xy") < 0.6 then return leave(cmd, how) end
    if m:age(ctx) > 120 then return leave(cmd, how .. "; the way back to the window took over 120 s") end
    if not m.data.planned or ctx.t - m.data.planned > 1.0 or uavm.distance(ctx.pose, m.data.leg, "xy") < 0.3 then
      local leg, why = explore.way_to(ctx, target, 0.5)
      m.data.planned = ctx.t
      if not leg then return leave(cmd, how .. "; no way back through the map (" .. why .. "), flying straight") end
      m.data.leg = leg
    end
    cmd:line({ x = m.data.leg.x, y = m.data.leg.y, z = target.z }, { speed = P.v_wall, heading = m.data.leg.yaw })
  end,
}

states.exit = {
  tick = function(m, ctx, cmd)
    return through(ctx, cmd, "home", function(why)
      m.data.exit_tries = (m.data.exit_tries or 0) + 1
      if m.data.exit_tries < P.tries_per_window then
        cmd:log("leaving: " .. why .. "; trying again")
        flythrough.request("fly_through", window)
        return
      end
      cmd:finish(false, "exit: could not leave through the window the UAV came in by: " .. why)
    end, "outside; returning")
  end,
}

-- "explored", with the frontier exploration's reason when it flew one.
local function explored_how(m)
  return m.data.explored and "explored (" .. m.data.explored .. ")" or "explored"
end

states.home = {
  enter = function(m, ctx, cmd)
    cmd:lidar_mode("stability")
    -- Back along the trail from its point nearest to here.
    local nearest, best = #trail, math.huge
    for i, p in ipairs(trail) do
      local d = uavm.distance(p, ctx.pose)
      if d < best then nearest, best = i, d end
    end
    m.data.back = nearest
  end,
  tick = function(m, ctx, cmd)
    if m.data.back and m.data.back >= 1 then
      local p = trail[m.data.back]
      cmd:line(p, { speed = P.v_home, face = start })
      if uavm.distance(ctx.pose, p) < 0.5 then m.data.back = m.data.back - 1 end
      return
    end
    if m.data.landing then
      cmd:land()
      if ctx.range_down < 0.45 or (ctx.range_down ~= ctx.range_down and ctx.altitude < 0.45) then
        cmd:finish(m.data.failure == nil, m.data.failure or "entered, " .. explored_how(m) .. ", left, returned and landed")
      end
      return
    end
    cmd:line(start, { speed = P.v_home, heading = start.yaw })
    if uavm.distance(ctx.pose, start) < 0.3 then
      if P.land_at_home then m.data.landing = true; return end
      cmd:finish(m.data.failure == nil, m.data.failure or "entered, " .. explored_how(m) .. ", left and returned")
    end
  end,
}

function M.init(ctx, given)
  P = params.merge(M.params, given, "enter_explore_exit")
  start = { x = ctx.pose.x, y = ctx.pose.y, z = ctx.pose.z, yaw = ctx.pose.yaw }
  flythrough.init(ctx, { autostart = false, finish = false })
  machine = fsm.new(states, "search")
  -- Facade following outside: the wall on the right, facing it (-90 deg to the motion).
  machine.data.facade = uavm.WallFollower({ d_des = P.d_search, phi_des = -math.pi / 2, v_des = P.v_search,
                                            d_off = 1.0, d_p2_max = 2.5 * P.d_search, lookahead = 1.5,
                                            round_corners = true })
end

-- The phase, with the flythrough's or wall follower's own state inside it.
function M.state()
  local s = machine.state
  if s == "enter" or s == "exit" then return s .. ":" .. flythrough.state() end
  if s == "explore" then return s .. ":" .. wall_follow.state() end
  if s == "explore_frontier" then return s .. ":" .. explore.state() end
  return s
end

function M.tick(ctx, cmd)
  mark_trail(ctx, machine.state)
  if ctx.t > P.max_time then
    cmd:hover()
    cmd:finish(false, string.format("out of time (%.0f s) in phase %s", P.max_time, M.state()))
    return
  end
  machine:tick(ctx, cmd)
end

return M
