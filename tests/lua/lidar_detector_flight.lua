-- lidar_detector_flight.lua — uavm.LidarDetector:detect with the flight's arguments, from
-- stock lua5.4: a facade with a gap that returns nothing (A, a black cover or a window onto
-- smoke) and an open window (B); the mode, the inside flag and verified-open gaps change
-- what is a window as they do in flight (tests/bindings/lua_detector_flight_test.cc
-- compares the same against the engine pipeline).
local uavm = require "uavm"

local function check(cond, what) if not cond then error(what, 2) end end

-- A wall along y = 5 (x in [-6, 6]); A at x in [-4.5, -2.5] without returns, B at
-- x in [1, 3] open onto a room to y = 9; seen from the origin, 1067 beams.
local n = 1067
local inc = 2 * math.pi / n
local ranges = {}
for i = 1, n do
  local a = -math.pi + (i - 1) * inc
  local c, s = math.cos(a), math.sin(a)
  local r = math.huge
  if s > 1e-6 then
    local x = 5 * c / s
    if x >= -6 and x <= 6 then
      if x >= 1 and x <= 3 then r = 9 / s elseif x >= -4.5 and x <= -2.5 then r = math.huge else r = 5 / s end
    end
  end
  ranges[i] = r
end
local scan = uavm.Scan { ranges = ranges, angle_min = -math.pi, angle_increment = inc }
local det = uavm.LidarDetector { apriori = { { width = 2.0, height = 1.5, altitude = 2.0 } } }
local pose = { x = 0, y = 0, z = 2.0, yaw = 0 }

local function has(list, x) for _, d in ipairs(list) do if math.abs(d.x - x) < 0.15 then return true end end return false end

-- Outside, stability mode (the default): A is a dark gap, B a window.
local out = assert(det:detect(scan, pose))
check(#out == 1 and has(out, 2), "outside: only B, got " .. #out)
local gaps = det:dark_gaps()
check(#gaps == 1 and has(gaps, -3.5), "A is a dark gap, got " .. #gaps)
-- Outside, a sensitivity scan counts as blind to black too (as in flight).
out = assert(det:detect(scan, pose, { mode = "sensitivity" }))
check(#out == 1 and has(out, 2), "outside sensitivity: only B")
-- Inside, in the sensitivity mode: no return within black_range is empty space.
out = assert(det:detect(scan, pose, { inside = true, mode = "sensitivity" }))
check(#out == 2 and has(out, -3.5) and has(out, 2), "inside sensitivity: A and B, got " .. #out)
-- Verified open at A's centre: A is a window for the stability scan.
out = assert(det:detect(scan, pose, { mode = "stability", verified_open = { { x = gaps[1].x, y = gaps[1].y, z = 2.0 } } }))
check(#out == 2 and has(out, -3.5), "verified open: A and B, got " .. #out)
-- Bad fields: the caller's line, the field.
local ok, err = pcall(function() return det:detect(scan, pose, { mode = "indoor" }) end)
check(not ok and err:find('lidar_detector_flight.lua:%d+: bad argument #3 to \'detect\' %(opts.mode: expected "sensitivity" or "stability", got indoor%)'), err)
ok, err = pcall(det.detect, det, scan, pose, { verified_open = { { x = 1, y = "2", z = 3 } } })
check(not ok and err:find("opts.verified_open%[1%].y: expected a finite number"), err)
print("lidar detector flight ok")
