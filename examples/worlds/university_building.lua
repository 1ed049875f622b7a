-- university_building.lua — The small experimental building of thesis 6.1-6.4: two floors
-- of 4 x 4 m rooms, about 2.3 m high, with 1.85 m wide and 1 m high windows. Two windows
-- are open on the first floor (south and east), the ground floor's south window is open
-- onto a smoke-filled room, the others are closed.
-- Frame: x east, y north, z up; the building is centred at the origin.

local t = 0.1           -- wooden walls
local inner = 4.0       -- room size
local half = inner / 2 + t / 2   -- wall centre lines
local storey = 2.3
local slab = 0.1
local ground_floor = 0.0
local first_floor = storey + slab          -- 2.4
local roof = first_floor + storey          -- 4.7
local sill = 0.8                            -- window sill above each floor

local function z_window(floor) return floor + sill + 0.5 end

local function window(name, offset, floor, state)
  return { name = name, offset = offset, z = z_window(floor), width = 1.85, height = 1.0, state = state }
end

return {
  name = "university experimental building",
  sun = true,
  ground = { z = 0.0 },
  bounds = { min = { -25, -25, -1 }, max = { 25, 25, 15 } },
  walls = {
    -- south (normal +y, into the building)
    { center = { 0, -half, roof / 2 }, size = { inner + 2 * t, t, roof }, yaw = 0,
      openings = { window("south ground", 0.0, ground_floor, "open"), window("south first", 0.0, first_floor, "open") } },
    -- north
    { center = { 0, half, roof / 2 }, size = { inner + 2 * t, t, roof }, yaw = math.pi,
      openings = { window("north ground", 0.0, ground_floor, "closed"), window("north first", 0.0, first_floor, "closed") } },
    -- east (normal -x)
    { center = { half, 0, roof / 2 }, size = { inner, t, roof }, yaw = math.pi / 2,
      openings = { window("east ground", 0.0, ground_floor, "closed"), window("east first", 0.0, first_floor, "open") } },
    -- west (normal +x)
    { center = { -half, 0, roof / 2 }, size = { inner, t, roof }, yaw = -math.pi / 2,
      openings = { window("west ground", 0.0, ground_floor, "closed"), window("west first", 0.0, first_floor, "closed") } },
  },
  floors = {
    { center = { 0, 0, first_floor - slab / 2 }, size = { inner, inner, slab } },
  },
  ceilings = {
    { center = { 0, 0, roof + slab / 2 }, size = { inner + 2 * t, inner + 2 * t, slab } },
  },
  obstacles = {
    -- a table and a cupboard by the walls of the first floor
    { center = { 1.4, 1.6, first_floor + 0.4 }, size = { 1.0, 0.6, 0.8 }, surface = "dark" },
    { center = { -1.7, -1.0, first_floor + 0.9 }, size = { 0.5, 1.2, 1.8 } },
  },
  smoke = {
    { center = { 0, 0, storey / 2 }, size = { inner, inner, storey }, density = 1.0 },
  },
  start = { position = { 0.0, -9.0, 1.0 }, yaw = math.pi / 2 },
  apriori_windows = {
    { width = 1.85, height = 1.0, altitude = z_window(ground_floor) },
    { width = 1.85, height = 1.0, altitude = z_window(first_floor) },
  },
}
