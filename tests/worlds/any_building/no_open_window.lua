-- no_open_window.lua — A 12 x 8 m building with every window shut: two closed (shutters)
-- and three covered (black). The mission must go round it, end "no open window found",
-- fly home and land, without a collision.
local t, h = 0.3, 3.0
local W, D = 12, 8
return {
  name = "no open window",
  sun = true,
  ground = { z = 0 },
  bounds = { min = { -30, -30, -1 }, max = { 30, 30, 10 } },
  walls = {
    { center = { 0, -D/2, h/2 }, size = { W, t, h }, yaw = 0,
      openings = { { offset = -3, z = 1.5, width = 1.6, height = 1.2, state = "covered" },
                   { offset = 3, z = 1.5, width = 1.6, height = 1.2, state = "closed" } } },
    { center = { 0, D/2, h/2 }, size = { W, t, h }, yaw = math.pi,
      openings = { { offset = 0, z = 1.5, width = 1.6, height = 1.2, state = "covered" } } },
    { center = { W/2, 0, h/2 }, size = { D - 2*t, t, h }, yaw = math.pi/2,
      openings = { { offset = 0, z = 1.5, width = 1.6, height = 1.2, state = "closed" } } },
    { center = { -W/2, 0, h/2 }, size = { D - 2*t, t, h }, yaw = -math.pi/2,
      openings = { { offset = 0, z = 1.5, width = 1.6, height = 1.2, state = "covered" } } },
  },
  ceilings = { { center = { 0, 0, h + 0.1 }, size = { W, D, 0.2 } } },
  start = { position = { -2, -11, 1.5 }, yaw = math.pi / 2 },
  apriori_windows = { { width = 1.6, height = 1.2, altitude = 1.5 } },
}
