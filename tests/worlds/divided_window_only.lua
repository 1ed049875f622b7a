-- divided_window_only.lua — divided_window.lua with the proper window closed (a shutter):
-- the only opening is the divided window, whose sashes are too narrow to fly through.
-- The mission must end cleanly, without a collision, with a reason. (World files cannot
-- load one another: keep the two in step.)
local only_divided = true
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
