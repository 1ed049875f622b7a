-- patrol_facade.lua — Back and forth along the MBZIRC building's south facade, 6 m off it,
-- for as long as it is let fly: LiDAR detections and estimates all the way. For measuring
-- long reports (docs/performance.md: a one-hour report).
local M = {}
local ends = { { x = -8, y = -12, z = 2.2 }, { x = 8, y = -12, z = 2.2 } }
local leg = 1
function M.tick(ctx, cmd)
  local goal = ends[leg]
  cmd:line(goal, { speed = 1.0, heading = math.pi / 2 })
  if uavm.distance(ctx.pose, goal) < 0.3 then leg = 3 - leg end
end
function M.state() return leg == 1 and "west" or "east" end
return M
