-- explore_column_hall.lua — A test world: a 14 x 9 m hall, 3 m high, with a free-standing
-- 0.5 m column in its middle and a cupboard by the north wall, an open 1.8 x 1.4 m window
-- in the south wall; the UAV starts outside, facing it. A wall follower that takes the
-- column for a wall circles it (issue 12).
local t, h, lx, ly = 0.2, 3.0, 14.0, 9.0
local function wall(x0, y0, x1, y1, yaw, openings)
  local cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
  local len = math.max(math.abs(x1 - x0), math.abs(y1 - y0)) + t
  return { center = { cx, cy, h / 2 }, size = { len, t, h }, yaw = yaw, openings = openings }
end
return {
  name = "explore: hall with a column",
  ground = { z = 0 },
  bounds = { min = { -12, -15, -1 }, max = { 26, 22, 6 } },
  walls = {
    wall(0, 0, lx, 0, 0, { { name = "south window", offset = -3.0, z = 1.5, width = 1.8, height = 1.4 } }),
    wall(lx, 0, lx, ly, math.pi / 2),
    wall(0, ly, lx, ly, math.pi),
    wall(0, 0, 0, ly, -math.pi / 2),
  },
  ceilings = { { center = { lx / 2, ly / 2, h + 0.05 }, size = { lx + 0.2, ly + 0.2, 0.1 } } },
  obstacles = {
    { center = { 7.0, 4.5, h / 2 }, size = { 0.5, 0.5, h } },            -- the column
    { center = { 10.0, ly - 0.4, 0.9 }, size = { 1.6, 0.6, 1.8 } },      -- a cupboard
  },
  start = { position = { 4, -5, 1.5 }, yaw = math.pi / 2 },
  apriori_windows = { { width = 1.8, height = 1.4, altitude = 1.5 } },
}
