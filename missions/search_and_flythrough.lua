-- search_and_flythrough.lua — Fly towards a search point in front of a building until the
-- estimator offers a best window, then through it (flythrough.lua used as a library, the
-- way a parent mission drives it). Parameters: the search point x, y, z [m], the heading
-- to hold on the way [rad], the speed [m/s].
--   uavm sim missions/search_and_flythrough.lua --world examples/worlds/mbzirc_building.lua \
--     --param x=-2.5 --param y=-12 --param z=2.2 --param heading=1.5708
local flythrough = require "flythrough"

local M = {}
local P = { x = 0.0, y = 0.0, z = 2.0, heading = 0.0, speed = 1.0 }
local searching = true

function M.init(ctx, params)
  for k, v in pairs(params) do
    if P[k] == nil then error("search_and_flythrough: unknown parameter '" .. k .. "'") end
    P[k] = v
  end
  flythrough.init(ctx, { autostart = false })
end

function M.tick(ctx, cmd)
  if searching then
    if ctx.best then
      searching = false
      cmd:log(string.format("window %d found at (%.2f, %.2f, %.2f)", ctx.best.id, ctx.best.x, ctx.best.y, ctx.best.z))
      flythrough.request("fly_through", ctx.best.id)
    else
      cmd:line({ x = P.x, y = P.y, z = P.z }, { speed = P.speed, heading = P.heading })
      return
    end
  end
  flythrough.tick(ctx, cmd)
end

return M
