-- engine_objects.lua — The engine's objects from stock lua5.4: a scan of a facade with a
-- 2 m window, the LiDAR detector (Alg. 4) finding it, the estimator converging on it, the
-- altitude filter and lines; argument errors read like Lua's own.
local uavm = require "uavm"

local function check(cond, what) if not cond then error(what, 2) end end
local function near(a, b, tol) return math.abs(a - b) <= tol end

-- A wall along y = 5 from x = -6 to 6 with an opening from x = -1 to 1 (a room behind
-- it to y = 9), seen from the origin: 1067 beams over the full circle.
local n = 1067
local inc = 2 * math.pi / n
local ranges = {}
for i = 1, n do
  local a = -math.pi + (i - 1) * inc
  local c, s = math.cos(a), math.sin(a)
  local r = math.huge
  if s > 1e-6 then
    local x = 5 * c / s            -- where the beam meets y = 5
    if x >= -6 and x <= 6 then
      if x < -1 or x > 1 then r = 5 / s else r = 9 / s end  -- wall, or the room's back wall
    end
  end
  ranges[i] = r
end
local scan = uavm.Scan { ranges = ranges, angle_min = -math.pi, angle_increment = inc }
check(#scan == n and scan:size() == n, "scan size")
local r, b = scan:nearest()
-- The nearest wall beam is beside the opening (straight ahead looks through it).
check(near(r, math.sqrt(26), 0.01) and near(math.abs(b - math.pi / 2), math.atan(1, 5), 2 * inc), "nearest return beside the opening: " .. tostring(r) .. " " .. tostring(b))
check(tostring(scan):find("uavm.Scan%(1067 beams"), tostring(scan))

local apriori = { { width = 2.0, height = 1.5, altitude = 2.0 } }
local detector = uavm.LidarDetector { apriori = apriori }
local pose = { x = 0, y = 0, z = 2.0, yaw = 0 }
local dets = assert(detector:detect(scan, pose))
check(#dets == 1, "one window detected, got " .. #dets)
local d = dets[1]
check(near(d.x, 0, 0.05) and near(d.y, 5, 0.05) and near(d.width, 2, 0.06), string.format("detection %.3f %.3f w %.3f", d.x, d.y, d.width))
check(d.apriori == 1, "matched a-priori window 1")
check(detector:candidates() >= 2, "edge candidates")

local est = uavm.WindowEstimator { mode = "lidar+apriori", apriori = apriori }
for k = 1, 40 do
  est:add(detector:detect(scan, pose))
  est:step(pose, k * 0.05)
end
local e = est:estimates()
check(#e == 1, "one estimate")
check(near(e[1].x, 0, 0.03) and near(e[1].y, 5, 0.03) and near(e[1].z, 2.0, 1e-6), "estimate position")
check(e[1].safe, "estimate safe after k_safe steps")
check(est:best() and est:best().id == e[1].id, "best estimate")

local alt = uavm.AltitudeFilter {}
local out
for _ = 1, 20 do out = alt:update(1.5, 3.0) end
check(near(out, 1.5, 1e-9), "altitude " .. tostring(out))
for _ = 1, 5 do out = alt:update(0.9, 3.0) end  -- a 0.6 m step below: an edge, not a climb
check(near(out, 1.5, 0.05), "altitude over an edge " .. tostring(out))

local line = uavm.line({ x = 0, y = 0, z = 1, yaw = 0 }, { x = 1, y = 0, z = 1 }, { speed = 0.5 })
check(line.dt == 0.2 and #line == 10, "line of 10 points 0.1 m apart, got " .. #line)
check(near(line[#line].x, 1, 1e-12), "line ends at the goal")

-- Errors name the argument and the option.
local ok, err = pcall(uavm.LidarDetector, { d_thr_sef = 0.3, w_toll = 0.2 })
check(not ok and err:find("bad argument #1 to '[%w.]*LidarDetector' %(unknown option 'w_toll'"), err)
ok, err = pcall(uavm.WindowEstimator, { mode = "sonar" })
check(not ok and err:find("option 'mode' must be"), err)
ok, err = pcall(detector.detect, detector, "not a scan", pose)
check(not ok and err:find("bad argument #2 to '[^']*' %(uavm.Scan expected, got string%)"), err)
ok, err = pcall(uavm.Scan, { ranges = { 1, "x" }, angle_min = 0, angle_increment = 0.1 })
check(not ok and err:find("ranges%[2%] must be a number"), err)
print("engine objects ok")
