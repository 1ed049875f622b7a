-- enter_explore_exit.lua — The whole thesis task (chapter 5): find a window, fly in,
-- explore the room along its walls, leave through the same window, return to the start.
--
-- search:  LiDAR in outdoor mode, along the facade nearest the start at d_search (facing
--          it) and round the building's corners, or towards a given search point, until
--          the estimator offers a safe window not already given up; the window is
--          remembered. At each altitude that crosses a band of the a-priori windows'
--          openings (types whose openings share a band in one round). Once round the
--          whole building at all of them with none, or when the rest of the budget is the
--          way home (or too little for one more round and the way home): "no open window
--          found", home, land.
-- enter:   the flythrough state machine through it (LiDAR switched to indoor mode as the
--          flythrough starts, the altitude filter told at the passage).
-- explore: frontier exploration (explore.lua: an occupancy grid from the scans, the
--          nearest reachable frontier, through doorways into further rooms, around
--          columns) until no reachable frontier is left or its budget is spent, then back
--          through the map to the front of the window; or (param explore = "walls") wall
--          following once round the room. In a room too narrow for either (narrower than
--          2 d_des + 0.2 m, e.g. a hut) "auto" turns in place at the room's centre.
--          Exploring at least explore_height above the floor (furniture is below the
--          LiDAR's plane) and clear of the known windows' sills and lintels, the windows
--          walled in the map through the wall's depth; an opening the map did not know is
--          noticed by the lost ceiling (ctx.range_up), flown back in through and walled off.
-- exit:    the flythrough out through the same window (the live estimate if it is still
--          there, else the remembered geometry), confirmed by the sky above (a ceiling
--          after the passage: still inside); when that window is blocked from inside,
--          another SAFE one, and last the way in flown backwards.
-- home:    back to the start pose outside along the way flown (its loops erased), and
--          down (land_at_home) onto what the lower rangefinder sees; held short of the way
--          for home_stuck seconds, the mission ends saying where.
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
  explore_height = 1.4,    -- [m] above the floor at least, exploring (tables, beds, sideboards are below it)
  -- [m] above the floor at most, when an altitude clear of the windows' sills and lintels is
  -- sought: doorways are 2.0 m high or more, and the body's top stays 0.15 m under that.
  explore_height_max = 1.625,
  ceiling_margin = 0.6,    -- [m] below the ceiling at least, exploring
  -- [m] The search's scan plane at least this far inside each a-priori window's opening it
  -- is to see (the altitude's error and the plane's tilt at range: WindowDetectorParams::h_tol).
  search_z_margin = 0.3,
  -- [m] Exploring, the UAV's centre at least this far inside every known window's opening
  -- (a-priori, entry, seen from outside) or this far above or below it: the 0.45 m body's
  -- half (0.225 m), the localisation's height error (~0.1 m) and a little. The scan plane
  -- sees through a window it is inside of; just inside a sill the body is not (a UAV
  -- exploring 0.21 m above a sill flew into it through an opening the map did not know).
  opening_z_margin = 0.375,
  log_map = true,          -- the exploration's map into the mission log
  explore_verbose = false, -- every plan of the exploration into the mission log
  -- Inside, the upper rangefinder always sees a ceiling; without one for this long the UAV
  -- has left the building through an opening the map did not know (the exploration ends,
  -- the mission flies home from where it is).
  no_ceiling_time = 1.0,   -- [s]
  max_reentries = 8,       -- flights back in through such openings before flying home from outside
  land_time = 30.0,        -- [s] a landing not down in this long fails (saying so)
  home_stuck = 30.0,       -- [s] flying home no nearer the next point of the way for this long fails (saying where)
  unstick_time = 3.0,      -- [s] held in place this long (inside; re-entering or home, outside too) with a return near ...
  unstick_distance = 0.75, -- [m] ... nearer than this (the bumper's 0.6 m radius and a little) ...
  unstick_step = 0.4,      -- [m] ... the UAV steps this far straight away from the nearest return
  dark_check = true,
  dark_look = 0.4,         -- [s] about five scans
  dark_period = 2.0,       -- [s]
  dark_look_max = 4.0,     -- [s] a look that keeps seeing a window only the indoor mode sees goes on to this
  -- Look every dark_period while searching, dark gaps or not: a smoke plume before the
  -- facade hides the walls beside the window as well as the window, so the outdoor mode
  -- sees no gap of a window's width to ask for a look (false: only while ctx.dark_gaps > 0).
  dark_look_always = true,
  -- A window that several a-priori types of its width may be (ctx.windows[i].probe_lo,
  -- probe_hi: their openings share too little height to be passable whichever it is) is
  -- probed: from d_probe in front, the UAV flies at v_probe to the nearer of probe_margin
  -- under the highest lintel and over the lowest sill (never below probe_z_min), then to
  -- the other, scanning; a plane that sees the opening where one type has wall tells them
  -- apart. The nearer first: a window out of sight for long is lost (n_lost_max, 10 s).
  -- At most probe_tries per window, each for at most probe_time.
  d_probe = 2.5,           -- [m]
  v_probe = 0.3,           -- [m/s]
  probe_margin = 0.08,     -- [m]
  probe_z_min = 0.5,       -- [m] never lower (the 0.45 m body 0.275 m over the ground)
  probe_time = 45.0,       -- [s]
  probe_tries = 2,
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
-- Windows probed for their type: { x, y, z, tries }.
local probed = {}

-- Every window the estimator offered while the UAV was outside: all in the outer walls
-- (the search faces the facades), covered ones too. Inside they become walls of the
-- exploration's map, so that no frontier seen through one draws the UAV out through it.
local facade_windows = {}
local function remember_facade_windows(ctx)
  if ctx.inside then return end
  for _, w in ipairs(ctx.windows) do
    local known = false
    for _, f in ipairs(facade_windows) do
      if uavm.distance(f, w) < 1.0 then
        f.x, f.y, f.z, f.yaw, f.width, f.height = w.x, w.y, w.z, w.yaw, math.max(f.width, w.width), w.height
        known = true
        break
      end
    end
    if not known and #facade_windows < 100 then
      facade_windows[#facade_windows + 1] = { x = w.x, y = w.y, z = w.z, yaw = w.yaw, width = w.width, height = w.height }
    end
  end
end

-- The way flown outside, a point every trail_step metres: home is flown back along it
-- (a straight line home may cross the building).
-- Loops are erased as they close (back within half a step of an earlier point, in plan
-- view: a round of the building at another altitude): home is then the way out without
-- the rounds, not every round of the search flown backwards.
-- The same inside (a point every metre from where the exploration began): the way back
-- to the window when the map has none.
local trail, inside_trail = {}, {}
local function extend_trail(t, pose, step)
  local last = t[#t]
  if last and uavm.distance(last, pose) < step then return end
  for k = 1, #t - 3 do
    if uavm.distance(t[k], pose, "xy") < 0.5 * step then
      for i = #t, k + 1, -1 do t[i] = nil end
      t[k] = { x = pose.x, y = pose.y, z = pose.z }
      return
    end
  end
  t[#t + 1] = { x = pose.x, y = pose.y, z = pose.z }
end
-- The index of the point of `t` nearest `pose` (uavm.distance's `mode`); #t when empty.
local function nearest_point(t, pose, mode)
  local nearest, best = #t, math.huge
  for i, p in ipairs(t) do
    local d = uavm.distance(p, pose, mode)
    if d < best then nearest, best = i, d end
  end
  return nearest
end
local exploring = { explore = true, explore_turn = true, explore_frontier = true, back_to_window = true }
local function mark_trail(ctx, state)
  if not ctx.inside and (state == "search" or state == "enter") then extend_trail(trail, ctx.pose, P.trail_step) end
  if ctx.inside and exploring[state] then extend_trail(inside_trail, ctx.pose, 1.0) end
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

-- Windows given up because their estimate was lost (a transient: the detector lost it at
-- a corner, in a gust) get one more try, once per mission, in one more round at the
-- altitude of the first of them. False when there is none.
local function retry_transient(m)
  local first
  for _, d in ipairs(doubtful) do
    if d.tries >= P.tries_per_window and d.why:find("estimate lost") then
      d.tries = P.tries_per_window - 1
      first = first or d
    end
  end
  if not first then return false end
  m.data.retried = true
  local best, best_dz = m.data.level, math.huge
  for i, a in ipairs(m.data.altitudes) do
    if math.abs(a - first.z) < best_dz then best, best_dz = i, math.abs(a - first.z) end
  end
  m.data.level, m.data.rounds = best, 0
  return true
end

-- The live estimate nearest the UAV of those `wanted` accepts, nil when none.
local function nearest_window(ctx, wanted)
  local best, best_d = nil, math.huge
  for _, w in ipairs(ctx.windows) do
    if wanted(w) then
      local d = uavm.distance(ctx.pose, w)
      if d < best_d then best, best_d = w, d end
    end
  end
  return best
end

-- The window to fly through now: the estimator's best if it is safe and not given up;
-- when the best is one given up, the nearest safe estimate that is not.
local function candidate(ctx)
  local b = ctx.best
  if not b then return nil end
  if b.safe and not given_up(b) then return b end
  if not given_up(b) then return nil end
  return nearest_window(ctx, function(w) return w.safe and not given_up(w) end)
end

-- How often the window near `w` was probed.
local function probes_of(w)
  for _, p in ipairs(probed) do
    if uavm.distance(p, w, "xy") < 1.0 then return p end
  end
  return nil
end

-- The nearest estimate to probe (see d_probe), nil when none.
local function probe_target(ctx)
  return nearest_window(ctx, function(w)
    local p = probes_of(w)
    return w.probe_lo and not w.closed and not given_up(w) and (not p or p.tries < P.probe_tries)
  end)
end

-- Leaves the mission with a failure after flying home (and landing): `why` names the
-- phase and the cause.
local function fail_home(m, cmd, why)
  cmd:log(why .. "; returning")
  m.data.failure = why
  return "home"
end

-- The altitudes to search at: the given one, else those that cross the a-priori windows'
-- openings (the 2D LiDAR sees a window only at its height), nearest to the start's first;
-- else the start's. Windows whose openings share a band (search_z_margin inside each) are
-- searched in one round at its middle: the estimate then keeps the part common to the
-- windows its pairs fit, passable whichever it is (WindowEstimatorParams::min_safe_height).
local function search_altitudes(ctx)
  if P.search_z then return { P.search_z } end
  local bands = {}
  for _, a in ipairs(ctx.apriori or {}) do
    local m = math.min(P.search_z_margin, a.height / 2)
    bands[#bands + 1] = { a.altitude - a.height / 2 + m, a.altitude + a.height / 2 - m }
  end
  table.sort(bands, function(a, b) return a[1] < b[1] end)
  local out, lo, hi = {}, nil, nil
  for _, b in ipairs(bands) do
    if lo and b[1] <= hi then
      lo, hi = math.max(lo, b[1]), math.min(hi, b[2])
    else
      if lo then out[#out + 1] = (lo + hi) / 2 end
      lo, hi = b[1], b[2]
    end
  end
  if lo then out[#out + 1] = (lo + hi) / 2 end
  table.sort(out, function(a, b) return math.abs(a - start.z) < math.abs(b - start.z) end)
  if #out == 0 then out[1] = start.z end
  return out
end

-- How long flying home from here takes at most: back along the trail at v_home (a quarter
-- more for the turns and the climbs), then the landing.
local function time_home(ctx)
  local length, prev = 0.0, ctx.pose
  for i = nearest_point(trail, ctx.pose), 1, -1 do
    length = length + uavm.distance(prev, trail[i])
    prev = trail[i]
  end
  length = length + uavm.distance(prev, start)
  return 1.25 * length / P.v_home + P.land_time
end

states.search = {
  enter = function(m, ctx, cmd)
    cmd:lidar_mode("stability")
    m.data.following, m.data.round_started = false, false
    if not m.data.altitudes then m.data.altitudes, m.data.level = search_altitudes(ctx), 1 end
  end,
  tick = function(m, ctx, cmd)
    if ctx.t > P.max_time - time_home(ctx) then
      return fail_home(m, cmd, string.format("search: no open window found by %.0f s, when the rest of the budget "
                                             .. "(%.0f s) is the way home", ctx.t, P.max_time))
    end
    if looking(m, ctx, cmd) then return end
    local b = candidate(ctx)
    if b then
      window = { x = b.x, y = b.y, z = b.z, yaw = b.yaw, width = b.width, height = b.height }
      cmd:log(string.format("window %d found at (%.2f, %.2f, %.2f), %.2f m wide", b.id, b.x, b.y, b.z, b.width))
      flythrough.request("fly_through", b.id)
      return "enter"
    end
    local pw = probe_target(ctx)
    if pw then
      m.data.probe_id = pw.id
      return "probe"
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
          m.data.round_started, m.data.rounds, m.data.round_t0 = true, 0, ctx.t
        end
      end
    end
    if m.data.round_started and m.data.facade:round_done(ctx) then
      m.data.rounds = m.data.rounds + 1
      if m.data.rounds >= P.search_rounds then
        local round_time = ctx.t - (m.data.round_t0 or m.since)
        if m.data.level < #m.data.altitudes and not m.data.retried
            and ctx.t + round_time > P.max_time - time_home(ctx) then
          local levels = {}
          for i = 1, m.data.level do levels[#levels + 1] = string.format("%.2f", m.data.altitudes[i]) end
          return fail_home(m, cmd, string.format("search: no open window found after going round the building at %s m; "
                                                 .. "no time left for another round (%.0f s) and the way home",
                                                 table.concat(levels, ", "), round_time))
        elseif m.data.level < #m.data.altitudes and not m.data.retried then
          m.data.level, m.data.rounds = m.data.level + 1, 0
          cmd:log(string.format("no open window at %.2f m after going round the building; searching at %.2f m",
                                m.data.altitudes[m.data.level - 1], m.data.altitudes[m.data.level]))
        elseif not m.data.retried and ctx.t < P.max_time - 150 and retry_transient(m) then
          cmd:log(string.format("no open window after going round the building at every altitude; one more round "
                                .. "at %.2f m for the window(s) whose estimate was lost", m.data.altitudes[m.data.level]))
        else
          local levels = {}
          for _, a in ipairs(m.data.altitudes) do levels[#levels + 1] = string.format("%.2f", a) end
          local why = #doubtful > 0 and string.format("; %d window(s) given up (last: %s)", #doubtful, doubtful[#doubtful].why) or ""
          return fail_home(m, cmd, "search: no open window found after going round the building at " ..
                                   table.concat(levels, ", ") .. " m" .. why)
        end
      end
      m.data.facade:start_round(ctx)
      m.data.round_t0 = ctx.t
    end
    if not x then cmd:hover(); return end
    cmd:line({ x = x, y = y, z = m.data.altitudes[m.data.level] }, { speed = P.v_search, heading = heading })
  end,
}

-- Telling the a-priori types a window may be apart (see d_probe): in front of it, up to
-- under the highest lintel, down to over the lowest sill, scanning; back to the search as
-- soon as the estimate is safe (the search then takes it), lost, or the sweep is done.
states.probe = {
  enter = function(m, ctx, cmd)
    cmd:lidar_mode("stability")
    m.data.probe_phase = "front"
    local w
    for _, e in ipairs(ctx.windows) do if e.id == m.data.probe_id then w = e end end
    if w then
      local p = probes_of(w)
      if not p then p = { x = w.x, y = w.y, z = w.z, tries = 0 }; probed[#probed + 1] = p end
      p.tries = p.tries + 1
      cmd:log(string.format("window %d may be any of the a-priori windows of its width between %.2f and %.2f m: "
                            .. "probing from %.1f m in front", w.id, w.probe_lo, w.probe_hi, P.d_probe))
    end
  end,
  tick = function(m, ctx, cmd)
    local w
    for _, e in ipairs(ctx.windows) do if e.id == m.data.probe_id then w = e end end
    if not w then cmd:log("probe: estimate lost; searching on"); return "search" end
    if w.safe then
      cmd:log(string.format("probe: window %d is the one %.2f m high at %.2f m", w.id, w.height, w.z))
      return "search"
    end
    if ctx.t > P.max_time - time_home(ctx) or m:age(ctx) > P.probe_time then
      cmd:log("probe: not told apart in time; searching on")
      return "search"
    end
    local lo, hi = w.probe_lo, w.probe_hi
    if not lo then  -- told apart, not yet judged: in front, at its altitude
      lo, hi = w.z, w.z
    end
    local x, y, _, heading = uavm.approach_goal(w, ctx.pose, P.d_probe)
    local z_hi = math.max(P.probe_z_min, hi - P.probe_margin)
    local z_lo = math.max(P.probe_z_min, lo + P.probe_margin)
    local phase = m.data.probe_phase
    if phase == "front" then
      cmd:line({ x = x, y = y, z = ctx.pose.z }, { speed = P.v_search, heading = heading })
      if uavm.distance(ctx.pose, { x = x, y = y, z = ctx.pose.z }) < 0.3 then
        m.data.probe_phase = math.abs(ctx.pose.z - z_lo) < math.abs(ctx.pose.z - z_hi) and "down" or "up"
        m.data.probe_first = m.data.probe_phase
      end
    elseif phase == "up" or phase == "down" then
      local z = phase == "up" and z_hi or z_lo
      cmd:line({ x = x, y = y, z = z }, { speed = P.v_probe, heading = heading })
      if math.abs(ctx.pose.z - z) < 0.05 then
        if phase == m.data.probe_first then
          m.data.probe_phase = phase == "up" and "down" or "up"
        else
          m.data.probe_phase, m.data.probe_end = "settle", z
        end
        m.data.settle_t = ctx.t
      end
    else  -- the last scans at the far end, and the estimator's step after them
      cmd:line({ x = x, y = y, z = m.data.probe_end }, { speed = P.v_probe, heading = heading })
      if ctx.t - m.data.settle_t > 1.0 then
        cmd:log(string.format("probe: window %d not told apart; searching on", w.id))
        return "search"
      end
    end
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

-- The way the UAV flew in, from the hover point in front to inside, a point every 0.3 m:
-- known free, it is the way out of last resort (flown backwards).
local entry_path = {}

states.enter = {
  enter = function(m, ctx, cmd) entry_path = {} end,
  tick = function(m, ctx, cmd)
    if flythrough.state() == "in_progress" then extend_trail(entry_path, ctx.pose, 0.3) end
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
local explore_altitude  -- below (the exploring altitude clear of sills and lintels)

states.explore_turn = {
  enter = function(m, ctx, cmd)
    local _, centre = room_extent(ctx)
    m.data.centre = centre or { x = ctx.pose.x, y = ctx.pose.y }
    m.data.turned, m.data.last_yaw = 0, ctx.pose.yaw
    -- Up to the exploring altitude where the UAV came in, before crossing the room: the
    -- passage's altitude is a low window's, and furniture stands below the rule's altitude
    -- (through a 0.85 m window, on to the centre at that height, into a 0.72 m table).
    m.data.turn_z = math.max(ctx.pose.z, explore_altitude(ctx))
    m.data.climb_from = { x = ctx.pose.x, y = ctx.pose.y }
    if m.data.turn_z > ctx.pose.z + 0.05 then
      cmd:log(string.format("turning at %.2f m, %.2f m above the floor", m.data.turn_z,
                            ctx.altitude + m.data.turn_z - ctx.pose.z))
    end
  end,
  tick = function(m, ctx, cmd)
    if not m.data.climbed then
      cmd:line({ x = m.data.climb_from.x, y = m.data.climb_from.y, z = m.data.turn_z }, { speed = P.v_wall, heading = ctx.pose.yaw })
      if math.abs(ctx.pose.z - m.data.turn_z) < 0.1 or m:age(ctx) > 15 then m.data.climbed = true end
      return
    end
    local c = { x = m.data.centre.x, y = m.data.centre.y, z = m.data.turn_z }
    if not m.data.at_centre then
      cmd:line(c, { speed = P.v_wall, heading = ctx.pose.yaw })
      -- The bumper may hold the UAV short of the centre (furniture there): turn where it is.
      local stuck = m:age(ctx) > 30
      if uavm.distance(ctx.pose, c, "xy") < 0.2 or stuck then
        if stuck then cmd:log(string.format("the room's centre not reached in 30 s: turning %.1f m from it",
                                            uavm.distance(ctx.pose, c, "xy"))) end
        m.data.at_centre, m.data.last_yaw = true, ctx.pose.yaw
        m.data.centre = { x = ctx.pose.x, y = ctx.pose.y }
        m.data.turn_started = ctx.t
      end
      return
    end
    m.data.turned = m.data.turned + uavm.angle_diff(ctx.pose.yaw, m.data.last_yaw)
    m.data.last_yaw = ctx.pose.yaw
    cmd:line(c, { speed = P.v_wall, heading = ctx.pose.yaw + 0.6 })  -- keeps turning left
    if m.data.turned >= 2 * math.pi then return leave(cmd, "room explored by a full turn") end
    if ctx.t - m.data.turn_started > 60 then
      return leave(cmd, string.format("room explored by turning %.0f deg in 60 s (a full turn did not complete)",
                                      math.deg(m.data.turned)))
    end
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

-- A window as walls in the exploration's map: its plane, and each of `offsets` [m]
-- further on the UAV's side, 0.3 m wider than it on either side.
local function walls_of(w, ctx, offsets, out)
  local tx, ty = -math.sin(w.yaw), math.cos(w.yaw)
  local nx, ny = math.cos(w.yaw), math.sin(w.yaw)
  local side = uavm.window_side(w, ctx.pose)
  local h = w.width / 2 + 0.3
  for _, off in ipairs(offsets) do
    local cx, cy = w.x + side * off * nx, w.y + side * off * ny
    out[#out + 1] = { { x = cx - h * tx, y = cy - h * ty }, { x = cx + h * tx, y = cy + h * ty } }
  end
  return out
end

-- The entry window and every other window seen from outside (they lie in outer walls) as
-- walls of the exploration's map: the plane the estimate lies in (the facade) and 0.3 and
-- 0.6 m inside it, through the thickness of a 0.5 m wall. The scan plane passes through an
-- open window, but the lintel and the sill do not lie in it: a UAV exploring at another
-- altitude than the passage's flew into the lintel of a low window 0.66 m inside the inner
-- face, the plan 0.75 m from the facade line alone.
local window_depths = { 0.0, 0.3, 0.6 }
local function window_walls(ctx)
  local out = walls_of(window, ctx, window_depths, {})
  for _, f in ipairs(facade_windows) do
    if uavm.distance(f, window) > 0.5 then walls_of(f, ctx, window_depths, out) end
  end
  return out
end

-- True once the upper rangefinder has seen no ceiling for no_ceiling_time while the UAV
-- explores inside: it has left the building through an opening the map did not know.
local function left_the_building(m, ctx)
  local d = m.data
  if ctx.range_up == ctx.range_up then
    d.ceiling_seen, d.ceiling_lost = ctx.t, nil
    d.last_inside = { x = ctx.pose.x, y = ctx.pose.y, z = ctx.pose.z }
    return false
  end
  d.ceiling_seen = d.ceiling_seen or ctx.t
  d.ceiling_lost = d.ceiling_lost or { x = ctx.pose.x, y = ctx.pose.y }
  return ctx.t - d.ceiling_seen >= P.no_ceiling_time
end

-- Out of the building without the flythrough: back in the way it came (the opening then
-- a wall of the map) and on with `phase_state`, at most max_reentries times (a building
-- has few openings, and each is walled off once flown out of); else home from here.
local function out_unplanned(m, ctx, cmd, phase, phase_state)
  local d = m.data
  d.reentries = (d.reentries or 0) + 1
  if d.reentries <= P.max_reentries and d.last_inside and d.ceiling_lost then
    local dx, dy = d.ceiling_lost.x - d.last_inside.x, d.ceiling_lost.y - d.last_inside.y
    local n = math.sqrt(dx * dx + dy * dy)
    if n > 0.05 then dx, dy = dx / n, dy / n else dx, dy = math.cos(ctx.pose.yaw), math.sin(ctx.pose.yaw) end
    -- 1.6 m back from where the ceiling was lost: clear of the new walls by more than the
    -- exploration's clearance, so that it can plan from there.
    -- First back to 0.8 m outside that point on the same line (the gusts may have blown
    -- the UAV aside: a straight line from there to inside met the wall beside the opening,
    -- the bumper held it there, and the gusts pushed it into the wall), then in.
    d.reenter = { to = { x = d.ceiling_lost.x - 1.6 * dx, y = d.ceiling_lost.y - 1.6 * dy, z = d.last_inside.z },
                  front = { x = d.ceiling_lost.x + 0.8 * dx, y = d.ceiling_lost.y + 0.8 * dy, z = d.last_inside.z },
                  at = d.ceiling_lost, dx = dx, dy = dy, phase = phase, state = phase_state }
    cmd:log(string.format("left the building through an unknown opening near (%.1f, %.1f) while %s (no ceiling "
                          .. "for %.1f s): back in the way it came", d.ceiling_lost.x, d.ceiling_lost.y, phase,
                          P.no_ceiling_time))
    cmd:hover()
    return "reenter"
  end
  cmd:set_inside(false)
  cmd:lidar_mode("stability")
  m.data.partly = true
  m.data.explored = string.format("left the building through an unknown opening near (%.1f, %.1f) while %s",
                                  ctx.pose.x, ctx.pose.y, phase)
  cmd:log(m.data.explored .. " (no ceiling for " .. P.no_ceiling_time .. " s); returning")
  cmd:hover()
  return "home"
end

-- Back inside through the opening just left by (the way it came, which was free), the
-- opening then walls of the exploration's map (across the way, 1.6 m either side: the
-- widest window plus margin; at the point the ceiling was lost and 0.3 m back inside).
states.reenter = {
  tick = function(m, ctx, cmd)
    local r = m.data.reenter
    if r.front then
      local dx, dy = r.front.x - ctx.pose.x, r.front.y - ctx.pose.y
      -- Already on the line in (less than 0.3 m off it, between the front point and inside)?
      local off = math.abs(dx * r.dy - dy * r.dx)
      local along = -(dx * r.dx + dy * r.dy)  -- > 0: nearer the opening than the front point
      if off < 0.3 and along > -0.2 then r.front = nil end
    end
    cmd:line(r.front or r.to, { speed = P.v_wall, heading = ctx.pose.yaw })
    -- Back inside: under a ceiling at the point 1.6 m in, or held short of it (the bumper
    -- near furniture or a jamb) for 3 s under a ceiling more than 0.4 m in from where the
    -- ceiling was lost (in the opening, the lintel is a ceiling too); the UAV held short
    -- used to count as still out and fly home from inside.
    local d = uavm.distance(ctx.pose, r.to, "xy")
    if not m.data.re_nearest or d < m.data.re_nearest - 0.1 then m.data.re_nearest, m.data.re_at = d, ctx.t end
    local inward = -((ctx.pose.x - r.at.x) * r.dx + (ctx.pose.y - r.at.y) * r.dy)
    local held = ctx.t - m.data.re_at > 3.0 and inward > 0.4  -- half the body in, not under a lintel
    if ctx.range_up == ctx.range_up and (d < 0.4 or held) then
      m.data.re_nearest = nil
      local ex = explore.explorer()
      for _, back in ipairs({ 0.0, 0.3 }) do
        local cx, cy = r.at.x - back * r.dx, r.at.y - back * r.dy
        ex:block({ x = cx - 1.6 * r.dy, y = cy + 1.6 * r.dx }, { x = cx + 1.6 * r.dy, y = cy - 1.6 * r.dx })
      end
      cmd:log(string.format("back inside; the opening near (%.1f, %.1f) is a wall of the map now", r.at.x, r.at.y))
      m.data.ceiling_seen, m.data.resume_explore = ctx.t, true
      return r.state
    end
    if m:age(ctx) > 20 then
      m.data.reentries, m.data.re_nearest = math.huge, nil
      return out_unplanned(m, ctx, cmd, r.phase .. ", and not back inside in 20 s")
    end
  end,
}

-- The altitude to explore at: at least explore_height above the floor (furniture below
-- the LiDAR's plane is invisible to it: a window 0.85 m above the floor had the UAV fly
-- into a 0.72 m table), at most ceiling_margin below the ceiling, never below the window's.
local function explore_altitude_rule(ctx)
  local z = ctx.pose.z
  if ctx.altitude == ctx.altitude and ctx.altitude < P.explore_height then z = z + P.explore_height - ctx.altitude end
  if ctx.range_up == ctx.range_up then z = math.min(z, ctx.pose.z + ctx.range_up - P.ceiling_margin) end
  return math.max(z, ctx.pose.z)
end

-- The openings [lo, hi] of every window known: a-priori, the entry window, those seen
-- from outside.
local function window_openings(ctx)
  local r = {}
  local function add(z, h)
    if z == z and h == h and h > 0 then r[#r + 1] = { z - h / 2, z + h / 2 } end
  end
  for _, a in ipairs(ctx.apriori or {}) do add(a.altitude, a.height) end
  add(window.z, window.height)
  for _, f in ipairs(facade_windows) do add(f.z, f.height) end
  return r
end

-- At altitude z the body passes each opening cleanly or meets only its wall.
local function clear_of_sills_and_lintels(z, openings)
  local m = P.opening_z_margin
  for _, o in ipairs(openings) do
    local passes = z >= o[1] + m and z <= o[2] - m
    local misses = z <= o[1] - m or z >= o[2] + m
    if not (passes or misses) then return false end
  end
  return true
end

-- The rule's altitude, or the nearest above it clear of every known sill and lintel that
-- keeps ceiling_margin below the ceiling and the body under the doorways
-- (explore_height_max).
function explore_altitude(ctx)
  local z = explore_altitude_rule(ctx)
  local openings = window_openings(ctx)
  if clear_of_sills_and_lintels(z, openings) then return z end
  -- Never below the rule's altitude: below it is the furniture (a UAV sent down to the
  -- window's centre, clear of the sills, flew into a 0.78 m table), and the altitude
  -- filter's floor may be wrong just inside (one sent 0.9 m down flew into the floor slab).
  local lowest = z
  local highest = ctx.range_up == ctx.range_up and ctx.pose.z + ctx.range_up - P.ceiling_margin or math.huge
  if ctx.altitude == ctx.altitude then
    highest = math.min(highest, math.max(z, ctx.pose.z + P.explore_height_max - ctx.altitude))
  end
  local best
  local m = P.opening_z_margin
  for _, o in ipairs(openings) do
    for _, c in ipairs({ o[1] + m, o[2] - m, o[1] - m, o[2] + m, (o[1] + o[2]) / 2 }) do
      if c >= lowest - 1e-9 and c <= highest + 1e-9 and clear_of_sills_and_lintels(c, openings)
          and (not best or math.abs(c - z) < math.abs(best - z)) then
        best = c
      end
    end
  end
  return best or z
end

states.explore_frontier = {
  enter = function(m, ctx, cmd)
    if m.data.resume_explore then  -- back from an unplanned excursion: the same map goes on
      m.data.resume_explore = nil
      return
    end
    m.data.explore_z = explore_altitude(ctx)
    if m.data.explore_z > ctx.pose.z + 0.05 then
      cmd:log(string.format("exploring at %.2f m, %.2f m above the floor (the window is %.2f m above it)",
                            m.data.explore_z, ctx.altitude + m.data.explore_z - ctx.pose.z, ctx.altitude))
    end
    explore.init(ctx, { v_des = P.v_wall, clearance = P.explore_clearance, max_time = P.explore_time, budget_m = P.explore_budget_m, finish = false,
                        log_map = P.log_map, verbose = P.explore_verbose, z = m.data.explore_z }, { block = window_walls(ctx) })
  end,
  tick = function(m, ctx, cmd)
    if left_the_building(m, ctx) then return out_unplanned(m, ctx, cmd, "exploring", "explore_frontier") end
    explore.tick(ctx, cmd)
    if explore.done() then
      m.data.explored = explore.result().why
      return "back_to_window"
    end
  end,
}

-- No way back through the map (the target in front of the window not reachable with the
-- exploration's clearance): back along the way flown inside, loops erased, to where the
-- exploration began, then out; straight out when there is no such way either.
local function retrace_or_leave(m, cmd, how)
  if #inside_trail < 2 then return leave(cmd, how .. ", flying straight") end
  m.data.retrace_how = how .. ", back along the way flown inside"
  return "retrace"
end

states.retrace = {
  enter = function(m, ctx, cmd)
    m.data.back_i = nearest_point(inside_trail, ctx.pose, "xy")
  end,
  tick = function(m, ctx, cmd)
    if left_the_building(m, ctx) then return out_unplanned(m, ctx, cmd, "flying back to the window", "back_to_window") end
    if m.data.back_i < 1 or m:age(ctx) > 120 then return leave(cmd, m.data.retrace_how) end
    local p = inside_trail[m.data.back_i]
    local dx, dy = p.x - ctx.pose.x, p.y - ctx.pose.y
    cmd:line({ x = p.x, y = p.y, z = m.data.explore_z or ctx.pose.z },
             { speed = P.v_wall, heading = (dx * dx + dy * dy > 0.01) and math.atan(dy, dx) or ctx.pose.yaw })
    if uavm.distance(ctx.pose, p, "xy") < 0.4 then m.data.back_i = m.data.back_i - 1 end
  end,
}

-- Back through the map to d_back in front of the window, then out through it.
states.back_to_window = {
  enter = function(m, ctx, cmd)
    local x, y = uavm.approach_goal(window, ctx.pose, P.d_back)
    m.data.target = { x = x, y = y, z = m.data.explore_z or window.z }
    m.data.leg, m.data.planned, m.data.requested = nil, nil, false
  end,
  tick = function(m, ctx, cmd)
    if left_the_building(m, ctx) then
      return out_unplanned(m, ctx, cmd, "flying back to the window", "back_to_window")
    end
    local target = m.data.target
    local how = "room explored (" .. m.data.explored .. ")"
    if uavm.distance(ctx.pose, target, "xy") < 0.6 then return leave(cmd, how) end
    if m:age(ctx) > 120 then return leave(cmd, how .. "; the way back to the window took over 120 s") end
    -- The way is asked for in one tick and taken in the next (planned off the tick): asked
    -- a tick early (a tick's flight short of the leg's end, a tick before the period), so
    -- that it is flown when it is due.
    local tick, early = 0.02, P.v_wall * 0.02
    if m.data.requested then
      m.data.requested = false
      local leg, why = explore.way()
      if not leg then return retrace_or_leave(m, cmd, how .. "; no way back through the map (" .. why .. ")") end
      m.data.leg = leg
    elseif not m.data.planned or ctx.t - m.data.planned > 1.0 - tick or uavm.distance(ctx.pose, m.data.leg, "xy") < 0.3 + early then
      explore.request_way(ctx, target, 0.5)
      m.data.planned, m.data.requested = ctx.t, true
    end
    if not m.data.leg then cmd:hover(); return end
    cmd:line({ x = m.data.leg.x, y = m.data.leg.y, z = target.z }, { speed = P.v_wall, heading = m.data.leg.yaw })
  end,
}

-- Another way out when the entry window is blocked from inside: the nearest SAFE
-- estimate that is not the entry window and not given up (nil when there is none).
local function other_exit(ctx)
  return nearest_window(ctx, function(w) return w.safe and uavm.distance(w, window) > 1.0 and not given_up(w) end)
end

-- A way out that failed: the same window again, then another SAFE one (through the map),
-- then the mission fails saying why. Returns the next state (nil: stay in exit).
local function exit_failed(m, ctx, cmd, why)
  m.data.exit_tries = (m.data.exit_tries or 0) + 1
  if m.data.exit_tries < P.tries_per_window then
    cmd:log("leaving: " .. why .. "; trying again")
    flythrough.request("fly_through", window)
    return nil
  end
  for _ = 1, P.tries_per_window do doubt(window, why) end
  local w = other_exit(ctx)
  if w then
    cmd:log(string.format("leaving: %s; the window the UAV came in by is given up, out through window %d at "
                          .. "(%.2f, %.2f, %.2f) instead", why, w.id, w.x, w.y, w.z))
    window = { x = w.x, y = w.y, z = w.z, yaw = w.yaw, width = w.width, height = w.height }
    m.data.exit_tries = 0
    if explore.explorer() then return "back_to_window" end
    flythrough.request("fly_through", w.id)
    return nil
  end
  if #entry_path >= 2 and not m.data.reversed_entry then
    m.data.reversed_entry = true
    cmd:log("leaving: " .. why .. "; no other SAFE window: out the way the UAV came in, backwards")
    return "exit_reversed"
  end
  cmd:finish(false, "exit: could not leave through the window the UAV came in by (" .. why
                    .. ") and no other SAFE window is known")
  return nil
end

-- Out along the way in, backwards: to its inside end through the map's free space (a
-- straight line: the UAV is in front of that window, inside), then point by point.
states.exit_reversed = {
  enter = function(m, ctx, cmd)
    m.data.rev_i = #entry_path
    cmd:lidar_mode("sensitivity")
  end,
  tick = function(m, ctx, cmd)
    if m.data.rev_i < 1 then
      cmd:set_inside(false)
      cmd:lidar_mode("stability")
      cmd:log("out the way the UAV came in")
      m.data.reversed_out = true
      return "confirm_out"
    end
    if m:age(ctx) > 90 then
      cmd:finish(false, "exit: could not leave through the window the UAV came in by, nor the way it came in (90 s)")
      return
    end
    local p = entry_path[m.data.rev_i]
    cmd:line(p, { speed = P.v_wall, heading = ctx.pose.yaw })
    if uavm.distance(ctx.pose, p) < 0.25 then m.data.rev_i = m.data.rev_i - 1 end
  end,
}

states.exit = {
  tick = function(m, ctx, cmd)
    return through(ctx, cmd, "confirm_out", function(why) return exit_failed(m, ctx, cmd, why) end, "outside; returning")
  end,
}

-- Out for the flythrough is out for the sky too: outside, the upper rangefinder sees no
-- ceiling. A flythrough that passed the plane of an estimate away from the opening (a
-- false SAFE one, a wall 3 m off; an estimate 0.35 m off) leaves the UAV inside under its
-- ceiling: then that way out failed, and the next is tried (exit_failed).
states.confirm_out = {
  enter = function(m, ctx, cmd) m.data.sky_since = nil end,
  tick = function(m, ctx, cmd)
    cmd:hover()
    if ctx.range_up ~= ctx.range_up then
      m.data.sky_since = m.data.sky_since or ctx.t
      if ctx.t - m.data.sky_since >= 0.5 then
        cmd:set_inside(false)  -- the flythrough leaves it inside while a ceiling is above
        return "home"
      end
      return
    end
    m.data.sky_since = nil
    if m:age(ctx) < 3.0 then return end
    -- Only the way in flown backwards is known to end outside whatever is above (an
    -- overhang, a balcony); after a flythrough a ceiling means the UAV is still inside
    -- (even at the window it came in by: an estimate 0.35 m off was "passed" inside).
    if m.data.reversed_out then
      cmd:log("a ceiling still above after the way in flown backwards: taken as an overhang; returning")
      return "home"
    end
    cmd:set_inside(true)
    cmd:lidar_mode("sensitivity")
    m.data.exit_tries = P.tries_per_window  -- that estimate is not a way out: no second try at it
    return exit_failed(m, ctx, cmd, "the flythrough passed the window's estimate, but a ceiling is still above the UAV: it is inside")
      or "exit"
  end,
}

-- "explored", with the frontier exploration's reason when it flew one.
local function explored_how(m)
  if not m.data.explored then return "explored" end
  return (m.data.partly and "explored partly (" or "explored (") .. m.data.explored .. ")"
end

states.home = {
  enter = function(m, ctx, cmd)
    cmd:lidar_mode("stability")
    -- Back along the trail from its point nearest to here.
    m.data.back = nearest_point(trail, ctx.pose)
  end,
  tick = function(m, ctx, cmd)
    -- Every point of the way home is a step nearer; held short of one (the bumper cutting
    -- every line: back inside through an opening as an excursion was given up) for
    -- home_stuck seconds, the mission ends saying where, hovering.
    local goal = (m.data.back and m.data.back >= 1) and trail[m.data.back] or start
    if goal ~= m.data.goal then m.data.goal, m.data.nearest, m.data.nearer_at = goal, math.huge, ctx.t end
    local d = uavm.distance(ctx.pose, goal)
    if d < m.data.nearest - 0.3 then m.data.nearest, m.data.nearer_at = d, ctx.t end
    if not m.data.landing and ctx.t - m.data.nearer_at > P.home_stuck then
      local why = string.format("home: held %.1f m short of the way home at (%.1f, %.1f, %.1f) for %.0f s", d,
                                ctx.pose.x, ctx.pose.y, ctx.pose.z, P.home_stuck)
      cmd:hover()
      cmd:finish(false, m.data.failure and (m.data.failure .. "; " .. why) or why)
      return
    end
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
      elseif ctx.t - m.data.landing > P.land_time then
        local why = string.format("home: not down %.0f s after the landing began (%.2f m above the ground below)",
                                  P.land_time, ctx.range_down)
        cmd:hover()
        cmd:finish(false, m.data.failure and (m.data.failure .. "; " .. why) or why)
      end
      return
    end
    cmd:line(start, { speed = P.v_home, heading = start.yaw })
    if uavm.distance(ctx.pose, start) < 0.3 then
      if P.land_at_home then m.data.landing = ctx.t; return end
      cmd:finish(m.data.failure == nil, m.data.failure or "entered, " .. explored_how(m) .. ", left and returned")
    end
  end,
}

function M.init(ctx, given)
  P = params.merge(M.params, given, "enter_explore_exit")
  start = { x = ctx.pose.x, y = ctx.pose.y, z = ctx.pose.z, yaw = ctx.pose.yaw }
  doubtful, trail, inside_trail, facade_windows, entry_path = {}, {}, {}, {}, {}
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

-- Held by the bumper inside: lines between trail points and plans cut short at the walls
-- left the UAV in a room's inner corner, 0.16 m from both walls, and every later line was
-- cut at its first point (the bumper lets the UAV no nearer a return than it is) — it
-- hovered there until the budget. A UAV that has not moved 0.2 m in unstick_time seconds,
-- a return nearer than unstick_distance, steps unstick_step straight away from the
-- nearest return (nearer to nothing it is near, so the bumper lets it), then the state
-- goes on. Not in a passage (the jambs are near there by design) nor while hovering in
-- front of a window.
local may_be_held = { retrace = true, back_to_window = true, exit_reversed = true, reenter = true, home = true }
local function unstick(ctx, cmd)
  local d = machine.data
  local u = d.unstick
  if u then
    if ctx.t < u.until_t and uavm.distance(ctx.pose, u.to, "xy") > 0.1 then
      cmd:line(u.to, { speed = 0.3, heading = ctx.pose.yaw })
      return true
    end
    d.unstick, d.still_at, d.still_since = nil, nil, nil
  end
  local moving = may_be_held[machine.state] or (machine.state == "exit" and flythrough.state() == "approaching")
  local outside_too = machine.state == "reenter" or machine.state == "home"  -- held against the facade
  if not moving or not (ctx.inside or outside_too) or not ctx.scan then
    d.still_at = nil
    return false
  end
  if not d.still_at or uavm.distance(ctx.pose, d.still_at, "xy") > 0.2 then
    d.still_at, d.still_since = { x = ctx.pose.x, y = ctx.pose.y, z = ctx.pose.z }, ctx.t
    return false
  end
  if ctx.t - d.still_since < P.unstick_time then return false end
  local range, bearing = ctx.scan:nearest()
  if not range or range > P.unstick_distance then return false end
  local a = ctx.scan_pose.yaw + bearing + math.pi
  d.unstick = { to = { x = ctx.pose.x + P.unstick_step * math.cos(a), y = ctx.pose.y + P.unstick_step * math.sin(a),
                       z = ctx.pose.z }, until_t = ctx.t + 4.0 }
  cmd:log(string.format("held %.0f s in %s with a return %.2f m away: stepping %.1f m away from it", ctx.t - d.still_since,
                        M.state(), range, P.unstick_step))
  d.still_at = nil
  cmd:line(d.unstick.to, { speed = 0.3, heading = ctx.pose.yaw })
  return true
end

function M.tick(ctx, cmd)
  mark_trail(ctx, machine.state)
  if machine.state == "search" or machine.state == "enter" then remember_facade_windows(ctx) end
  if ctx.t > P.max_time then
    cmd:hover()
    cmd:finish(false, string.format("out of time (%.0f s) in phase %s", P.max_time, M.state()))
    return
  end
  if unstick(ctx, cmd) then return end
  machine:tick(ctx, cmd)
end

return M
