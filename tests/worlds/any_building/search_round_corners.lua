-- search_round_corners.lua — A 16 x 10 m one-storey building whose only open window is on
-- the north facade; the start is south of it: the search must round two corners.
local t, h = 0.3, 3.5
local W, D = 16, 10
local walls = {
  { center = { 0, -D/2, h/2 }, size = { W, t, h }, yaw = 0,
    openings = { { offset = -4, z = 1.6, width = 1.2, height = 1.2, state = "closed" },
                 { offset = 4, z = 1.6, width = 1.2, height = 1.2, state = "covered" } } },
  { center = { 0, D/2, h/2 }, size = { W, t, h }, yaw = math.pi,
    openings = { { name = "open north", offset = 2, z = 1.6, width = 1.8, height = 1.6, state = "open" } } },
  { center = { W/2, 0, h/2 }, size = { D - 2*t, t, h }, yaw = math.pi/2 },
  { center = { -W/2, 0, h/2 }, size = { D - 2*t, t, h }, yaw = -math.pi/2 },
}
return {
  name = "back window",
  sun = true,
  ground = { z = 0 },
  bounds = { min = { -40, -40, -1 }, max = { 40, 40, 12 } },
  walls = walls,
  ceilings = { { center = { 0, 0, h + 0.1 }, size = { W, D, 0.2 } } },
  start = { position = { -3, -14, 1.6 }, yaw = math.pi / 2 },
  apriori_windows = { { width = 1.8, height = 1.6, altitude = 1.6 }, { width = 1.2, height = 1.2, altitude = 1.6 } },
}
