-- smoke_outside.lua — A small one-room building whose only open window is behind a smoke
-- plume outside (issue 12, the generated class `smoke`): the plume, 3.2 m wide and from
-- 0.45 m to 4.6 m out, hides the window and the walls beside it from the LiDAR's outdoor
-- mode (a return survives it with ~exp(-1.5 x 0.6/m x 4 m) = 3 %), so the outdoor mode
-- never sees a gap of the window's width. A black cover beside the plume is the dark gap
-- a cover makes. The start is on the far side: the search goes round to the plume. The
-- sun is off: the indoor mode, which sees through the smoke, sees the facade too.
local t, h = 0.3, 3.2
local W, D = 8, 5
return {
  name = "smoke outside",
  sun = false,
  ground = { z = 0 },
  bounds = { min = { -25, -25, -1 }, max = { 25, 25, 9 } },
  walls = {
    { center = { 0, -D/2, h/2 }, size = { W, t, h }, yaw = 0,
      openings = { { name = "open behind smoke", offset = 0.5, z = 1.6, width = 2.0, height = 1.2, state = "open" },
                   { name = "cover", offset = -2.6, z = 1.6, width = 1.2, height = 1.2, state = "covered" } } },
    { center = { 0, D/2, h/2 }, size = { W, t, h }, yaw = math.pi },
    { center = { W/2, 0, h/2 }, size = { D - 2*t, t, h }, yaw = math.pi/2 },
    { center = { -W/2, 0, h/2 }, size = { D - 2*t, t, h }, yaw = -math.pi/2 },
  },
  ceilings = { { center = { 0, 0, h + 0.1 }, size = { W, D, 0.2 } } },
  smoke = { { center = { 0.3, -D/2 - t/2 - 0.45 - 2.075, h/2 }, size = { 3.2, 4.15, h }, density = 0.6 } },
  start = { position = { -1, 8.5, 1.3 }, yaw = -math.pi / 2 },
  apriori_windows = { { width = 2.0, height = 1.2, altitude = 1.6 }, { width = 1.2, height = 1.2, altitude = 1.6 } },
}
