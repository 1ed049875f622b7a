-- blocked_window.lua — Two open windows on the south facade of a 14 x 8 m hall; a cabinet
-- stands 0.8 m behind the nearer one, covering most of it: its passage is blocked, the
-- mission must give it up and enter through the other.
local t, h = 0.25, 3.2
local W, D = 14, 8
return {
  name = "blocked window",
  sun = true,
  ground = { z = 0 },
  bounds = { min = { -30, -30, -1 }, max = { 30, 30, 10 } },
  walls = {
    { center = { 0, -D/2, h/2 }, size = { W, t, h }, yaw = 0,
      openings = { { name = "blocked", offset = -3, z = 1.5, width = 1.8, height = 1.4, state = "open" },
                   { name = "free", offset = 4, z = 1.5, width = 1.8, height = 1.4, state = "open" } } },
    { center = { 0, D/2, h/2 }, size = { W, t, h }, yaw = math.pi },
    { center = { W/2, 0, h/2 }, size = { D - 2*t, t, h }, yaw = math.pi/2 },
    { center = { -W/2, 0, h/2 }, size = { D - 2*t, t, h }, yaw = -math.pi/2 },
  },
  ceilings = { { center = { 0, 0, h + 0.1 }, size = { W, D, 0.2 } } },
  -- the cabinet: 1.4 m wide, 0.5 m deep, 2 m high, its face 0.8 m behind the blocked window
  obstacles = { { center = { -3.2, -D/2 + t/2 + 0.8 + 0.25, 1.0 }, size = { 1.4, 0.5, 2.0 } } },
  start = { position = { -3, -11, 1.5 }, yaw = math.pi / 2 },
  apriori_windows = { { width = 1.8, height = 1.4, altitude = 1.5 } },
}
