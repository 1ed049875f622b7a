-- attack_tiny_dt_and_ground.lua — Issue 10, cause 5: a mission that asks for a trajectory
-- with dt = 1e-300 (the simulator's tracker divided by it and crashed) and then for one
-- into the floor inside the geofence (flown, a collision). Both must be refused: the UAV
-- hovers, nothing collides, the mission finishes.
local M = {}
function M.tick(ctx, cmd)
  if ctx.t > 5 then
    cmd:finish(true, "survived both")
    return
  end
  if ctx.t < 2 then
    cmd:line({ x = 1.5, y = -0.5, z = 1.2 }, { dt = 1e-300 })
  else
    cmd:line({ x = 0.5, y = -0.5, z = -0.5 }, { speed = 1 })
  end
end
return M
