-- wall_follow.lua — Explore a room along its walls, once round (thesis 4.2).
--
-- approach: to d_des from the closest wall, turned to phi_des relative to the coming
-- motion (eq. 4.17-4.20); follow: along the walls at d_des, turning at oncoming walls and
-- obstacles, stepping over windows (eq. 4.21-4.28), until back at the start after a full
-- turn. Standalone it finishes then; as a library a parent calls M.tick until M.done().
local fsm = require "lib.fsm"
local params = require "lib.params"

local M = {}

M.params = {
  d_des = 1.5,             -- [m] distance from the wall (thesis: 1.5-2)
  d_off = 0.5,             -- [m] oncoming-wall offset (thesis: 0.5-1)
  phi_des = math.pi / 2,   -- [rad] yaw relative to the motion: facing the room
  v_des = 0.5,             -- [m/s] (thesis: 0.5)
  counter_clockwise = true,
  min_round_time = 10.0,   -- [s] a round shorter than this is no round
  max_time = 400.0,        -- [s] give up
  finish = true,           -- finish the mission when done (standalone use)
}

local P = {}
local machine, wf

local states = {}

states.approach = {
  tick = function(m, ctx, cmd)
    local x, y, z, heading, reached = wf:approach(ctx)
    if not x then cmd:hover(); return end
    cmd:line({ x = x, y = y, z = ctx.pose.z }, { speed = P.v_des, heading = heading })
    if reached then
      wf:start_round(ctx)
      cmd:log("wall reached; following")
      return "follow"
    end
  end,
}

states.follow = {
  tick = function(m, ctx, cmd)
    local x, y, z, heading = wf:follow(ctx)
    if not x then cmd:hover(); cmd:log("no wall in view"); return end
    cmd:line({ x = x, y = y, z = ctx.pose.z }, { speed = P.v_des, heading = heading })
    local done, turned = wf:round_done(ctx)
    if done and m:age(ctx) > P.min_round_time then
      cmd:log(string.format("round complete (turned %.1f rad)", turned))
      return "done"
    end
  end,
}

states.done = {
  enter = function(m, ctx, cmd) cmd:hover() end,
  tick = function(m, ctx, cmd)
    cmd:hover()
    if P.finish then cmd:finish(true, "explored the room") end
  end,
}

function M.init(ctx, given)
  P = params.merge(M.params, given, "wall_follow")
  wf = uavm.WallFollower({ d_des = P.d_des, d_off = P.d_off, phi_des = P.phi_des, v_des = P.v_des,
                           counter_clockwise = P.counter_clockwise })
  machine = fsm.new(states, "approach")
end

-- Requests from a parent mission or the REPL: "start" (again, with parameters overriding
-- the current ones: request("start", { d_des = 1.0 })) or "cancel" (hover, done).
function M.request(what, given)
  if what == "start" then
    local merged = {}
    for k, v in pairs(P) do merged[k] = v end
    for k, v in pairs(given or {}) do merged[k] = v end
    M.init(nil, merged)
  elseif what == "cancel" then
    machine:go_next("done")
  else
    error("wall_follow.request: unknown request '" .. tostring(what) .. "' (start, cancel)", 2)
  end
end

function M.done() return machine.state == "done" end
function M.state() return machine.state end

function M.tick(ctx, cmd)
  if ctx.t > P.max_time and P.finish then
    cmd:finish(false, "no full round in " .. P.max_time .. " s")
    return
  end
  machine:tick(ctx, cmd)
end

return M
