-- room.lua — A test world: one closed 8 x 6 m room, 2.5 m high, with an open window in
-- its east wall and a cupboard against the north wall; the UAV starts inside.
local t, lx, ly, h = 0.2, 8.0, 6.0, 2.5
return {
  name = "test room",
  ground = { z = 0 },
  bounds = { min = { -10, -10, -1 }, max = { 10, 10, 5 } },
  walls = {
    { center = { 0, -ly / 2 - t / 2, h / 2 }, size = { lx + 2 * t, t, h }, yaw = 0 },
    { center = { 0, ly / 2 + t / 2, h / 2 }, size = { lx + 2 * t, t, h }, yaw = math.pi },
    { center = { lx / 2 + t / 2, 0, h / 2 }, size = { ly, t, h }, yaw = math.pi / 2,
      openings = { { name = "east window", offset = 1.0, z = 1.3, width = 1.5, height = 1.0 } } },
    { center = { -lx / 2 - t / 2, 0, h / 2 }, size = { ly, t, h }, yaw = -math.pi / 2 },
  },
  ceilings = { { center = { 0, 0, h + 0.05 }, size = { lx + 2 * t, ly + 2 * t, 0.1 } } },
  obstacles = { { center = { -1.0, ly / 2 - 0.3, 0.9 }, size = { 1.5, 0.6, 1.8 } } },
  start = { position = { 0.5, -0.5, 1.2 }, yaw = 0.3 },
}
