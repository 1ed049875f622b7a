-- fly_into_wall.lua — A mission with a bug: it flies straight at the room's west wall at
-- 1 m/s. The engine's bumper must cut its trajectory short before the wall (no
-- collision, the UAV holds there); with --no-bumper the simulator records the crash.
local M = {}
function M.tick(ctx, cmd)
  if ctx.t > 12 then cmd:finish(true, "flew at the wall for 12 s"); return end
  cmd:line({ x = -6.0, y = ctx.pose.y, z = 1.2 }, { speed = 1.0, heading = math.pi })
end
return M
