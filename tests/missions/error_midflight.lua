-- error_midflight.lua — A mission that raises an error every tick after 3 s: the engine
-- must hover in the same tick, keep ticking, and keep the UAV out of trouble.
local M = {}
function M.tick(ctx, cmd)
  if ctx.t > 3.0 then
    local broken = nil
    return broken.field  -- attempt to index a nil value
  end
  cmd:line({ x = ctx.pose.x, y = ctx.pose.y + 5.0, z = ctx.pose.z }, { speed = 1.0 })
end
return M
