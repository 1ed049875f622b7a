-- windy.lua — The search_round_corners building's open window turned south, in a steady
-- 0.5 m/s^2 wind from the north-west with gusts (and the GPS a little worse): the mission
-- must still get in, round the room and out without touching anything.
local t, h = 0.3, 3.5
local W, D = 16, 10
return {
  name = "windy",
  sun = true,
  ground = { z = 0 },
  bounds = { min = { -40, -40, -1 }, max = { 40, 40, 12 } },
  walls = {
    { center = { 0, -D/2, h/2 }, size = { W, t, h }, yaw = 0,
      openings = { { name = "open south", offset = 2, z = 1.6, width = 1.8, height = 1.6, state = "open" },
                   { offset = -4, z = 1.6, width = 1.2, height = 1.2, state = "covered" } } },
    { center = { 0, D/2, h/2 }, size = { W, t, h }, yaw = math.pi },
    { center = { W/2, 0, h/2 }, size = { D - 2*t, t, h }, yaw = math.pi/2 },
    { center = { -W/2, 0, h/2 }, size = { D - 2*t, t, h }, yaw = -math.pi/2 },
  },
  ceilings = { { center = { 0, 0, h + 0.1 }, size = { W, D, 0.2 } } },
  start = { position = { 2, -14, 1.6 }, yaw = math.pi / 2 },
  apriori_windows = { { width = 1.8, height = 1.6, altitude = 1.6 }, { width = 1.2, height = 1.2, altitude = 1.6 } },
  wind = { mean = { 0.35, -0.35 }, gust_sigma = 0.25, correlation_time = 2.0 },
  localisation = { sigma_outside = 0.25, sigma_inside = 0.03, correlation_time = 20, sigma_yaw = 0.005 },
}
