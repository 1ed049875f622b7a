-- interactive.lua — Hold position and do what is asked: the REPL's default mission.
--
-- Requests (from the REPL's request(...) or a parent mission's M.request(...)):
--   request("fly_through", id)       fly through window estimate `id` (thesis 4.1.1)
--   request("wall_follow", {d_des=1.5, ...})  follow the walls once round (thesis 4.2)
--   request("goto", x, y, z [, yaw]) fly a straight line there and hold
--   request("lidar", "sensitivity" | "stability")   switch the LiDAR's mode
--   request("inside", true | false)  tell the altitude filter the UAV is in / out
--   request("land")                  straight down to just above the ground, and hold
--   request("cancel")                stop what is going on (escaping from an unfinished
--                                    flythrough, as the thesis' cancel does) and hold
-- M.state() says what it is doing: "hold", "goto", "flythrough:<state>",
-- "wall_follow:<state>".
local flythrough = require "flythrough"
local wall_follow = require "wall_follow"
local params = require "lib.params"

local M = {}

M.params = {
  v_goto = 0.5,   -- [m/s]
  reach = 0.2,    -- [m] a goto goal is reached
}

local P = {}
local activity = "hold"
local goal = nil
local pending = {}   -- settings for the next tick's cmd (lidar mode, inside)

function M.init(ctx, given)
  P = params.merge(M.params, given, "interactive")
  flythrough.init(ctx, { autostart = false, finish = false })
  activity, goal, pending = "hold", nil, {}
end

function M.request(what, a, b, c, d)
  if what == "fly_through" then
    if type(a) ~= "number" and type(a) ~= "table" then
      error("request(\"fly_through\", id): id must be a window estimate id (see ctx.windows)", 2)
    end
    flythrough.request("fly_through", a)
    activity, busy = "flythrough", false
  elseif what == "wall_follow" then
    local given = {}
    for k, v in pairs(a or {}) do given[k] = v end
    given.finish = false
    wall_follow.init(nil, given)
    activity = "wall_follow"
  elseif what == "goto" then
    for i, v in ipairs({ a, b, c }) do
      if type(v) ~= "number" then error("request(\"goto\", x, y, z [, yaw]): argument " .. (i + 1) .. " must be a number", 2) end
    end
    goal = { x = a, y = b, z = c, yaw = d }
    activity = "goto"
  elseif what == "land" then
    activity = "land"
  elseif what == "lidar" then
    if a ~= "sensitivity" and a ~= "stability" then
      error("request(\"lidar\", mode): mode is \"sensitivity\" (indoor) or \"stability\" (outdoor)", 2)
    end
    pending.lidar = a
  elseif what == "inside" then
    if type(a) ~= "boolean" then error("request(\"inside\", flag): flag must be true or false", 2) end
    pending.inside = a
  elseif what == "cancel" then
    if activity == "flythrough" then
      flythrough.request("cancel")
    elseif activity == "wall_follow" then
      wall_follow.request("cancel")
      activity = "hold"
    else
      activity = "hold"
    end
  else
    error("request: unknown request '" .. tostring(what) .. "' (fly_through, wall_follow, goto, land, lidar, inside, cancel)", 2)
  end
end

function M.state()
  if activity == "flythrough" then return "flythrough:" .. flythrough.state() end
  if activity == "wall_follow" then return "wall_follow:" .. wall_follow.state() end
  return activity
end

local busy = false  -- the flythrough machine has left idle since the request

function M.tick(ctx, cmd)
  if pending.lidar then cmd:lidar_mode(pending.lidar) end
  if pending.inside ~= nil then cmd:set_inside(pending.inside) end
  pending = {}
  if activity == "flythrough" then
    flythrough.tick(ctx, cmd)
    -- Back to holding once the flythrough machine is idle again (through, cancelled, or
    -- the estimate lost).
    if flythrough.state() ~= "idle" then busy = true elseif busy then activity, busy = "hold", false end
  elseif activity == "wall_follow" then
    wall_follow.tick(ctx, cmd)
    if wall_follow.done() then activity = "hold" end
  elseif activity == "land" then
    cmd:land()
  elseif activity == "goto" then
    cmd:line(goal, { speed = P.v_goto, heading = goal.yaw })
    if uavm.distance(ctx.pose, goal) < P.reach then activity = "hold" end
  else
    cmd:hover()
  end
end

return M
