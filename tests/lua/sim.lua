-- sim.lua — uavm.Sim from stock lua5.4: a flythrough flown tick by tick, scored against
-- the world's truth; bad options refused with the reason.
local uavm = require "uavm"
local src = arg[1] or "."
local function check(cond, what) if not cond then error(what, 2) end end

local sim = uavm.Sim { world = src .. "/examples/worlds/mbzirc_building.lua",
                       mission = src .. "/missions/search_and_flythrough.lua", seed = 2, time_limit = 200,
                       params = { x = -2.5, y = -12, z = 2.2, heading = 1.5708 } }
check(tostring(sim):find("uavm.Sim%("), tostring(sim))
local ticks, closest = 0, math.huge
while sim:tick() do
  ticks = ticks + 1
  if ticks == 50 then check(math.abs(sim:time() - 1.0) < 1e-9, "50 ticks are 1 s, got " .. sim:time()) end
end
check(sim:done(), "done")
local s = sim:summary()
check(s.success and s.collisions == 0, "flythrough succeeded: " .. s.message)
check(#s.window_errors >= 1 and s.window_errors[1].position_m < 0.1, "window estimate within 10 cm")
local open = 0
for _, w in ipairs(sim:windows()) do if w.state == "open" then open = open + 1 end end
check(open >= 1, "the world has open windows")
check(#sim:estimates() >= 1, "estimates")
local t = sim:truth()
check(type(t.x) == "number" and type(t.yaw) == "number", "truth pose")

local ok, err = pcall(uavm.Sim, { world = src .. "/examples/worlds/mbzirc_building.lua", mission = "m.lua", sed = 1 })
check(not ok and err:find("unknown option 'sed'"), err)
ok, err = pcall(uavm.Sim, { world = src .. "/no/such/world.lua", mission = src .. "/missions/flythrough.lua" })
check(not ok and err:find("no/such/world.lua"), err)
print(string.format("sim ok: %d ticks, %.1f s, %.0fx real time", ticks, s.sim_time_s, s.real_time_factor))
