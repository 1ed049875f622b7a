-- explore_l_room.lua — A test world: one L-shaped room (12 x 5 m and 5 x 12 m wings, 3 m
-- high) with an open 1.8 x 1.4 m window in its south wall; the UAV starts outside, facing
-- it. The convex corner at (5, 5) is where a wall follower loses its wall (issue 12).
local t, h = 0.2, 3.0
local function wall(x0, y0, x1, y1, yaw, openings)
  local cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
  local len = math.max(math.abs(x1 - x0), math.abs(y1 - y0)) + t
  return { center = { cx, cy, h / 2 }, size = { len, t, h }, yaw = yaw, openings = openings }
end
return {
  name = "explore: L-shaped room",
  ground = { z = 0 },
  bounds = { min = { -12, -15, -1 }, max = { 25, 25, 6 } },
  walls = {
    wall(0, 0, 12, 0, 0, { { name = "south window", offset = 3.0, z = 1.5, width = 1.8, height = 1.4 } }),
    wall(12, 0, 12, 5, math.pi / 2),
    wall(5, 5, 12, 5, math.pi),
    wall(5, 5, 5, 12, math.pi / 2),
    wall(0, 12, 5, 12, math.pi),
    wall(0, 0, 0, 12, -math.pi / 2),
  },
  ceilings = {
    { center = { 6, 2.5, h + 0.05 }, size = { 12.2, 5.2, 0.1 } },
    { center = { 2.5, 8.5, h + 0.05 }, size = { 5.2, 7.0, 0.1 } },
  },
  start = { position = { 9, -5, 1.5 }, yaw = math.pi / 2 },
  apriori_windows = { { width = 1.8, height = 1.4, altitude = 1.5 } },
}
