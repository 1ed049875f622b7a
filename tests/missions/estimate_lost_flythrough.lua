-- estimate_lost_flythrough.lua — The window estimate lost in the middle of a flythrough
-- (thesis 4.1.1): the LiDAR goes silent as the flythrough starts (sim.sensor_fault), the
-- estimator discards the estimate it can no longer correct, and the mission, not yet
-- through the window, escapes back to the hover point instead of flying on blind.
-- Slow through the window (0.15 m/s from 3 m in front) so that the estimate is lost
-- (n_lost_max steps, 10 s) well before the window plane (20 s) and the timeout (25 s).
-- Finishes with success only when that is what happened.
local flythrough = require "flythrough"

local M = {}
local phase, target, window = "search", nil, nil

function M.init(ctx)
  flythrough.init(ctx, { autostart = false, finish = false, hover_time = 1.0, d_front = 3.0, v_through = 0.15 })
end

local function live(ctx, id)
  for _, w in ipairs(ctx.windows) do if w.id == id then return true end end
  return false
end

function M.tick(ctx, cmd)
  if phase == "search" then
    if ctx.best and ctx.best.safe then
      target = ctx.best.id
      flythrough.request("fly_through", target)
      phase = "flying"
    else
      cmd:line({ x = -2.5, y = -12.0, z = 2.2 }, { speed = 1.0, heading = 1.5708 })
    end
    return
  end
  flythrough.tick(ctx, cmd)
  local s = flythrough.state()
  if phase == "flying" and s == "in_progress" then
    for _, w in ipairs(ctx.windows) do if w.id == target then window = { x = w.x, y = w.y, z = w.z, yaw = w.yaw, width = w.width, height = w.height } end end
    sim.sensor_fault("lidar", 60)
    cmd:log("lidar silenced in flythrough in progress")
    phase = "blind"
  elseif phase == "blind" and s == "escaping" then
    if live(ctx, target) then cmd:finish(false, "escaping while the estimate was still there (timeout?)") end
    phase = "escaping"
  elseif phase == "blind" and s ~= "in_progress" then
    cmd:finish(false, "in progress went to " .. s .. ", expected escaping")
  elseif phase == "escaping" and s ~= "escaping" then
    -- Back at the hover point (then idle: the estimate is gone), not through the window.
    local hx, hy, hz = uavm.approach_goal(window, ctx.pose, 3.0)
    local d = uavm.distance(ctx.pose, { x = hx, y = hy, z = hz })
    if flythrough.last_passed() then cmd:finish(false, "passed the window blind") end
    if d > 0.4 then cmd:finish(false, string.format("escaped to %.2f m from the hover point", d)) end
    cmd:finish(true, string.format("estimate lost in progress: escaped to %.2f m from the hover point", d))
  end
  if ctx.t > 150 then cmd:finish(false, "no outcome in 150 s (state " .. s .. ", phase " .. phase .. ")") end
end

M.test = { world = "../../examples/worlds/mbzirc_building.lua", time_limit = 160, expect = { success = true } }

return M
