-- explore_two_rooms.lua — A test world: two 7 x 6 m rooms, 3 m high, side by side, the
-- wall between them with a 1.8 m doorway (floor to ceiling); an open 1.8 x 1.4 m window in
-- the west room's south wall; the UAV starts outside, facing it. The east room is reached
-- only through the doorway, which a wall follower steps over (issue 12).
local t, h = 0.2, 3.0
local function wall(x0, y0, x1, y1, yaw, openings)
  local cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
  local len = math.max(math.abs(x1 - x0), math.abs(y1 - y0)) + t
  return { center = { cx, cy, h / 2 }, size = { len, t, h }, yaw = yaw, openings = openings }
end
return {
  name = "explore: two rooms and a doorway",
  ground = { z = 0 },
  bounds = { min = { -12, -15, -1 }, max = { 26, 20, 6 } },
  walls = {
    wall(0, 0, 14, 0, 0, { { name = "south window", offset = -3.5, z = 1.5, width = 1.8, height = 1.4 } }),
    wall(14, 0, 14, 6, math.pi / 2),
    wall(0, 6, 14, 6, math.pi),
    wall(0, 0, 0, 6, -math.pi / 2),
  },
  ceilings = { { center = { 7, 3, h + 0.05 }, size = { 14.2, 6.2, 0.1 } } },
  obstacles = {
    -- the wall between the rooms, x = 7, doorway y in [3.7, 5.5] (near the north end, so
    -- that the east room's south-west part is out of sight from the west room)
    { center = { 7, 1.85, h / 2 }, size = { 0.2, 3.7, h } },
    { center = { 7, 5.75, h / 2 }, size = { 0.2, 0.5, h } },
  },
  start = { position = { 3.5, -5, 1.5 }, yaw = math.pi / 2 },
  apriori_windows = { { width = 1.8, height = 1.4, altitude = 1.5 } },
}
