-- require_uavm.lua — The uavm module loads into stock lua5.4 and computes goals.
local uavm = require "uavm"
local w = { x = 10, y = 5, z = 2.5, yaw = 0, width = 2, height = 2 }
assert(uavm.window_side(w, { x = 4, y = 5, z = 2 }) == 1, "side")
local x, y, z, h = uavm.approach_goal(w, { x = 4, y = 5, z = 2 }, 2.0)
assert(math.abs(x - 8) < 1e-9 and math.abs(y - 5) < 1e-9 and math.abs(z - 2.5) < 1e-9 and math.abs(h) < 1e-9, "approach")
local ok, err = pcall(uavm.approach_goal, { x = 1 }, { x = 0, y = 0, z = 0 }, 1)
assert(not ok and err:find("bad argument #1 to '[%w.]*approach_goal' %(field 'y' must be a number%)"), "error message: " .. tostring(err))
print("uavm " .. uavm.version .. " ok")
