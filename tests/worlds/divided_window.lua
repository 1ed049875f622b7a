-- divided_window.lua — A test world (issue 11): a one-storey 12 x 6 m building, 3 m high,
-- whose south facade has a divided window — a double casement, two 1.0 m sashes either
-- side of a 0.1 m mullion, 2.1 m jamb to jamb — nearest the start, and a proper 2 x 1.5 m
-- window 5.5 m east of it. The divided window matches the a-priori width (2.0 m within
-- the detector's 0.25 m) but neither sash is passable for the 0.8 m UAV with the
-- bumper's margin: the mission must take the proper one, without touching the mullion.
-- divided_window_only.lua is this file with `only_divided = true`: the proper window closed.
local only_divided = false  -- divided_window_only.lua: the same with true
local t, lx, ly, h = 0.2, 12.0, 6.0, 3.0
local win_z, win_h = 1.5, 1.5
local divided_at, proper_at = -2.75, 2.75   -- offsets along the south wall (east positive)

local south_openings = {
  { name = "divided window west sash", offset = divided_at - 0.55, z = win_z, width = 1.0, height = win_h },
  { name = "divided window east sash", offset = divided_at + 0.55, z = win_z, width = 1.0, height = win_h },
  { name = "proper window", offset = proper_at, z = win_z, width = 2.0, height = win_h,
    state = only_divided and "closed" or "open" },
}

return {
  name = only_divided and "divided window only" or "divided window beside a proper one",
  ground = { z = 0 },
  bounds = { min = { -20, -25, -1 }, max = { 20, 15, 8 } },
  walls = {
    { center = { 0, -ly / 2 - t / 2, h / 2 }, size = { lx + 2 * t, t, h }, yaw = 0, openings = south_openings },
    { center = { 0, ly / 2 + t / 2, h / 2 }, size = { lx + 2 * t, t, h }, yaw = math.pi },
    { center = { lx / 2 + t / 2, 0, h / 2 }, size = { ly, t, h }, yaw = math.pi / 2 },
    { center = { -lx / 2 - t / 2, 0, h / 2 }, size = { ly, t, h }, yaw = -math.pi / 2 },
  },
  ceilings = { { center = { 0, 0, h + 0.05 }, size = { lx + 2 * t, ly + 2 * t, 0.1 } } },
  start = { position = { divided_at, -12.0, win_z }, yaw = math.pi / 2 },
  apriori_windows = { { width = 2.0, height = win_h, altitude = win_z } },
}
