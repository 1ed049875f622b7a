-- mbzirc_building.lua — The MBZIRC 2020 fire challenge arena (thesis 6.6): a 50 x 60 m
-- arena with a three-storey building about 16 m high. Floors span 0-4.8, 5.0-9.8 and
-- 10.0-14.8 m; every floor has 2 x 2 m windows, one open per floor and the rest closed
-- by black covers (invisible to the LiDAR's outdoor mode); the second floor is full of
-- smoke; cupboards stand by the inner walls.
-- Frame: x east, y north, z up; the building (20 x 12 m) is centred at the origin and
-- the UAV starts south of it, facing north.

local t = 0.3
local lx, ly = 20.0, 12.0          -- outer footprint
local height = 16.0
local floors = { 0.0, 5.0, 10.0 }  -- floor bases; slabs 0.2 m below the next base
local win_z = 2.2                  -- window centre above each floor base
local xs = { -7.5, -2.5, 2.5, 7.5 }  -- window positions along the long walls

-- The open window of each floor: on the south facade.
local open = { [1] = 2, [2] = 3, [3] = 1 }   -- floor -> index into xs

local function openings_long(facade)
  local list = {}
  for f, base in ipairs(floors) do
    for i, x in ipairs(xs) do
      local state = "covered"
      if facade == "south" and open[f] == i then state = "open" end
      -- The south wall's length axis points east, the north wall's west.
      local offset = facade == "south" and x or -x
      list[#list + 1] = { name = string.format("%s floor %d window %d", facade, f - 1, i),
                          offset = offset, z = base + win_z, width = 2.0, height = 2.0, state = state }
    end
  end
  return list
end

local function openings_short(facade)
  local list = {}
  for f, base in ipairs(floors) do
    for _, y in ipairs({ -2.5, 2.5 }) do
      list[#list + 1] = { name = string.format("%s floor %d window %+.1f", facade, f - 1, y),
                          offset = y, z = base + win_z, width = 2.0, height = 2.0, state = "covered" }
    end
  end
  return list
end

local slabs = {}
for f = 2, #floors do
  slabs[#slabs + 1] = { center = { 0, 0, floors[f] - 0.1 }, size = { lx - 2 * t, ly - 2 * t, 0.2 } }
end

local roof = { { center = { 0, 0, 14.9 }, size = { lx - 2 * t, ly - 2 * t, 0.2 } } }

-- Cupboards along the inner side of the north wall on every floor, and some by the
-- east and west walls.
local obstacles = {}
for f, base in ipairs(floors) do
  for _, x in ipairs({ -6.0, 0.0, 6.0 }) do
    obstacles[#obstacles + 1] = { center = { x, ly / 2 - t - 0.35, base + 0.9 }, size = { 1.2, 0.6, 1.8 } }
  end
  obstacles[#obstacles + 1] = { center = { lx / 2 - t - 0.3, -3.5, base + 0.5 }, size = { 0.6, 1.0, 1.0 }, surface = "dark" }
  obstacles[#obstacles + 1] = { center = { -lx / 2 + t + 0.3, 3.5, base + 0.5 }, size = { 0.6, 1.0, 1.0 } }
end

return {
  name = "MBZIRC 2020 fire challenge arena",
  sun = true,
  ground = { z = 0.0 },
  bounds = { min = { -25, -30, -1 }, max = { 25, 30, 20 } },
  walls = {
    { center = { 0, -ly / 2 + t / 2, height / 2 }, size = { lx, t, height }, yaw = 0, openings = openings_long("south") },
    { center = { 0, ly / 2 - t / 2, height / 2 }, size = { lx, t, height }, yaw = math.pi, openings = openings_long("north") },
    { center = { lx / 2 - t / 2, 0, height / 2 }, size = { ly - 2 * t, t, height }, yaw = math.pi / 2,
      openings = openings_short("east") },
    { center = { -lx / 2 + t / 2, 0, height / 2 }, size = { ly - 2 * t, t, height }, yaw = -math.pi / 2,
      openings = openings_short("west") },
  },
  floors = slabs,
  ceilings = roof,
  obstacles = obstacles,
  smoke = {
    { center = { 0, 0, 12.4 }, size = { lx - 2 * t, ly - 2 * t, 4.8 }, density = 0.8 },
  },
  start = { position = { -2.5, -20.0, 2.2 }, yaw = math.pi / 2 },
  apriori_windows = {
    { width = 2.0, height = 2.0, altitude = floors[1] + win_z },
    { width = 2.0, height = 2.0, altitude = floors[2] + win_z },
    { width = 2.0, height = 2.0, altitude = floors[3] + win_z },
  },
}
