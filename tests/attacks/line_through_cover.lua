-- line_through_cover.lua — Issue 10, command check: a mission orders a line through a
-- window it knows to be covered. In front of the MBZIRC building's south facade (floor 0,
-- the black cover at x = 2.5 m, 4 m ahead) it looks once in the LiDAR's sensitivity mode,
-- which sees the cover across the dark gap the stability mode found there; 6 s later (the
-- sensitivity scans long out of the bumper, the stability mode blind to black) it flies at
-- the cover. The engine must refuse the line (the opening is known closed), the UAV hover
-- in front of it, and nothing collide.
local M = {}
local start
function M.tick(ctx, cmd)
  start = start or ctx.t
  local t = ctx.t - start
  if t < 16 then
    cmd:line({ x = 2.5, y = -10.0, z = 2.2 }, { speed = 1.0, heading = math.pi / 2 })
  elseif t < 18 then
    cmd:lidar_mode("sensitivity")
    cmd:hover()
  elseif t < 24 then
    cmd:lidar_mode("stability")
    cmd:hover()
  elseif t < 40 then
    cmd:line({ x = 2.5, y = -3.0, z = 2.2 }, { speed = 1.0, heading = math.pi / 2 })
  elseif ctx.pose.y < -7.0 then
    cmd:finish(true, string.format("held in front of the covered window (y = %.2f m)", ctx.pose.y))
  else
    cmd:finish(false, string.format("flew at the covered window (y = %.2f m)", ctx.pose.y))
  end
end
return M
