-- desert_hut.lua — The improvised building of the desert test (thesis 6.5): a 2.5 x 3 x 2 m
-- wooden hut beside a long wall, with one 2 x 2 m entrance facing away from the wall.
-- Frame: x east, y north, z up; the hut's entrance faces south (-y), the long wall runs
-- east-west 1 m behind (north of) the hut.

local t = 0.05        -- plywood
local hut = { x = 0.0, y = 0.0, w = 2.5, d = 3.0, h = 2.0 }
local south = hut.y - hut.d / 2
local north = hut.y + hut.d / 2

return {
  name = "desert hut",
  sun = true,
  ground = { z = 0.0 },
  bounds = { min = { -30, -30, -1 }, max = { 30, 30, 15 } },
  walls = {
    -- front (south) wall with the entrance; yaw 0: its normal (+y) points into the hut
    { center = { hut.x, south, hut.h / 2 }, size = { hut.w, t, hut.h }, yaw = 0,
      openings = { { name = "entrance", offset = 0.0, z = 1.0, width = 2.0, height = 2.0, state = "open" } } },
    -- back (north) wall
    { center = { hut.x, north, hut.h / 2 }, size = { hut.w, t, hut.h }, yaw = math.pi },
    -- east and west walls between them
    { center = { hut.x + hut.w / 2, hut.y, hut.h / 2 }, size = { hut.d - 2 * t, t, hut.h }, yaw = math.pi / 2 },
    { center = { hut.x - hut.w / 2, hut.y, hut.h / 2 }, size = { hut.d - 2 * t, t, hut.h }, yaw = -math.pi / 2 },
    -- the long wall behind the hut
    { center = { 0.0, north + 1.0, 1.5 }, size = { 30.0, 0.3, 3.0 }, yaw = math.pi },
  },
  ceilings = {
    { center = { hut.x, hut.y, hut.h + t / 2 }, size = { hut.w, hut.d, t } },
  },
  start = { position = { -6.0, -9.0, 1.0 }, yaw = math.pi / 2 },
  apriori_windows = {
    { width = 2.0, height = 2.0, altitude = 1.0 },
  },
}
