-- land_test.lua — uavm test: cmd:land brings the UAV down to just above the ground and
-- holds it there, without touching it (no collision).
local M = {}
function M.tick(ctx, cmd)
  if ctx.t < 25 then cmd:land(); return end
  if sim then
    local z = sim.truth().z
    if z > 0.5 then cmd:finish(false, string.format("still at %.2f m", z)); return end
    if z < 0.25 then cmd:finish(false, string.format("down to %.2f m: too low", z)); return end
    cmd:finish(true, string.format("landed: held at %.2f m", z))
  end
end
M.test = { world = "../../examples/worlds/desert_hut.lua", time_limit = 40, expect = { success = true } }
return M
